// A course for the closed-loop drive (docs/drive.md): a static scene, where the robot starts,
// the waypoints it drives through and its top speed. A course file is a scene file
// (hw/scene.h) with one more key:
//   course: {start: {x_m, y_m, yaw_deg?}, waypoints: [{x_m, y_m}, ...], speed_mps?,
//            time_limit_s?}
// in the scene's frame (the odometry frame at the start). Validated like a scene: every error
// names file, line and key.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hw/drive_model.h"
#include "hw/scene.h"

namespace tofguard::hw {

struct Course {
  std::string name;
  std::shared_ptr<const Scene> scene;
  Pose2 start;
  std::vector<Pose2> waypoints;  // yaw unused
  double speed_mps = 0.4;        // the thesis's test drive
  double time_limit_s = 120.0;   // a drive not done by then has failed
};

inline constexpr int kMaxWaypoints = 100;

// Throws ConfigError naming `source`, the line and the key.
Course ParseCourse(const std::string& yaml_text, const std::string& source);
Course LoadCourseFile(const std::string& path);

}  // namespace tofguard::hw
