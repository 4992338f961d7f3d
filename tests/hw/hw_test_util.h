// Literal sensor configurations and scene helpers shared by the hw tests. The default camera
// and laser configs repeat config/robots/default.yaml (the robot config loader lives in
// engine/, which these tests do not link).
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "core/robot_model.h"
#include "hw/scene.h"

namespace tofguard::hw::testing {

inline double Deg(double d) { return d * M_PI / 180.0; }

// The thesis mount as in config/robots/default.yaml: portrait, mirrored, 0.40 m high, 45 deg
// down, turned 5 deg outwards (SPEC §2, docs/robot.md).
inline CameraConfig DefaultCamera(bool left) {
  CameraConfig c;
  c.name = left ? "left" : "right";
  c.sensor_id = left ? 0 : 1;
  c.intrinsics.rotation_deg = 90;
  c.intrinsics.mirror = true;
  c.mount.x_m = 0.18;
  c.mount.y_m = left ? 0.08 : -0.08;
  c.mount.z_m = 0.40;
  c.mount.yaw_rad = Deg(left ? 5.0 : -5.0);
  c.mount.pitch_rad = Deg(45.0);
  c.integration_s = 450e-6;
  c.seed = left ? 11 : 23;
  return c;
}

// An upright landscape camera at height z_m looking straight along +x: the optical axis meets
// a wall face at x = D at range D (the centre pixels are half a pixel, 0.3 deg, off the axis).
inline CameraConfig ForwardCamera(double z_m) {
  CameraConfig c;
  c.name = "forward";
  c.mount.z_m = z_m;
  c.seed = 5;
  return c;
}

inline LaserConfig DefaultLaser() {
  LaserConfig l;
  l.mount.x_m = 0.18;
  l.mount.z_m = 0.30;
  return l;
}

inline std::shared_ptr<const Scene> SceneFromYaml(const std::string& yaml) {
  return std::make_shared<const Scene>(ParseScene(yaml, "test.yaml"));
}

inline std::string SceneFile(const std::string& name) {
  return std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + name;
}

}  // namespace tofguard::hw::testing
