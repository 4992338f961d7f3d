// One camera: depth, dL and the classification over depth in a 2 x 2 grid with its stats.
#include <algorithm>
#include <cmath>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

constexpr std::array<const char*, kCameraImageCount> kImageLabels = {
    "depth", "dL (range uncertainty)", "classification"};

// The camera's figures in the cell ending at `right` (screen x): the size, the integration time
// and the modulation on one line where they fit, else on the next.
void DrawStats(int camera, const DashboardInput& in, float right) {
  const robot::CycleSnapshot& s = *in.snapshot;
  const CameraConfig& cfg = in.config->cameras[camera];
  const CameraResult& r = s.results[camera];
  char piece[3][32];
  std::snprintf(piece[0], sizeof piece[0], "%dx%d,", cfg.intrinsics.width, cfg.intrinsics.height);
  std::snprintf(piece[1], sizeof piece[1], "%.0f us,", s.frames[camera].integration_s * 1e6);
  std::snprintf(piece[2], sizeof piece[2], "%.0f MHz", cfg.modulation_hz * 1e-6);
  for (int k = 0; k < 3; ++k) {
    const float spacing = ImGui::CalcTextSize(" ").x;
    if (k > 0 && ImGui::GetItemRectMax().x + spacing + ImGui::CalcTextSize(piece[k]).x <= right) {
      ImGui::SameLine(0.0f, spacing);
    }
    ImGui::TextUnformatted(piece[k]);
  }
  // The remote stream sent every n-th pixel: the images show blocks of n x n.
  if (const int step = camera < kMaxCameras ? s.image_step[camera] : 1; step > 1) {
    ImGui::Text("sent: 1 px of %dx%d", step, step);
  }
  if (!s.frame_ok[camera]) {
    // Wrapped: the column is narrow, and the reason is what an operator needs.
    const nodes::InputFault fault = s.sources[camera].fault;  // sensor id = config index
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.3f, 0.3f, 1.0f));
    ImGui::TextWrapped("no frame (%s): sector blocked", fault == nodes::InputFault::kOk
                                                            ? "step failed"
                                                            : nodes::InputFaultText(fault));
    ImGui::PopStyleColor();
  } else if (s.frames[camera].flags & kFrameExposureOverlap) {
    ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.0f, 1.0f), "exposure overlap");
  } else {
    ImGui::TextUnformatted("frame ok");
  }
  const int total = std::max(1, r.distance_m.rows * r.distance_m.cols);
  for (uint8_t k :
       {static_cast<uint8_t>(PixelClass::kFloor), static_cast<uint8_t>(PixelClass::kObstacle),
        static_cast<uint8_t>(PixelClass::kNegative), static_cast<uint8_t>(PixelClass::kUnreliable),
        static_cast<uint8_t>(PixelClass::kNoReturn)}) {
    char label[64];
    std::snprintf(label, sizeof(label), "%5.1f %% %s", 100.0 * r.class_count[k] / total,
                  ClassName(k));
    Swatch(ClassColor(k), label);
  }
  int beams = 0;
  for (float b : r.beam_range_m) beams += std::isfinite(b) ? 1 : 0;
  ImGui::Text("%d obstacle beams", beams);
}

}  // namespace

void DrawCameraPanel(int camera, const DashboardInput& in, const CameraTextures& textures,
                     ViewState* view) {
  const robot::CycleSnapshot& s = *in.snapshot;
  if (!s.valid || !textures.valid) {
    ImGui::TextUnformatted("waiting for the first cycle");
    return;
  }
  const CameraView& cam = in.robot->cameras[camera];
  const cv::Size sensor(cam.geometry.width, cam.geometry.height);
  const cv::Size shown = DisplaySize(sensor, cam.orientation);
  const ImGuiStyle& style = ImGui::GetStyle();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float cell_w = std::floor((avail.x - style.ItemSpacing.x) * 0.5f);
  const float cell_h = std::floor((avail.y - style.ItemSpacing.y) * 0.5f);
  const float label_h = ImGui::GetTextLineHeightWithSpacing();
  const float scale = std::max(
      0.1f, std::min(cell_w / shown.width, (cell_h - label_h) / static_cast<float>(shown.height)));
  const ImVec2 size(std::floor(shown.width * scale), std::floor(shown.height * scale));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float opacity = static_cast<float>(view->display.class_opacity);

  for (int k = 0; k < 4; ++k) {
    const ImVec2 cell(origin.x + (k % 2) * (cell_w + style.ItemSpacing.x),
                      origin.y + (k / 2) * (cell_h + style.ItemSpacing.y));
    ImGui::SetCursorScreenPos(cell);
    if (k == 3) {
      ImGui::BeginGroup();
      DrawStats(camera, in, cell.x + cell_w);
      ImGui::EndGroup();
      continue;
    }
    const CameraImage kind = static_cast<CameraImage>(k);
    ImGui::BeginGroup();  // new lines start at the cell, not at the window's edge
    ImGui::TextUnformatted(k == 0 && view->display.first_image == FirstImage::kAmplitude
                               ? "amplitude (log)"
                               : kImageLabels[k]);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);
    ImGui::PushID(k);
    ImGui::InvisibleButton("image", size);
    ImGui::PopID();
    const bool hovered = ImGui::IsItemHovered();
    const bool clicked = ImGui::IsItemClicked();
    ImGui::EndGroup();
    const auto& tex = textures.depth_dl_classes[camera];
    if (kind == CameraImage::kClasses) {
      dl->AddImage(tex[0].imgui_id(), p0, p1);
      dl->AddImage(tex[2].imgui_id(), p0, p1, ImVec2(0, 0), ImVec2(1, 1),
                   IM_COL32(255, 255, 255, static_cast<int>(std::lround(255 * opacity))));
    } else {
      dl->AddImage(tex[k].imgui_id(), p0, p1);
    }
    ImagePlacement placement;
    placement.camera = camera;
    placement.kind = kind;
    placement.screen = cv::Rect2f(p0.x, p0.y, size.x, size.y);
    placement.sensor = sensor;
    placement.orientation = cam.orientation;
    view->placements.push_back(placement);
    if (hovered) {
      const ImVec2 mouse = ImGui::GetIO().MousePos;
      if (const std::optional<cv::Point> uv = ScreenToSensor(placement, {mouse.x, mouse.y})) {
        view->hovered = PixelRef{camera, *uv};
        if (clicked) {
          view->pinned = view->pinned == view->hovered ? std::nullopt : view->hovered;
        }
      }
    }
  }
}

}  // namespace tofguard::monitor
