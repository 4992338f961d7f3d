// The classified points in 3D, orbited with the mouse: each camera's pixels at their smoothed
// range along their rays (base frame), coloured by class, over the floor grid, the footprint and
// the virtual scan at the laser's height. A perspective view drawn with ImGui's draw list.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "monitor/panels.h"

namespace tofguard::monitor {

namespace {

constexpr int kMostPoints = 20000;  // per frame, over all cameras: every pixel at 64x48

struct Camera3d {
  Eigen::Vector3d eye, right, up, forward;
  ImVec2 centre;
  float focal_px = 1.0f;

  bool Project(const Eigen::Vector3d& p, ImVec2* out) const {
    const Eigen::Vector3d d = p - eye;
    const double z = d.dot(forward);
    if (z < 0.05) return false;
    out->x = centre.x + focal_px * static_cast<float>(d.dot(right) / z);
    out->y = centre.y - focal_px * static_cast<float>(d.dot(up) / z);
    return true;
  }
};

Camera3d MakeCamera(const View3dState& s, ImVec2 p0, ImVec2 size) {
  Camera3d c;
  const double yaw = s.yaw_deg * M_PI / 180.0;
  const double pitch = s.pitch_deg * M_PI / 180.0;
  const Eigen::Vector3d target(s.target_x_m, 0.0, 0.0);
  c.eye = target + s.distance_m * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                                  std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  c.forward = (target - c.eye).normalized();
  c.right = c.forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  c.up = c.right.cross(c.forward);
  c.centre = ImVec2(p0.x + 0.5f * size.x, p0.y + 0.5f * size.y);
  c.focal_px = 0.9f * std::min(size.x, size.y * 1.4f);
  return c;
}

void Line(const Camera3d& c, ImDrawList* dl, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
          ImU32 colour, float thickness = 1.0f) {
  ImVec2 sa, sb;
  if (c.Project(a, &sa) && c.Project(b, &sb)) dl->AddLine(sa, sb, colour, thickness);
}

}  // namespace

void Draw3dPanel(const DashboardInput& in, ViewState* view) {
  View3dState& s = view->view3d;
  ImGui::TextDisabled("drag: orbit, wheel: zoom, double-click: reset; floor points dimmed");
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 50.0f);
  size.y = std::max(size.y, 50.0f);
  ImGui::InvisibleButton("view3d", size);
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    s = View3dState{};
  } else if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) {
    s.distance_m = std::clamp(s.distance_m * std::pow(0.85, io.MouseWheel), 0.3, 20.0);
  } else if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    s.yaw_deg -= io.MouseDelta.x * 0.4;
    s.pitch_deg = std::clamp(s.pitch_deg + io.MouseDelta.y * 0.4, 2.0, 89.0);
  }
  const Camera3d cam = MakeCamera(s, p0, size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), true);
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(18, 20, 24, 255));
  // The floor grid every 0.25 m around the robot, and its footprint.
  for (int k = -8; k <= 12; ++k) {
    const double x = k * 0.25;
    Line(cam, dl, {x, -1.5, 0.0}, {x, 1.5, 0.0}, IM_COL32(255, 255, 255, k % 4 ? 18 : 45));
  }
  for (int k = -6; k <= 6; ++k) {
    const double y = k * 0.25;
    Line(cam, dl, {-2.0, y, 0.0}, {3.0, y, 0.0}, IM_COL32(255, 255, 255, k % 4 ? 18 : 45));
  }
  const Footprint& f = in.config->footprint;
  const Eigen::Vector3d corners[4] = {{f.front_m, f.half_width_m, 0.0},
                                      {f.front_m, -f.half_width_m, 0.0},
                                      {-f.rear_m, -f.half_width_m, 0.0},
                                      {-f.rear_m, f.half_width_m, 0.0}};
  for (int k = 0; k < 4; ++k) {
    Line(cam, dl, corners[k], corners[(k + 1) % 4], IM_COL32(255, 255, 255, 200), 2.0f);
  }
  const robot::CycleSnapshot& snap = *in.snapshot;
  if (snap.valid) {
    // Every camera's pixels, a stride apart so that a large sensor stays drawable.
    int pixels = 0;
    for (int c = 0; c < snap.camera_count(); ++c)
      pixels += snap.results[c].distance_m.rows * snap.results[c].distance_m.cols;
    const int stride = std::max(
        1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(pixels) / kMostPoints))));
    for (int c = 0; c < snap.camera_count() && c < static_cast<int>(in.robot->cameras.size());
         ++c) {
      const CameraResult& r = snap.results[c];
      const PixelGeometry& g = in.robot->cameras[c].geometry;
      if (r.distance_m.empty() || r.classes.size() != r.distance_m.size() ||
          g.ray.size() != r.distance_m.size()) {
        continue;
      }
      for (int v = 0; v < r.distance_m.rows; v += stride) {
        for (int u = 0; u < r.distance_m.cols; u += stride) {
          const float range = r.distance_m(v, u);
          const uint8_t k = r.classes(v, u);
          if (!std::isfinite(range) || k == static_cast<uint8_t>(PixelClass::kNoReturn)) continue;
          const cv::Vec3f ray = g.ray(v, u);
          const Eigen::Vector3d p = g.origin_m + range * Eigen::Vector3d(ray[0], ray[1], ray[2]);
          ImVec2 q;
          if (!cam.Project(p, &q)) continue;
          const float alpha = k == static_cast<uint8_t>(PixelClass::kFloor) ? 0.35f : 1.0f;
          dl->AddRectFilled(ImVec2(q.x - 1.5f, q.y - 1.5f), ImVec2(q.x + 1.5f, q.y + 1.5f),
                            ToU32(ClassColor(k), alpha));
        }
      }
    }
    // The virtual scan at the laser's height, in the colour of the source that won each beam.
    const Mount& laser = in.config->laser.mount;
    const VirtualScan& scan = snap.scan;
    for (size_t i = 0; i < scan.range_m.size() && i < scan.source.size(); ++i) {
      if (!std::isfinite(scan.range_m[i])) continue;
      const double a = laser.yaw_rad + scan.angle_min_rad + i * scan.angle_increment_rad;
      const Eigen::Vector3d p(laser.x_m + scan.range_m[i] * std::cos(a),
                              laser.y_m + scan.range_m[i] * std::sin(a), laser.z_m);
      ImVec2 q;
      if (cam.Project(p, &q)) dl->AddCircleFilled(q, 2.0f, ToU32(SourceColor(scan.source[i])));
    }
  }
  dl->PopClipRect();
}

}  // namespace tofguard::monitor
