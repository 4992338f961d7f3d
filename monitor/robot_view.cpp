#include "monitor/robot_view.h"

#include <cmath>

namespace tofguard::monitor {

namespace {

std::vector<Eigen::Vector2d> FloorOutline(const PixelGeometry& g) {
  std::vector<Eigen::Vector2d> outline;
  auto add = [&](int u, int v) {
    const float range = g.floor_range_m(v, u);
    if (!std::isfinite(range)) return;
    const cv::Vec3f ray = g.ray(v, u);
    outline.emplace_back(g.origin_m.x() + ray[0] * range, g.origin_m.y() + ray[1] * range);
  };
  const int w = g.width;
  const int h = g.height;
  for (int u = 0; u < w; ++u) add(u, 0);
  for (int v = 1; v < h; ++v) add(w - 1, v);
  for (int u = w - 2; u >= 0; --u) add(u, h - 1);
  for (int v = h - 2; v > 0; --v) add(0, v);
  return outline;
}

}  // namespace

RobotView MakeRobotView(const engine::RobotConfig& config) {
  RobotView view;
  for (const CameraConfig& c : config.cameras) {
    CameraView& cam = view.cameras.emplace_back();
    cam.geometry = ComputePixelGeometry(c.intrinsics, c.mount);
    cam.orientation = UprightOrientation(c);
    cam.floor_outline_m = FloorOutline(cam.geometry);
  }
  return view;
}

}  // namespace tofguard::monitor
