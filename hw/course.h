// A course for the closed-loop drive (docs/drive.md): a static scene, where the robot starts,
// the waypoints it drives through and its top speed. A course file is a scene file
// (hw/scene.h) with one more key:
//   course: {start: {x_m, y_m, yaw_deg?}, waypoints: [{x_m, y_m}, ...], speed_mps?,
//            time_limit_s?, must_reach_goal?, fault?: {at_s, kind, camera?}}
// in the scene's frame (the odometry frame at the start). Validated like a scene: every error
// names file, line and key.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hw/drive_model.h"
#include "hw/scene.h"

namespace tofguard::hw {

// A sensor fault scripted into a drive: from at_s on, the camera named `camera` delivers
// nothing (kCameraDies), or the laser repeats its last scan (kLaserFreezes).
struct CourseFault {
  enum class Kind { kCameraDies, kLaserFreezes };
  Kind kind = Kind::kCameraDies;
  double at_s = 0.0;
  std::string camera;  // kCameraDies: the camera's name in the robot config
};
const char* CourseFaultName(CourseFault::Kind kind);  // "camera_dies", "laser_freezes"

struct Course {
  std::string name;
  std::shared_ptr<const Scene> scene;
  Pose2 start;
  std::vector<Pose2> waypoints;  // yaw unused
  double speed_mps = 0.4;        // the thesis's test drive
  double time_limit_s = 120.0;   // a drive not done by then has failed
  // A course passes with no contact and, when this is set, the last waypoint reached; a course
  // that should end in a stop (a shoe blocking a passage, a sensor fault) clears it.
  bool must_reach_goal = true;
  std::optional<CourseFault> fault;
};

inline constexpr int kMaxWaypoints = 100;

// Throws ConfigError naming `source`, the line and the key.
Course ParseCourse(const std::string& yaml_text, const std::string& source);
Course LoadCourseFile(const std::string& path);

}  // namespace tofguard::hw
