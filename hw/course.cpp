#include "hw/course.h"

#include <cmath>
#include <stdexcept>

#include "core/yaml_reader.h"

namespace tofguard::hw {

namespace {

constexpr double kMaxCoordinate = 100.0;  // metres from the scene's origin

}  // namespace

const char* CourseFaultName(CourseFault::Kind kind) {
  return kind == CourseFault::Kind::kCameraDies ? "camera_dies" : "laser_freezes";
}

Course ParseCourse(const std::string& yaml_text, const std::string& source) {
  YamlMap root(ParseYaml(yaml_text, source), source, "");
  SceneSpec spec = ReadSceneSpec(root);
  Course course;
  course.name = spec.name;
  {
    YamlMap c = root.Map("course");
    {
      YamlMap start = c.Map("start");
      course.start.x_m = start.RequiredDouble("x_m", -kMaxCoordinate, kMaxCoordinate);
      course.start.y_m = start.RequiredDouble("y_m", -kMaxCoordinate, kMaxCoordinate);
      course.start.yaw_rad = start.Double("yaw_deg", 0.0, -180.0, 180.0) * M_PI / 180.0;
      start.Finish();
    }
    std::vector<YamlMap> points = c.MapList("waypoints");
    if (points.empty()) c.Fail("waypoints", "needs at least one waypoint");
    if (points.size() > static_cast<size_t>(kMaxWaypoints)) {
      c.Fail("waypoints", "more than " + std::to_string(kMaxWaypoints) + " waypoints");
    }
    for (YamlMap& p : points) {
      Pose2 w;
      w.x_m = p.RequiredDouble("x_m", -kMaxCoordinate, kMaxCoordinate);
      w.y_m = p.RequiredDouble("y_m", -kMaxCoordinate, kMaxCoordinate);
      p.Finish();
      course.waypoints.push_back(w);
    }
    course.speed_mps = c.Double("speed_mps", course.speed_mps, 0.01, 2.0);
    course.time_limit_s = c.Double("time_limit_s", course.time_limit_s, 1.0, 3600.0);
    course.must_reach_goal = c.Bool("must_reach_goal", course.must_reach_goal);
    if (c.Has("fault")) {
      YamlMap f = c.Map("fault");
      CourseFault fault;
      fault.at_s = f.RequiredDouble("at_s", 0.0, course.time_limit_s);
      if (!f.Has("kind")) f.Fail("kind", "is required");
      const std::string kind = f.Choice("kind", "", {"camera_dies", "laser_freezes"});
      if (kind == CourseFaultName(CourseFault::Kind::kCameraDies)) {
        fault.kind = CourseFault::Kind::kCameraDies;
        if (!f.Has("camera")) f.Fail("camera", "is required for camera_dies");
        fault.camera = f.String("camera", "");
      } else {
        fault.kind = CourseFault::Kind::kLaserFreezes;
      }
      f.Finish();
      course.fault = fault;
    }
    c.Finish();
  }
  root.Finish();
  try {
    course.scene = std::make_shared<const Scene>(std::move(spec));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return course;
}

Course LoadCourseFile(const std::string& path) { return ParseCourse(ReadTextFile(path), path); }

}  // namespace tofguard::hw
