// The drive tests' course: a 12 cm box 1 m ahead, under the laser's plane (0.30 m), the goal
// 2 m beyond the start, `time_limit_s` to get there; written under `name` in the test temp
// directory.
#pragma once

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace tofguard::test {

inline std::string WriteLowBoxCourse(const std::string& name, double time_limit_s = 3.5) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << "name: low_box\nfloor: {reflectivity: 0.5}\nboxes:\n"
                         "  - {name: box, x_m: 1.0, y_m: 0.0, size_x_m: 0.15, size_y_m: 0.3, "
                         "height_m: 0.12, reflectivity: 0.6}\n"
                         "course:\n  start: {x_m: 0, y_m: 0}\n  waypoints: [{x_m: 2.0, y_m: 0}]\n"
                         "  time_limit_s: "
                      << time_limit_s << "\n  must_reach_goal: false\n";
  return path;
}

}  // namespace tofguard::test
