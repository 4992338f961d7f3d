// What the monitor draws of the robot itself, computed once from its configuration: each
// camera's per-pixel geometry (for read-outs), its upright display orientation and the
// outline of its view on the floor (for the top-down view). Pure data.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/config.h"
#include "monitor/image_orientation.h"

namespace tofguard::monitor {

struct CameraView {
  PixelGeometry geometry;
  ImageOrientation orientation;
  // The image border's rays meeting the floor, in order around the image, base frame (x, y)
  // in metres; border pixels whose ray never meets the floor are left out.
  std::vector<Eigen::Vector2d> floor_outline_m;
};

struct RobotView {
  std::vector<CameraView> cameras;  // in config order
};

RobotView MakeRobotView(const engine::RobotConfig& config);

}  // namespace tofguard::monitor
