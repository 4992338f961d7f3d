// The robot frame seen from above (REP-103: x forward is up on the screen, y left is left).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

constexpr float kBehind_m = 0.6f;  // shown behind the base origin

// Metres in the base frame to screen pixels on the canvas: at zoom 1 and no pan, `ahead_m` ahead
// of the base origin at the top edge and kBehind_m behind it at the bottom, the origin centred
// across; `pan_m` is the base-frame point moved to where the origin was.
struct Canvas {
  ImVec2 p0;
  ImVec2 size;
  float px_per_m = 1.0f;
  float ahead_m = 2.0f;
  cv::Point2d pan_m;

  ImVec2 ToScreen(double x_m, double y_m) const {
    return ImVec2(p0.x + size.x * 0.5f - static_cast<float>(y_m - pan_m.y) * px_per_m,
                  p0.y + (ahead_m - static_cast<float>(x_m - pan_m.x)) * px_per_m);
  }
  cv::Point2d ToMetres(ImVec2 s) const {
    return {ahead_m - (s.y - p0.y) / px_per_m + pan_m.x,
            (p0.x + size.x * 0.5f - s.x) / px_per_m + pan_m.y};
  }
  // The base-frame box the canvas shows: x from bottom to top, y from right to left.
  double x_min() const { return ToMetres(ImVec2(p0.x, p0.y + size.y)).x; }
  double x_max() const { return ToMetres(p0).x; }
  double y_min() const { return ToMetres(ImVec2(p0.x + size.x, p0.y)).y; }
  double y_max() const { return ToMetres(p0).y; }
};

struct LaserPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// End point of beam `i` of a scan at `range_m`, base frame.
cv::Point2d BeamPoint(const LaserPose& laser, const VirtualScan& scan, int i, double range_m) {
  const double a = laser.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
  return {laser.x_m + range_m * std::cos(a), laser.y_m + range_m * std::sin(a)};
}

void DrawGrid(const Canvas& c, ImDrawList* dl, const LaserPose& laser) {
  const ImU32 fine = IM_COL32(255, 255, 255, 18);
  const ImU32 coarse = IM_COL32(255, 255, 255, 45);
  // Every 0.25 m, a stronger line every metre; fewer when zoomed far out.
  const double step = c.px_per_m * 0.25 < 6.0 ? 1.0 : 0.25;
  const int per_metre = static_cast<int>(std::lround(1.0 / step));
  for (int k = static_cast<int>(std::floor(c.x_min() / step)); k * step <= c.x_max(); ++k) {
    dl->AddLine(c.ToScreen(k * step, c.y_max()), c.ToScreen(k * step, c.y_min()),
                k % per_metre ? fine : coarse);
  }
  for (int k = static_cast<int>(std::floor(c.y_min() / step)); k * step <= c.y_max(); ++k) {
    dl->AddLine(c.ToScreen(c.x_min(), k * step), c.ToScreen(c.x_max(), k * step),
                k % per_metre ? fine : coarse);
  }
  // Range rings around the laser, every 0.5 m, labelled ahead of the robot.
  const ImVec2 centre = c.ToScreen(laser.x_m, laser.y_m);
  const double farthest =
      std::hypot(std::max(std::abs(c.x_min() - laser.x_m), std::abs(c.x_max() - laser.x_m)),
                 std::max(std::abs(c.y_min() - laser.y_m), std::abs(c.y_max() - laser.y_m)));
  const double ring = c.px_per_m * 0.5 < 12.0 ? 2.0 : 0.5;
  for (int k = 1; k * ring <= farthest && k <= 400; ++k) {
    const float r_m = static_cast<float>(k * ring);
    dl->AddCircle(centre, r_m * c.px_per_m, IM_COL32(120, 200, 255, 50), 96, 1.0f);
    char label[16];
    std::snprintf(label, sizeof(label), "%.1f m", r_m);
    const ImVec2 at = c.ToScreen(laser.x_m + r_m, laser.y_m);
    dl->AddText(ImVec2(at.x + 3.0f, at.y - ImGui::GetTextLineHeight()),
                IM_COL32(150, 210, 255, 150), label);
  }
}

void DrawRobot(const Canvas& c, ImDrawList* dl, const DashboardInput& in, const LaserPose& laser) {
  const engine::RobotConfig& cfg = *in.config;
  const Footprint& f = cfg.footprint;
  dl->AddRectFilled(c.ToScreen(f.front_m, f.half_width_m), c.ToScreen(-f.rear_m, -f.half_width_m),
                    IM_COL32(255, 255, 255, 25));
  dl->AddRect(c.ToScreen(f.front_m, f.half_width_m), c.ToScreen(-f.rear_m, -f.half_width_m),
              IM_COL32(255, 255, 255, 200), 0.0f, 0, 2.0f);
  for (size_t i = 0; i < cfg.cameras.size(); ++i) {
    const std::vector<Eigen::Vector2d>& outline = in.robot->cameras[i].floor_outline_m;
    std::vector<ImVec2> points;
    points.reserve(outline.size());
    for (const Eigen::Vector2d& p : outline) points.push_back(c.ToScreen(p.x(), p.y()));
    if (points.size() > 2) {
      dl->AddPolyline(points.data(), static_cast<int>(points.size()),
                      ToU32(CameraColor(static_cast<int>(i)), 0.45f), ImDrawFlags_Closed, 1.0f);
    }
    const Mount& m = cfg.cameras[i].mount;
    const ImVec2 at = c.ToScreen(m.x_m, m.y_m);
    const ImVec2 tip =
        c.ToScreen(m.x_m + 0.08 * std::cos(m.yaw_rad), m.y_m + 0.08 * std::sin(m.yaw_rad));
    dl->AddLine(at, tip, ToU32(CameraColor(static_cast<int>(i))), 2.0f);
    dl->AddCircleFilled(at, 3.0f, ToU32(CameraColor(static_cast<int>(i))));
  }
  dl->AddCircleFilled(c.ToScreen(laser.x_m, laser.y_m), 3.5f, ToU32(kLaserColor));
}

void DrawDetectionDistance(const Canvas& c, ImDrawList* dl, const DashboardInput& in) {
  const robot::CycleSnapshot& s = *in.snapshot;
  const Footprint& f = in.config->footprint;
  const double x = f.front_m + s.options.speed.detection_distance_m;
  const ImU32 colour = ToU32(kDetectionColor);
  // Dashed across the robot's width: the governor's speed lets it stop within this distance.
  const double w = f.half_width_m + 0.05;
  constexpr int kDashes = 10;
  for (int k = 0; k < kDashes; k += 2) {
    dl->AddLine(c.ToScreen(x, w - 2 * w * k / kDashes),
                c.ToScreen(x, w - 2 * w * (k + 1) / kDashes), colour, 2.0f);
  }
}

void DrawScans(const Canvas& c, ImDrawList* dl, const DashboardInput& in, const LaserPose& laser,
               const HealthModel& health) {
  const robot::CycleSnapshot& s = *in.snapshot;
  const VirtualScan& scan = s.scan;
  const int beams = static_cast<int>(scan.range_m.size());
  // Beyond the canvas, wherever it is panned to.
  const double far_m = std::hypot(std::max(std::abs(c.x_min()), std::abs(c.x_max())),
                                  std::max(std::abs(c.y_min()), std::abs(c.y_max()))) +
                       1.0;
  const ImVec2 origin = c.ToScreen(laser.x_m, laser.y_m);
  auto reach = [&](float r) { return std::isfinite(r) ? static_cast<double>(r) : far_m; };
  // The simulator's ground truth first, the nearest real hazard per beam: the scan is drawn
  // over it, so that what was detected stays visible where they agree.
  if (s.truth.valid) {
    for (int i = 0; i < beams && i < static_cast<int>(s.truth.hazard_range_m.size()); ++i) {
      if (!std::isfinite(s.truth.hazard_range_m[i])) continue;
      const cv::Point2d p = BeamPoint(laser, scan, i, s.truth.hazard_range_m[i]);
      const ImVec2 q = c.ToScreen(p.x, p.y);
      dl->AddLine(ImVec2(q.x - 3, q.y - 3), ImVec2(q.x + 3, q.y + 3), ToU32(kTruthColor), 1.0f);
      dl->AddLine(ImVec2(q.x - 3, q.y + 3), ImVec2(q.x + 3, q.y - 3), ToU32(kTruthColor), 1.0f);
    }
  }

  // Free space of the merged scan, a fan from the laser origin; without anti-aliasing, whose
  // fringes would overlap between neighbouring triangles into a moire.
  const ImDrawListFlags flags = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  for (int i = 0; i + 1 < beams; ++i) {
    const cv::Point2d a = BeamPoint(laser, scan, i, std::min(reach(scan.range_m[i]), far_m));
    const cv::Point2d b =
        BeamPoint(laser, scan, i + 1, std::min(reach(scan.range_m[i + 1]), far_m));
    dl->AddTriangleFilled(origin, c.ToScreen(a.x, a.y), c.ToScreen(b.x, b.y),
                          IM_COL32(120, 160, 200, 28));
  }
  dl->Flags = flags;
  // The merged scan's outline, each beam in the colour of the source that won it.
  for (int i = 0; i < beams; ++i) {
    if (!std::isfinite(scan.range_m[i])) continue;
    const bool blocked = i < static_cast<int>(scan.degraded.size()) && scan.degraded[i];
    const ImU32 colour = ToU32(blocked ? kStaleColor : SourceColor(scan.source[i]));
    const cv::Point2d a = BeamPoint(laser, scan, i, scan.range_m[i]);
    if (i + 1 < beams && std::isfinite(scan.range_m[i + 1]) &&
        std::abs(scan.range_m[i + 1] - scan.range_m[i]) < 0.1f) {
      const cv::Point2d b = BeamPoint(laser, scan, i + 1, scan.range_m[i + 1]);
      dl->AddLine(c.ToScreen(a.x, a.y), c.ToScreen(b.x, b.y), colour, 3.0f);
    }
    dl->AddCircleFilled(c.ToScreen(a.x, a.y), 2.5f, colour);
  }
  // The laser's own points and each camera's obstacle beams, grey while the source is not in use.
  auto in_use = [&](int source) { return health.sources[source].state == SourceState::kOk; };
  const ImU32 laser_colour =
      in_use(robot::kLaserSource) ? IM_COL32(255, 255, 255, 255) : ToU32(kStaleColor);
  for (int i = 0; i < beams && i < static_cast<int>(scan.laser_range_m.size()); ++i) {
    if (!std::isfinite(scan.laser_range_m[i])) continue;
    const cv::Point2d p = BeamPoint(laser, scan, i, scan.laser_range_m[i]);
    dl->AddCircleFilled(c.ToScreen(p.x, p.y), 1.5f, laser_colour);
  }
  for (int cam = 0; cam < s.camera_count(); ++cam) {
    const std::vector<float>& ranges = s.results[cam].beam_range_m;
    const ImU32 colour = ToU32(in_use(cam) ? CameraColor(cam) : kStaleColor);
    for (int i = 0; i < beams && i < static_cast<int>(ranges.size()); ++i) {
      if (!std::isfinite(ranges[i])) continue;
      const ImVec2 p = [&] {
        const cv::Point2d m = BeamPoint(laser, scan, i, ranges[i]);
        return c.ToScreen(m.x, m.y);
      }();
      dl->AddRect(ImVec2(p.x - 2.0f, p.y - 2.0f), ImVec2(p.x + 2.0f, p.y + 2.0f), colour);
    }
  }
}

// One key entry: the glyph as drawn on the canvas, then its label; on the same line while it fits.
enum class Glyph { kDot, kSquare, kLine, kCross, kDash };
void KeyEntry(Glyph glyph, Rgba colour, const char* label, bool first) {
  const float h = ImGui::GetTextLineHeight();
  const float width = h + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
  if (!first) {
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    if (ImGui::GetItemRectMax().x + 2.0f * ImGui::GetStyle().ItemSpacing.x + width <= right) {
      ImGui::SameLine(0.0f, 2.0f * ImGui::GetStyle().ItemSpacing.x);
    }
  }
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 m(p.x + 0.5f * h, p.y + 0.5f * h);
  const ImU32 col = ToU32(colour);
  switch (glyph) {
    case Glyph::kDot:
      dl->AddCircleFilled(m, 2.5f, col);
      break;
    case Glyph::kSquare:
      dl->AddRect(ImVec2(m.x - 2.5f, m.y - 2.5f), ImVec2(m.x + 2.5f, m.y + 2.5f), col);
      break;
    case Glyph::kLine:
      dl->AddLine(ImVec2(p.x, m.y), ImVec2(p.x + h, m.y), col, 3.0f);
      break;
    case Glyph::kCross:
      dl->AddLine(ImVec2(m.x - 3, m.y - 3), ImVec2(m.x + 3, m.y + 3), col, 1.0f);
      dl->AddLine(ImVec2(m.x - 3, m.y + 3), ImVec2(m.x + 3, m.y - 3), col, 1.0f);
      break;
    case Glyph::kDash:
      dl->AddLine(ImVec2(p.x, m.y), ImVec2(p.x + 0.4f * h, m.y), col, 2.0f);
      dl->AddLine(ImVec2(p.x + 0.6f * h, m.y), ImVec2(p.x + h, m.y), col, 2.0f);
      break;
  }
  ImGui::Dummy(ImVec2(h, h));
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted(label);
}

// The key, above the canvas (never over the data): one entry per glyph and colour.
void DrawKey(const DashboardInput& in) {
  const engine::RobotConfig& cfg = *in.config;
  KeyEntry(Glyph::kDot, kLaserColor, "laser", true);
  for (size_t i = 0; i < cfg.cameras.size(); ++i) {
    const std::string label = cfg.cameras[i].name + " camera";
    KeyEntry(Glyph::kSquare, CameraColor(static_cast<int>(i)), label.c_str(), false);
  }
  KeyEntry(Glyph::kLine, kLaserColor, "merged scan (colour: the source that won)", false);
  if (in.snapshot->valid && in.snapshot->truth.valid) {
    KeyEntry(Glyph::kCross, kTruthColor, "simulator's hazards", false);
  }
  KeyEntry(Glyph::kSquare, kStaleColor, "source out / blocked", false);
  if (in.snapshot->valid) {
    char label[64];
    std::snprintf(label, sizeof label, "detection %.2f m",
                  in.snapshot->options.speed.detection_distance_m);
    KeyEntry(Glyph::kDash, kDetectionColor, label, false);
  }
  ImGui::TextDisabled("wheel: zoom, drag: pan, double-click: reset");
}

}  // namespace

void DrawTopDownPanel(const DashboardInput& in, ViewState* view, const HealthModel& health) {
  DrawKey(in);
  Canvas c;
  c.p0 = ImGui::GetCursorScreenPos();
  c.size = ImGui::GetContentRegionAvail();
  c.size.x = std::max(c.size.x, 50.0f);
  c.size.y = std::max(c.size.y, 50.0f);
  c.ahead_m = static_cast<float>(view->display.top_down_range_m);
  const float base_px_per_m = c.size.y / (c.ahead_m + kBehind_m);
  c.px_per_m = base_px_per_m * view->top_down_zoom;
  c.pan_m = view->top_down_pan_m;
  ImGui::InvisibleButton("canvas", c.size);
  const bool hovered = ImGui::IsItemHovered();
  const ImGuiIO& io = ImGui::GetIO();
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    view->top_down_zoom = 1.0f;
    view->top_down_pan_m = {};
  } else if (hovered && io.MouseWheel != 0.0f) {
    // Zoom about the point under the mouse: it stays where it is.
    const cv::Point2d m = c.ToMetres(io.MousePos);
    view->top_down_zoom =
        std::clamp(view->top_down_zoom * std::pow(1.2f, io.MouseWheel), 0.1f, 50.0f);
    c.px_per_m = base_px_per_m * view->top_down_zoom;
    c.pan_m = {m.x - c.ahead_m + (io.MousePos.y - c.p0.y) / c.px_per_m,
               m.y - (c.p0.x + c.size.x * 0.5f - io.MousePos.x) / c.px_per_m};
    view->top_down_pan_m = c.pan_m;
  } else if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    c.pan_m.x += io.MouseDelta.y / c.px_per_m;
    c.pan_m.y -= io.MouseDelta.x / c.px_per_m;
    view->top_down_pan_m = c.pan_m;
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(c.p0, ImVec2(c.p0.x + c.size.x, c.p0.y + c.size.y), true);
  dl->AddRectFilled(c.p0, ImVec2(c.p0.x + c.size.x, c.p0.y + c.size.y), IM_COL32(18, 20, 24, 255));
  const LaserPose laser{in.config->laser.mount.x_m, in.config->laser.mount.y_m,
                        in.config->laser.mount.yaw_rad};
  DrawGrid(c, dl, laser);
  DrawRobot(c, dl, in, laser);
  if (in.snapshot->valid) {
    DrawScans(c, dl, in, laser, health);
    DrawDetectionDistance(c, dl, in);
  }
  dl->PopClipRect();
  if (hovered) {
    const cv::Point2d m = c.ToMetres(io.MousePos);
    ImGui::SetTooltip("x %.3f m, y %.3f m (from the laser: %.3f m)", m.x, m.y,
                      std::hypot(m.x - laser.x_m, m.y - laser.y_m));
  }
}

}  // namespace tofguard::monitor
