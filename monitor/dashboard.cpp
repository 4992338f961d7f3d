#include "monitor/dashboard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "monitor/colormap.h"
#include "monitor/panels.h"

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

DashboardLayout ComputeLayout(cv::Size2f size) {
  // Left half: the two cameras side by side (left camera on the left) over the legends; right
  // half: the top-down view over health and controls.
  const float w = size.width;
  const float h = size.height;
  const float left_w = std::round(w * 0.5f);
  const float camera_h = std::round(h * 0.68f);
  const float top_down_h = std::round(h * 0.6f);
  const float health_w = std::round((w - left_w) * 0.5f);
  DashboardLayout l;
  l.cameras[0] = {0, 0, std::round(left_w * 0.5f), camera_h};
  l.cameras[1] = {l.cameras[0].width, 0, left_w - l.cameras[0].width, camera_h};
  l.legend = {0, camera_h, left_w, h - camera_h};
  l.top_down = {left_w, 0, w - left_w, top_down_h};
  l.health = {left_w, top_down_h, health_w, h - top_down_h};
  l.controls = {left_w + health_w, top_down_h, w - left_w - health_w, h - top_down_h};
  return l;
}

namespace {

void UploadTextures(const DashboardInput& in, const MonitorOptions& display,
                    CameraTextures* textures) {
  const engine::CycleSnapshot& s = *in.snapshot;
  const double threshold = s.options.uncertainty.threshold_m;
  if (textures->valid && s.seq == textures->seq &&
      display.depth_min_m == textures->display.depth_min_m &&
      display.depth_max_m == textures->display.depth_max_m &&
      threshold == textures->dl_threshold_m) {
    return;
  }
  RgbaImage sensor;
  cv::Mat shown;
  for (int c = 0; c < engine::kCameraCount; ++c) {
    const ImageOrientation o = in.robot->cameras[c].orientation;
    auto& tex = textures->depth_dl_classes[c];
    ColorizeDepth(s.frames[c].distance_m, display.depth_min_m, display.depth_max_m, &sensor);
    OrientImage(sensor, o, &shown);
    tex[static_cast<int>(CameraImage::kDepth)].Upload(RgbaImage(shown));
    ColorizeUncertainty(s.results[c].dl_m, threshold, &sensor);
    OrientImage(sensor, o, &shown);
    tex[static_cast<int>(CameraImage::kUncertainty)].Upload(RgbaImage(shown));
    ColorizeClasses(s.results[c].classes, &sensor);
    OrientImage(sensor, o, &shown);
    tex[static_cast<int>(CameraImage::kClasses)].Upload(RgbaImage(shown));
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
  const DashboardLayout layout = ComputeLayout(cv::Size2f(display.x, display.y));
  ViewState& view = state->view;
  view.placements.clear();
  view.hovered.reset();
  if (in.snapshot->valid) UploadTextures(in, view.display, &state->textures);

  for (int c = 0; c < engine::kCameraCount; ++c) {
    BeginPanel(("Camera " + in.config->cameras[c].name + "###camera" + std::to_string(c)).c_str(),
               layout.cameras[c]);
    DrawCameraPanel(c, in, state->textures, &view);
    ImGui::End();
  }
  BeginPanel("Legend and pixel read-out###legend", layout.legend);
  DrawLegendPanel(in, view);
  ImGui::End();
  BeginPanel("Top-down, robot frame###topdown", layout.top_down);
  DrawTopDownPanel(in, view);
  ImGui::End();
  BeginPanel("Health###health", layout.health);
  DrawHealthPanel(in);
  ImGui::End();
  BeginPanel("Controls###controls", layout.controls);
  const DashboardActions actions = DrawControlsPanel(in, &state->controls, &view.display);
  ImGui::End();
  MarkPixels(view);
  return actions;
}

}  // namespace tofguard::monitor
