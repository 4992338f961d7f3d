#include "monitor/dashboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "monitor/colormap.h"
#include "monitor/gui_context.h"
#include "monitor/panels.h"
#include "monitor/source_health.h"

namespace tofguard::monitor {

std::optional<cv::Point> ScreenToSensor(const ImagePlacement& p, cv::Point2f screen) {
  const cv::Size display = DisplaySize(p.sensor, p.orientation);
  if (p.screen.width <= 0 || p.screen.height <= 0) return std::nullopt;
  const float fx = (screen.x - p.screen.x) / p.screen.width * display.width;
  const float fy = (screen.y - p.screen.y) / p.screen.height * display.height;
  if (fx < 0 || fy < 0 || fx >= display.width || fy >= display.height) return std::nullopt;
  return DisplayToSensor(cv::Point(static_cast<int>(fx), static_cast<int>(fy)), p.sensor,
                         p.orientation);
}

cv::Point2f SensorToScreen(const ImagePlacement& p, cv::Point uv) {
  const cv::Size display = DisplaySize(p.sensor, p.orientation);
  const cv::Point xy = SensorToDisplay(uv, p.sensor, p.orientation);
  return {p.screen.x + (xy.x + 0.5f) * p.screen.width / display.width,
          p.screen.y + (xy.y + 0.5f) * p.screen.height / display.height};
}

DashboardLayout ComputeLayout(cv::Size2f size, int cameras, bool drive, float status_h) {
  // The status bar across the top; below it the left half: the cameras side by side (in config
  // order) over a drive's course map over the legends; the right half: the top-down view over the
  // rolling plots over health and controls.
  const float w = size.width;
  const float top = std::min(std::round(status_h), size.height);
  const float h = size.height - top;
  const float left_w = std::round(w * 0.5f);
  const float camera_h = std::round(h * (drive ? 0.50f : 0.68f));
  const float drive_h = drive ? std::round(h * 0.32f) : 0.0f;
  const float top_down_h = std::round(h * 0.43f);
  const float plots_h = std::round(h * 0.25f);  // 17 compact plots at 1280 x 720
  const float health_w = std::round((w - left_w) * 0.5f);
  DashboardLayout l;
  l.status = {0, 0, w, top};
  float x = 0.0f;
  for (int c = 0; c < cameras; ++c) {
    const float next = c + 1 == cameras ? left_w : std::round(left_w * (c + 1) / cameras);
    l.cameras.push_back({x, top, next - x, camera_h});
    x = next;
  }
  if (drive) l.drive = {0, top + camera_h, left_w, drive_h};
  l.legend = {0, top + camera_h + drive_h, left_w, h - camera_h - drive_h};
  l.top_down = {left_w, top, w - left_w, top_down_h};
  l.plots = {left_w, top + top_down_h, w - left_w, plots_h};
  const float bottom_y = top + top_down_h + plots_h;
  l.health = {left_w, bottom_y, health_w, size.height - bottom_y};
  l.controls = {left_w + health_w, bottom_y, w - left_w - health_w, size.height - bottom_y};
  return l;
}

namespace {

void UploadTextures(const DashboardInput& in, const MonitorOptions& display,
                    CameraTextures* textures) {
  const robot::CycleSnapshot& s = *in.snapshot;
  const double threshold = s.options.uncertainty.threshold_m;
  if (textures->valid && s.seq == textures->seq &&
      display.depth_min_m == textures->display.depth_min_m &&
      display.depth_max_m == textures->display.depth_max_m &&
      display.depth_colormap == textures->display.depth_colormap &&
      display.first_image == textures->display.first_image &&
      display.amplitude_min == textures->display.amplitude_min &&
      display.amplitude_max == textures->display.amplitude_max &&
      threshold == textures->dl_threshold_m) {
    return;
  }
  MakeCameraImages(s, *in.robot, display, &textures->images);
  for (int c = 0; c < s.camera_count(); ++c) {
    for (int k = 0; k < kCameraImageCount; ++k) {
      textures->depth_dl_classes[c][k].Upload(RgbaImage(textures->images.shown[c][k]));
    }
  }
  textures->valid = true;
  textures->seq = s.seq;
  textures->display = display;
  textures->dl_threshold_m = threshold;
}

// Outlines the hovered and pinned pixel on every image of its camera.
void MarkPixels(const ViewState& view) {
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  for (const std::optional<PixelRef>& ref : {view.pinned, view.hovered}) {
    if (!ref) continue;
    for (const ImagePlacement& p : view.placements) {
      if (p.camera != ref->camera) continue;
      const cv::Size d = DisplaySize(p.sensor, p.orientation);
      const cv::Point2f c = SensorToScreen(p, ref->uv);
      const float hx = 0.5f * p.screen.width / d.width + 1.0f;
      const float hy = 0.5f * p.screen.height / d.height + 1.0f;
      const ImU32 colour =
          ref == view.pinned ? IM_COL32(255, 255, 255, 255) : IM_COL32(0, 0, 0, 255);
      dl->AddRect(ImVec2(c.x - hx, c.y - hy), ImVec2(c.x + hx, c.y + hy), colour, 0.0f, 0, 2.0f);
    }
  }
}

}  // namespace

void MakeCameraImages(const robot::CycleSnapshot& s, const RobotView& robot,
                      const MonitorOptions& display, CameraImages* images) {
  const double threshold = s.options.uncertainty.threshold_m;
  RgbaImage& sensor = images->sensor;
  for (int c = 0; c < std::min(s.camera_count(), kMaxCameras); ++c) {
    const ImageOrientation o = robot.cameras[c].orientation;
    auto& shown = images->shown[c];
    if (display.first_image == FirstImage::kAmplitude) {
      ColorizeAmplitude(s.frames[c].amplitude, display.amplitude_min, display.amplitude_max,
                        &sensor);
    } else {
      ColorizeDepth(s.frames[c].distance_m, display.depth_min_m, display.depth_max_m, &sensor,
                    static_cast<Ramp>(display.depth_colormap));
    }
    OrientImage(sensor, o, &shown[static_cast<int>(CameraImage::kDepth)]);
    ColorizeUncertainty(s.results[c].dl_m, threshold, &sensor);
    OrientImage(sensor, o, &shown[static_cast<int>(CameraImage::kUncertainty)]);
    ColorizeClasses(s.results[c].classes, &sensor);
    OrientImage(sensor, o, &shown[static_cast<int>(CameraImage::kClasses)]);
  }
}

void BeginPanel(const char* title, const cv::Rect2f& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(r.width, r.height), ImGuiCond_Always);
  ImGui::Begin(title, nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
}

ImU32 ToU32(Rgba c, float alpha) {
  return IM_COL32(c.r, c.g, c.b,
                  static_cast<int>(std::lround(c.a * std::clamp(alpha, 0.0f, 1.0f))));
}

void SameLineIfFits(const char* label) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float width = ImGui::CalcTextSize(label).x + 2.0f * style.FramePadding.x;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (ImGui::GetItemRectMax().x + style.ItemSpacing.x + width <= right) ImGui::SameLine();
}

void Swatch(Rgba c, const char* label) {
  const float h = ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::GetWindowDrawList()->AddRectFilled(p, ImVec2(p.x + h, p.y + h), ToU32(c));
  ImGui::Dummy(ImVec2(h, h));
  ImGui::SameLine();
  ImGui::TextUnformatted(label);
}

std::string Metres(float m, int decimals) {
  if (std::isnan(m)) return "-";
  if (std::isinf(m)) return m > 0 ? "none" : "-inf";
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f m", decimals, m);
  return text;
}

DashboardActions DrawDashboard(const DashboardInput& in, DashboardState* state) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  // Text that scales with the window: a smaller font in a small one, a larger in a large one.
  ImGui::PushFont(DashboardFont(display.x, display.y));
  struct PopFont {
    ~PopFont() { ImGui::PopFont(); }
  } pop_font;
  const bool drive = in.drive && in.course_map;
  // While the engine runs (here, or on a robot over DDS), a snapshot that is not replaced ages
  // on the wall clock too.
  const bool running = (in.interactive || !in.remote.empty()) && !in.paused && !in.finished;
  const double extra_age_s =
      running && in.snapshot->valid
          ? std::max<int64_t>(0, in.now_wall_ns - in.snapshot->out_wall_ns) * 1e-9
          : 0.0;
  const HealthModel health = ComputeHealth(*in.snapshot, in.config->rate_hz, extra_age_s);
  std::vector<std::string> names;
  for (const CameraConfig& c : in.config->cameras) names.push_back(c.name + " camera");
  names.push_back(in.config->laser.name);
  const StatusSummary status = ComputeStatus(health, names, extra_age_s, in.config->rate_hz);
  const std::string status_text = StatusBarText(status, in);
  const DashboardLayout layout =
      ComputeLayout(cv::Size2f(display.x, display.y), static_cast<int>(in.config->cameras.size()),
                    drive, StatusBarHeight(status_text, display.x));
  ViewState& view = state->view;
  view.placements.clear();
  view.hovered.reset();
  if (in.snapshot->valid) UploadTextures(in, view.display, &state->textures);
  state->history.Record(*in.snapshot, in.config->rate_hz);
  if (!state->controls.wizard) state->controls.wizard.emplace(*in.config);
  state->controls.wizard->Feed(*in.snapshot);
  DrawStatusBar(status, status_text, layout.status);

  for (int c = 0; c < static_cast<int>(layout.cameras.size()); ++c) {
    BeginPanel(("Camera " + in.config->cameras[c].name + "###camera" + std::to_string(c)).c_str(),
               layout.cameras[c]);
    DrawCameraPanel(c, in, state->textures, &view);
    ImGui::End();
  }
  if (drive) {
    if (state->course_map_uploaded != in.course_map.get()) {
      RgbaImage rgba;
      cv::cvtColor(in.course_map->image, rgba, cv::COLOR_BGR2RGBA);
      state->course_map.Upload(rgba);
      state->course_map_uploaded = in.course_map.get();
    }
    BeginPanel("Drive###drive", layout.drive);
    DrawDrivePanel(in, state->course_map);
    ImGui::End();
  }
  BeginPanel("Legend and pixel read-out###legend", layout.legend);
  DrawLegendPanel(in, view);
  ImGui::End();
  BeginPanel("Robot frame###topdown", layout.top_down);
  auto tab_flags = [&view](RobotPanelTab tab) {
    if (view.select_robot_tab != tab) return ImGuiTabItemFlags_None;
    view.select_robot_tab.reset();
    return ImGuiTabItemFlags_SetSelected;
  };
  if (ImGui::BeginTabBar("robot_views")) {
    if (ImGui::BeginTabItem("Top-down", nullptr, tab_flags(RobotPanelTab::kTopDown))) {
      DrawTopDownPanel(in, &view, health);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("3D points", nullptr, tab_flags(RobotPanelTab::k3d))) {
      Draw3dPanel(in, &view);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
  // The window the plots span in the title, where it costs no line of the panel.
  char plots_title[96] = "Last minute###plots";
  if (const HistorySeries* h = state->history.series()) {
    std::snprintf(plots_title, sizeof plots_title, "Last minute: %.0f s, %zu cycles###plots",
                  h->latency_ms.span_s(), h->latency_ms.size());
  }
  BeginPanel(plots_title, layout.plots);
  DrawPlotsPanel(in, state->history);
  ImGui::End();
  BeginPanel("Health###health", layout.health);
  DrawHealthPanel(in, health);
  ImGui::End();
  BeginPanel("Controls###controls", layout.controls);
  const DashboardActions actions = DrawControlsPanel(in, &state->controls, &view.display);
  ImGui::End();
  MarkPixels(view);
  return actions;
}

}  // namespace tofguard::monitor
