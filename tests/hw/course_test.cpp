#include "hw/course.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"

namespace tofguard::hw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    ParseCourse(text, "c.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every shipped course loads, starts clear of its objects and has a waypoint to drive to.
TEST(CourseTest, EveryShippedCourseLoadsAndStartsClear) {
  int courses = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(TOFGUARD_SOURCE_DIR) + "/config/courses")) {
    const Course c = LoadCourseFile(entry.path().string());
    ++courses;
    EXPECT_FALSE(c.waypoints.empty()) << entry.path();
    EXPECT_FALSE(FootprintContact(*c.scene, c.start, Footprint{}).any) << entry.path();
  }
  EXPECT_EQ(courses, 9);
}

TEST(CourseTest, ReadsStartWaypointsAndSpeed) {
  const Course c = ParseCourse(
      "name: t\nboxes:\n  - {x_m: 1, y_m: 0, size_x_m: 0.1, size_y_m: 0.1, height_m: 0.1, "
      "reflectivity: 0.5}\ncourse:\n  start: {x_m: -1, y_m: 0.5, yaw_deg: 90}\n  waypoints:\n"
      "    - {x_m: 2, y_m: 0}\n    - {x_m: 3, y_m: 1}\n  speed_mps: 0.3\n",
      "t.yaml");
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.scene->spec().boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(c.start.x_m, -1.0);
  EXPECT_NEAR(c.start.yaw_rad, M_PI / 2, 1e-12);
  ASSERT_EQ(c.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(c.waypoints[1].y_m, 1.0);
  EXPECT_DOUBLE_EQ(c.speed_mps, 0.3);
}

TEST(CourseTest, BadCoursesNameFileLineAndKey) {
  EXPECT_THAT(ErrorOf("name: t\n"), AllOf(HasSubstr("c.yaml"), HasSubstr("course")));
  EXPECT_THAT(ErrorOf("course:\n  start: {x_m: 0, y_m: 0}\n"),
              AllOf(HasSubstr("c.yaml:"), HasSubstr("waypoints")));
  EXPECT_THAT(ErrorOf("course:\n  start: {x_m: 0}\n  waypoints: [{x_m: 1, y_m: 0}]\n"),
              AllOf(HasSubstr("c.yaml:2"), HasSubstr("y_m")));
  EXPECT_THAT(ErrorOf("course:\n  start: {x_m: 0, y_m: 0}\n  waypoints: [{x_m: 1, y_m: 0}]\n"
                      "  speed_mps: 9\n"),
              AllOf(HasSubstr("c.yaml:4"), HasSubstr("speed_mps")));
  EXPECT_THAT(ErrorOf("course:\n  start: {x_m: 0, y_m: 0}\n  waypoints: [{x_m: 1, y_m: 0}]\n"
                      "  goal: 3\n"),
              HasSubstr("goal"));
  // A scripted fault: its kind, and the camera a camera fault needs.
  const std::string base = "course:\n  start: {x_m: 0, y_m: 0}\n  waypoints: [{x_m: 1, y_m: 0}]\n";
  EXPECT_THAT(ErrorOf(base + "  fault: {at_s: 1, kind: camera_explodes}\n"),
              AllOf(HasSubstr("c.yaml:4"), HasSubstr("kind"), HasSubstr("laser_freezes")));
  EXPECT_THAT(ErrorOf(base + "  fault: {at_s: 1, kind: camera_dies}\n"),
              AllOf(HasSubstr("c.yaml:4"), HasSubstr("camera")));
  EXPECT_THAT(ErrorOf(base + "  fault: {at_s: 500, kind: laser_freezes}\n"),
              AllOf(HasSubstr("c.yaml:4"), HasSubstr("at_s")));
  const Course c = ParseCourse(base +
                                   "  must_reach_goal: false\n  fault: {at_s: 2, kind: "
                                   "camera_dies, camera: left}\n",
                               "c.yaml");
  EXPECT_FALSE(c.must_reach_goal);
  ASSERT_TRUE(c.fault.has_value());
  EXPECT_EQ(c.fault->kind, CourseFault::Kind::kCameraDies);
  EXPECT_EQ(c.fault->camera, "left");
  EXPECT_DOUBLE_EQ(c.fault->at_s, 2.0);
  // A scene error is a scene error, with its line.
  EXPECT_THAT(ErrorOf("boxes:\n  - {x_m: 1, y_m: 0, size_x_m: -1, size_y_m: 0.1, height_m: 0.1, "
                      "reflectivity: 0.5}\ncourse:\n  start: {x_m: 0, y_m: 0}\n  waypoints: "
                      "[{x_m: 1, y_m: 0}]\n"),
              AllOf(HasSubstr("c.yaml:2"), HasSubstr("size_x_m")));
}

}  // namespace
}  // namespace tofguard::hw
