// The default robot's left camera (config/robots/default.yaml, docs/robot.md): portrait,
// mirrored, 0.40 m up, 45 deg down, 5 deg outwards. For node tests and kernel benches, which
// do not link the config reader.
#pragma once

#include <numbers>

#include "core/robot_model.h"

namespace tofguard::test {

inline PixelGeometry DefaultLeftCameraGeometry(int width = 64, int height = 48) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  CameraIntrinsics in;
  in.width = width;
  in.height = height;
  in.rotation_deg = 90;
  in.mirror = true;
  Mount mount;
  mount.x_m = 0.18;
  mount.y_m = 0.08;
  mount.z_m = 0.40;
  mount.yaw_rad = 5.0 * kDeg;
  mount.pitch_rad = 45.0 * kDeg;
  return ComputePixelGeometry(in, mount);
}

}  // namespace tofguard::test
