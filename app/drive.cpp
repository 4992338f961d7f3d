#include "app/drive.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include <Eigen/Geometry>

#include "app/evaluate.h"
#include "app/recording_run.h"
#include "core/yaml_reader.h"
#include "engine/engine.h"
#include "engine/steps.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "hw/swappable_camera.h"
#include "planner/cdl_planner.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// How the ground lifts and tilts the robot where it stands: a drivable ramp or a threshold
// under its wheels and casters (the planar pose is the drive model's; this is the body's).
struct Terrain {
  double z_m = 0.0;
  double pitch_up_rad = 0.0;  // nose up
  double roll_rad = 0.0;      // left side up
};

// The height of what the robot would stand on at (x, y): the floor, a drop's bottom, or the
// top of something it drives over (lower than the contact clearance, or a drivable ramp).
double SupportHeight(const hw::Scene& scene, double x, double y, double clearance_m) {
  if (scene.HazardHeightAt(x, y) >= clearance_m) return 0.0;  // a collision, counted apart
  const hw::RayHit hit = scene.Cast(Eigen::Vector3d(x, y, 5.0), Eigen::Vector3d(0, 0, -1), 10.0);
  return hit.hit ? hit.point.z() : 0.0;
}

Terrain TerrainAt(const hw::Scene& scene, const hw::Pose2& pose, const Footprint& f,
                  const hw::ContactOptions& contact) {
  auto at = [&](double x, double y) {
    const hw::Pose2 p = hw::Compose(pose, hw::Pose2{x, y, 0.0});
    return SupportHeight(scene, p.x_m, p.y_m, contact.clearance_m);
  };
  const double front = at(f.front_m, 0.0), rear = at(-f.rear_m, 0.0);
  const double left = at(0.0, 0.5 * contact.track_m), right = at(0.0, -0.5 * contact.track_m);
  Terrain t;
  t.z_m = 0.25 * (front + rear + left + right);
  t.pitch_up_rad = std::atan2(front - rear, f.front_m + f.rear_m);
  t.roll_rad = std::atan2(left - right, contact.track_m);
  return t;
}

// A sensor's mount on the robot, placed in the course frame by the robot's pose and the
// terrain's lift and tilt, as a Mount again (its Z * Y * X angles, pitch positive down).
Mount AtPose(const Mount& m, const hw::Pose2& pose, const Terrain& terrain = {}) {
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-terrain.pitch_up_rad, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(terrain.roll_rad, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Matrix3d r = body * m.Rotation();
  const Eigen::Vector3d t =
      Eigen::Vector3d(pose.x_m, pose.y_m, terrain.z_m) + body * m.Translation();
  Mount w = m;
  w.x_m = t.x();
  w.y_m = t.y();
  w.z_m = t.z();
  w.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  w.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  w.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return w;
}

// A simulated camera that renders the course from wherever the robot is: the engine sees the
// robot-frame config, the simulator gets the mount placed at the pose, rebuilt by Place()
// between cycles. Killed, it delivers nothing (a scripted fault).
class PosedCamera : public hw::SwappableCamera {
 public:
  PosedCamera(const CameraConfig& config, const hw::SimOptions& sim)
      : SwappableCamera(config), sim_(sim) {}
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    return !dead_ && SwappableCamera::Acquire(cycle, timing, frame);
  }
  void Place(const std::shared_ptr<const hw::Scene>& scene, const hw::Pose2& pose,
             const Terrain& terrain) {
    CameraConfig placed = config();
    placed.mount = AtPose(config().mount, pose, terrain);
    Swap(std::make_unique<hw::SimTofCamera>(placed, scene, sim_));
  }
  void Kill() { dead_ = true; }

 private:
  hw::SimOptions sim_;
  bool dead_ = false;
};

// The laser, likewise; frozen, it repeats its last scan's ranges under new stamps.
class PosedLaser : public hw::LaserScanner {
 public:
  explicit PosedLaser(const LaserConfig& config) : config_(config) {}
  const LaserConfig& config() const override { return config_; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    if (frozen_ && have_last_) {
      *scan = last_;
      scan->cycle = cycle;
      scan->stamp_ns = stamp_ns;
      return true;
    }
    if (!laser_ || !laser_->Acquire(cycle, stamp_ns, scan)) return false;
    last_ = *scan;
    have_last_ = true;
    return true;
  }
  // The scan plane stays level (SimLaser uses the mount's yaw only); it is lifted with the body.
  void Place(const std::shared_ptr<const hw::Scene>& scene, const hw::Pose2& pose,
             const Terrain& terrain) {
    LaserConfig placed = config_;
    placed.mount = AtPose(config_.mount, pose, terrain);
    placed.mount.pitch_rad = 0.0;
    placed.mount.roll_rad = 0.0;
    laser_ = std::make_unique<hw::SimLaser>(placed, scene);
  }
  void Freeze() { frozen_ = true; }

 private:
  LaserConfig config_;
  std::unique_ptr<hw::SimLaser> laser_;
  LaserScan last_;
  bool have_last_ = false;
  bool frozen_ = false;
};

// The wheel odometry's pose, as the engine's obstacle memory reads it.
class DriveOdometry : public hw::OdometrySource {
 public:
  bool Read(uint64_t, int64_t stamp_ns, OdometryPose* pose) override {
    *pose = OdometryPose{true, stamp_ns, pose_.x_m, pose_.y_m, pose_.yaw_rad};
    return true;
  }
  void Set(const hw::Pose2& pose) { pose_ = pose; }

 private:
  hw::Pose2 pose_;
};

class LastScan : public engine::ScanSink {
 public:
  void Consume(const engine::CycleSlot& slot) override {
    scan = slot.scan;
    have = true;
  }
  VirtualScan scan;
  bool have = false;
};

// Where the course has something to hit: a point every 2 cm over every hazard (an object at
// least the contact clearance high, or ground a wheel drops into), named by its object.
struct HazardSamples {
  std::vector<std::string> names;
  std::vector<int> name_of;  // per point
  std::vector<Eigen::Vector2d> points;
};

std::string ObjectAt(const hw::Scene& scene, double x, double y) {
  const hw::RayHit hit = scene.Cast(Eigen::Vector3d(x, y, 5.0), Eigen::Vector3d(0, 0, -1), 10.0);
  if (!hit.hit || hit.object_id == hw::kGroundId) return "drop";
  return scene.ObjectName(hit.object_id);
}

HazardSamples SampleHazards(const hw::Scene& scene, const hw::Course& course,
                            const hw::ContactOptions& contact) {
  double x0 = course.start.x_m, x1 = x0, y0 = course.start.y_m, y1 = y0;
  for (const hw::Pose2& w : course.waypoints) {
    x0 = std::min(x0, w.x_m), x1 = std::max(x1, w.x_m);
    y0 = std::min(y0, w.y_m), y1 = std::max(y1, w.y_m);
  }
  const double pad = 1.5, step = 0.02;
  HazardSamples h;
  std::map<std::string, int> index;
  for (double x = x0 - pad; x <= x1 + pad; x += step) {
    for (double y = y0 - pad; y <= y1 + pad; y += step) {
      const double hz = scene.HazardHeightAt(x, y);
      if (hz < contact.clearance_m && hz > -contact.wheel_drop_m) continue;
      const std::string name = hz > 0 ? ObjectAt(scene, x, y) : "drop";
      auto [it, added] = index.emplace(name, static_cast<int>(h.names.size()));
      if (added) h.names.push_back(name);
      h.name_of.push_back(it->second);
      h.points.emplace_back(x, y);
    }
  }
  return h;
}

// Distance from the course point p to the footprint at `pose`, 0 inside it.
double ToFootprint(const Footprint& f, const hw::Pose2& pose, const Eigen::Vector2d& p) {
  const hw::Pose2 local = hw::Relative(pose, hw::Pose2{p.x(), p.y(), 0.0});
  const double dx = std::max({-f.rear_m - local.x_m, local.x_m - f.front_m, 0.0});
  const double dy = std::max(std::abs(local.y_m) - f.half_width_m, 0.0);
  return std::hypot(dx, dy);
}

// The scene without the objects named in `gone` (pushed aside by a contact).
std::shared_ptr<const hw::Scene> Without(const hw::SceneSpec& spec,
                                         const std::vector<std::string>& gone) {
  hw::SceneSpec s = spec;
  const hw::Scene named(spec);
  auto erase = [&](auto& list, int first_id) {
    std::vector<typename std::decay_t<decltype(list)>::value_type> kept;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string name = named.ObjectName(first_id + static_cast<int>(i));
      if (std::find(gone.begin(), gone.end(), name) == gone.end()) kept.push_back(list[i]);
    }
    const int n = static_cast<int>(list.size());
    list = kept;
    return first_id + n;
  };
  int id = 1;
  id = erase(s.boxes, id);
  id = erase(s.cylinders, id);
  id = erase(s.lying_cylinders, id);
  id = erase(s.tubes, id);
  id = erase(s.wedges, id);
  erase(s.walls, id);
  return std::make_shared<const hw::Scene>(std::move(s));
}

std::string Where(const Footprint& f, const hw::Pose2& pose, double x, double y) {
  const hw::Pose2 local = hw::Relative(pose, hw::Pose2{x, y, 0.0});
  // A corner counts as the side: what a turn sweeps into lies beside the robot.
  if (std::abs(local.y_m) >= f.half_width_m - 0.03) return "side";
  return local.x_m > 0.0 ? "front" : "rear";
}

// The laser's scan as the planner's virtual scan: laser-only runs (no cameras, no governor).
void LaserOnlyScan(const LaserScan& laser, double speed_mps, double blocked_m, VirtualScan* out) {
  out->cycle = laser.cycle;
  out->stamp_ns = laser.stamp_ns;
  out->angle_min_rad = laser.angle_min_rad;
  out->angle_increment_rad = laser.angle_increment_rad;
  out->range_max_m = laser.range_max_m;
  out->range_m.resize(laser.ranges_m.size());
  for (size_t i = 0; i < laser.ranges_m.size(); ++i) {
    const float r = laser.ranges_m[i];
    out->range_m[i] = std::isnan(r) ? static_cast<float>(blocked_m) : r;
  }
  out->max_speed_mps = speed_mps;
}

}  // namespace

DriveResult RunDrive(const DriveOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const hw::Course course = hw::LoadCourseFile(options.course_path);
  robot::DriveConfig drive = robot::LoadDriveConfig(options.drive_config_path);
  engine::RobotConfig config =
      robot::LoadCommandConfig(options.config_path, options.preset, options.overrides);
  if (options.memory) config.processing.memory.enabled = *options.memory;
  if (config.ros2.enabled) {
    throw ConfigError(config.source +
                      ": ros2.enabled: its sensors are ROS 2 topics; drive simulates the robot");
  }
  // The governor promises a stop within the detection distance at its deceleration: a base
  // that brakes less hard would overrun it.
  if (drive.motion.deceleration_mps2 < config.processing.speed.deceleration_mps2) {
    std::ostringstream s;
    s << "motion.deceleration_mps2 " << drive.motion.deceleration_mps2
      << " is below the robot's processing.speed.deceleration_mps2 "
      << config.processing.speed.deceleration_mps2
      << ": the speed governor would promise stops the base cannot make";
    throw ConfigError((options.drive_config_path.empty() ? std::string("config/drive.yaml")
                                                         : options.drive_config_path) +
                      ": " + s.str());
  }
  if (options.speed_mps < 0.0) throw ConfigError("--speed must be > 0");
  const double speed = options.speed_mps > 0.0 ? options.speed_mps : course.speed_mps;
  drive.planner.max_speed_mps = speed;
  if (const std::string p = drive.planner.Validate(); !p.empty())
    throw ConfigError("--speed: " + p);

  DriveResult r;
  r.course = course.name;
  r.memory = !options.laser_only && config.processing.memory.enabled;
  r.mode = options.laser_only ? "laser only" : config.preset + (r.memory ? "+memory" : "");
  r.speed_mps = speed;
  if (course.fault) {
    r.fault = hw::CourseFaultName(course.fault->kind);
    if (!course.fault->camera.empty()) r.fault += " " + course.fault->camera;
  }
  int fault_camera = -1;
  if (course.fault && course.fault->kind == hw::CourseFault::Kind::kCameraDies) {
    for (size_t i = 0; i < config.cameras.size(); ++i) {
      if (config.cameras[i].name == course.fault->camera) fault_camera = static_cast<int>(i);
    }
    if (fault_camera < 0) {
      throw ConfigError(options.course_path + ": course.fault.camera: no camera named '" +
                        course.fault->camera + "' in the robot config");
    }
  }

  std::shared_ptr<const hw::Scene> scene = course.scene;
  const HazardSamples hazards = SampleHazards(*scene, course, drive.contact);
  std::vector<double> clearance(hazards.names.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> touched(hazards.names.size(), false);
  std::vector<std::string> gone;

  // The sensors and the engine.
  std::vector<std::unique_ptr<PosedCamera>> cameras;
  for (const CameraConfig& c : config.cameras) {
    cameras.push_back(std::make_unique<PosedCamera>(c, config.simulation));
  }
  PosedLaser laser(config.laser);
  DriveOdometry odometry_source;
  std::unique_ptr<engine::Engine> engine;
  std::unique_ptr<robot::RecordingWriter> recorder;
  LastScan last;
  std::optional<engine::FloorModels> models;
  if (!options.laser_only) {
    std::string note;
    models = robot::PrepareFloorModels(config, *scene, &note);
    engine::Sensors sensors;
    for (auto& c : cameras) sensors.cameras.push_back(c.get());
    sensors.laser = &laser;
    sensors.odometry = &odometry_source;
    engine::RunSettings settings;
    settings.threads = options.threads;
    settings.modeled_processing_s = drive.processing_s;
    engine =
        std::make_unique<engine::Engine>(config, sensors, settings, models ? &*models : nullptr);
    if (!options.record_dir.empty()) {
      robot::RunOptions run;
      run.record_dir = options.record_dir;
      recorder = StartRunRecording(run, config, models ? &*models : nullptr, false);
      engine->AddSink(recorder.get());
    }
    engine->AddSink(&last);
  } else if (!options.record_dir.empty()) {
    throw ConfigError("--record: a laser-only drive has no camera data to record");
  }

  planner::CdlPlanner planner(drive.planner, config.footprint, config.laser.mount);
  hw::DiffDrive base(course.start, drive.motion);
  hw::WheelOdometry wheels(course.start, drive.odometry);
  const double period = 1.0 / config.rate_hz;
  const int substeps = 10;
  size_t waypoint = 0;
  LaserScan laser_scan;
  VirtualScan laser_only_scan;
  uint64_t cycle = 0;

  for (;; ++cycle) {
    const double t = cycle * period;
    if (t > course.time_limit_s) break;
    if (course.fault && t >= course.fault->at_s) {
      if (fault_camera >= 0) cameras[fault_camera]->Kill();
      if (course.fault->kind == hw::CourseFault::Kind::kLaserFreezes) laser.Freeze();
    }
    // Sense from the true pose, lifted and tilted by what the robot stands on.
    const Terrain terrain = TerrainAt(*scene, base.pose(), config.footprint, drive.contact);
    laser.Place(scene, base.pose(), terrain);
    odometry_source.Set(wheels.pose());
    const VirtualScan* scan = nullptr;
    if (options.laser_only) {
      const int64_t stamp = static_cast<int64_t>(std::llround(t * 1e9));
      if (!laser.Acquire(cycle, stamp, &laser_scan)) {
        engine::BlankLaserScan(config.laser, cycle, stamp, &laser_scan);
      }
      LaserOnlyScan(laser_scan, speed, config.processing.merge.laser_blocked_range_m,
                    &laser_only_scan);
      scan = &laser_only_scan;
    } else {
      for (auto& c : cameras) c->Place(scene, base.pose(), terrain);
      engine->Run(1);
      if (!last.have) throw std::runtime_error("drive: the engine delivered no scan");
      scan = &last.scan;
    }

    // Plan on the scan and the odometry.
    const hw::Pose2 goal_local = hw::Relative(wheels.pose(), course.waypoints[waypoint]);
    const planner::Command cmd =
        planner.Plan(*scan, planner::Motion{base.v_mps(), base.w_radps()},
                     Eigen::Vector2d(goal_local.x_m, goal_local.y_m), period);

    DriveSample sample;
    sample.t_s = t;
    sample.pose = base.pose();
    sample.odometry = wheels.pose();
    sample.v_mps = base.v_mps();
    sample.w_radps = base.w_radps();
    sample.governed_mps = scan->max_speed_mps;
    sample.note = cmd.note;
    if (scan->max_speed_mps == 0.0) ++r.stop_scans;
    // Detections: the scan's camera beams at the true pose.
    {
      const Mount lm = AtPose(config.laser.mount, base.pose());
      for (size_t b = 0; b < scan->tof_range_m.size() && !options.laser_only; ++b) {
        const float range = scan->tof_range_m[b];
        if (!std::isfinite(range) || scan->degraded[b] != 0) continue;
        const double a = lm.yaw_rad + scan->angle_min_rad + b * scan->angle_increment_rad;
        const std::array<float, 2> p{static_cast<float>(lm.x_m + range * std::cos(a)),
                                     static_cast<float>(lm.y_m + range * std::sin(a))};
        if (scan->remembered[b] != 0) {
          ++sample.remembered_beams;
          if (cycle % 5 == 0) r.remembered.push_back(p);
        } else if (cycle % 2 == 0) {
          r.detections.push_back(p);
        }
      }
    }
    r.samples.push_back(sample);

    if (cmd.goal_reached) {
      if (waypoint + 1 >= course.waypoints.size()) {
        r.goal_reached = true;
        break;
      }
      ++waypoint;
    }
    // A needless stop: commanded to stand with nothing of the course near, every sensor in (a
    // stop for a sensor fault is the fail-safe's, counted in stop_scans).
    if (cmd.v_mps == 0.0 && std::abs(cmd.w_radps) < 1e-9 && !cmd.goal_reached &&
        !scan->degraded_any && scan->max_speed_mps > 0.0) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& p : hazards.points) {
        nearest = std::min(nearest, ToFootprint(config.footprint, base.pose(), p));
      }
      if (nearest > drive.needless_stop_clearance_m) ++r.needless_stop_cycles;
    }

    // Move, checking the footprint every substep.
    bool fell = false;
    for (int k = 0; k < substeps && !fell; ++k) {
      double ds = 0.0, dyaw = 0.0;
      base.Step(cmd.v_mps, cmd.w_radps, period / substeps, &ds, &dyaw);
      wheels.Update(ds, dyaw);
      r.path_m += std::abs(ds);
      for (size_t i = 0; i < hazards.points.size(); ++i) {
        const int h = hazards.name_of[i];
        clearance[h] =
            std::min(clearance[h], ToFootprint(config.footprint, base.pose(), hazards.points[i]));
      }
      const hw::Contact contact =
          hw::FootprintContact(*scene, base.pose(), config.footprint, drive.contact);
      if (!contact.any) continue;
      DriveContact c;
      c.t_s = t + (k + 1) * period / substeps;
      c.speed_mps = base.v_mps();
      c.x_m = contact.x_m;
      c.y_m = contact.y_m;
      if (contact.drop) {
        c.object = "drop";
        c.where = "wheel drop";
        fell = true;
      } else {
        c.object = ObjectAt(*scene, contact.x_m, contact.y_m);
        c.where = Where(config.footprint, base.pose(), contact.x_m, contact.y_m);
        // The bumper pushes it aside: the drive goes on without it.
        gone.push_back(c.object);
        scene = Without(course.scene->spec(), gone);
      }
      for (size_t h = 0; h < hazards.names.size(); ++h) {
        if (hazards.names[h] == c.object) touched[h] = true;
      }
      r.contacts.push_back(c);
    }
    if (fell) {
      r.fell = true;
      ++cycle;
      break;
    }
  }

  r.cycles = static_cast<int>(r.samples.size());
  r.time_s = r.samples.empty() ? 0.0 : r.samples.back().t_s;
  r.odometry_error_m =
      std::hypot(wheels.pose().x_m - base.pose().x_m, wheels.pose().y_m - base.pose().y_m);
  for (size_t h = 0; h < hazards.names.size(); ++h) {
    r.hazards.push_back(HazardPass{hazards.names[h], clearance[h], touched[h]});
  }
  if (recorder) recorder->Close();
  const bool contact_free = r.contacts.empty();
  r.passed = contact_free && (r.goal_reached || !course.must_reach_goal);
  if (!contact_free) {
    const DriveContact& c = r.contacts.front();
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << c.object << " hit (" << c.where << ", "
      << c.speed_mps << " m/s)";
    if (r.contacts.size() > 1) s << " and " << r.contacts.size() - 1 << " more";
    r.verdict = s.str();
  } else if (r.goal_reached) {
    r.verdict = "goal reached";
  } else {
    r.verdict = course.must_reach_goal ? "goal not reached" : "stopped short, no contact";
  }
  r.wall_s = SecondsSince(wall_start);
  return r;
}

}  // namespace tofguard::app

namespace tofguard::app {

nlohmann::json DriveJson(const DriveResult& r) {
  nlohmann::json j;
  j["course"] = r.course;
  j["mode"] = r.mode;
  j["memory"] = r.memory;
  j["fault"] = r.fault;
  j["speed_mps"] = r.speed_mps;
  j["passed"] = r.passed;
  j["verdict"] = r.verdict;
  j["goal_reached"] = r.goal_reached;
  j["fell"] = r.fell;
  j["time_s"] = r.time_s;
  j["path_m"] = r.path_m;
  j["cycles"] = r.cycles;
  j["needless_stop_cycles"] = r.needless_stop_cycles;
  j["stop_scans"] = r.stop_scans;
  j["odometry_error_m"] = r.odometry_error_m;
  j["wall_s"] = r.wall_s;
  j["contacts"] = nlohmann::json::array();
  for (const DriveContact& c : r.contacts) {
    j["contacts"].push_back({{"t_s", c.t_s},
                             {"object", c.object},
                             {"where", c.where},
                             {"speed_mps", c.speed_mps},
                             {"x_m", c.x_m},
                             {"y_m", c.y_m}});
  }
  j["hazards"] = nlohmann::json::array();
  for (const HazardPass& h : r.hazards) {
    j["hazards"].push_back(
        {{"object", h.object}, {"min_clearance_m", h.min_clearance_m}, {"touched", h.touched}});
  }
  j["samples"] = nlohmann::json::array();
  for (const DriveSample& s : r.samples) {
    j["samples"].push_back({{"t_s", s.t_s},
                            {"x_m", s.pose.x_m},
                            {"y_m", s.pose.y_m},
                            {"yaw_rad", s.pose.yaw_rad},
                            {"odom_x_m", s.odometry.x_m},
                            {"odom_y_m", s.odometry.y_m},
                            {"odom_yaw_rad", s.odometry.yaw_rad},
                            {"v_mps", s.v_mps},
                            {"w_radps", s.w_radps},
                            {"governed_mps", s.governed_mps},
                            {"remembered_beams", s.remembered_beams},
                            {"note", s.note}});
  }
  return j;
}

void PrintDrive(std::ostream& out, const DriveResult& r) {
  out << std::fixed << std::setprecision(2);
  out << "drive " << r.course << " (" << r.mode << (r.fault.empty() ? "" : ", fault " + r.fault)
      << ") at " << r.speed_mps << " m/s: " << (r.passed ? "PASSED" : "FAILED") << ", " << r.verdict
      << "\n";
  out << "  time " << std::setprecision(1) << r.time_s << " s, path " << std::setprecision(2)
      << r.path_m << " m, " << r.cycles << " cycles, " << r.needless_stop_cycles
      << " needless stop cycles, " << r.stop_scans << " stop scans, odometry off by "
      << std::setprecision(3) << r.odometry_error_m << " m\n";
  for (const DriveContact& c : r.contacts) {
    out << "  contact at " << std::setprecision(1) << c.t_s << " s: " << c.object << ", " << c.where
        << ", " << std::setprecision(2) << c.speed_mps << " m/s, at (" << c.x_m << ", " << c.y_m
        << ")\n";
  }
  out << "  nearest approach:";
  for (const HazardPass& h : r.hazards) {
    out << " " << h.object << " " << std::setprecision(2)
        << (std::isfinite(h.min_clearance_m) ? h.min_clearance_m : -1.0) << " m"
        << (h.touched ? " (hit)" : "") << ";";
  }
  out << "\n";
}

std::vector<DriveResult> RunDriveMatrix(const DriveMatrixOptions& options) {
  struct Mode {
    bool laser_only;
    std::string preset;
    bool memory;
  };
  const std::vector<Mode> modes = {{true, "", false},
                                   {false, "A", false},
                                   {false, "A", true},
                                   {false, "", false},
                                   {false, "", true}};
  std::vector<DriveOptions> runs;
  for (const std::string& path : YamlPaths(options.courses, options.course_dir, "course")) {
    for (const Mode& m : modes) {
      DriveOptions d = options.base;
      d.course_path = path;
      d.laser_only = m.laser_only;
      if (!m.preset.empty()) d.preset = m.preset;
      d.memory = m.memory;
      runs.push_back(d);
    }
  }
  std::vector<DriveResult> results(runs.size());
  std::vector<std::string> errors(runs.size());
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < runs.size(); i = next++) {
      try {
        results[i] = RunDrive(runs[i]);
      } catch (const std::exception& e) {
        errors[i] = runs[i].course_path + ": " + e.what();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, options.jobs); ++k) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  for (const std::string& e : errors) {
    if (!e.empty()) throw ConfigError(e);
  }
  return results;
}

void PrintDriveMatrix(std::ostream& out, const std::vector<DriveResult>& results) {
  // Courses down, modes across, in the order run; a cell: the verdict, the contacts (object,
  // where, speed) or how it ended, and the time.
  std::vector<std::string> courses, modes;
  auto add = [](std::vector<std::string>* list, const std::string& s) {
    if (std::find(list->begin(), list->end(), s) == list->end()) list->push_back(s);
  };
  for (const DriveResult& r : results) {
    add(&courses, r.course + (r.fault.empty() ? "" : " (" + r.fault + ")"));
    add(&modes, r.mode);
  }
  out << "| course |";
  for (const std::string& m : modes) out << " " << m << " |";
  out << "\n|---|";
  for (size_t i = 0; i < modes.size(); ++i) out << "---|";
  out << "\n";
  for (const std::string& course : courses) {
    out << "| " << course << " |";
    for (const std::string& mode : modes) {
      std::ostringstream cell;
      cell << std::fixed;
      for (const DriveResult& r : results) {
        if (r.mode != mode || r.course + (r.fault.empty() ? "" : " (" + r.fault + ")") != course) {
          continue;
        }
        cell << (r.passed ? "pass" : "**FAIL**") << ": ";
        if (!r.contacts.empty()) {
          for (size_t k = 0; k < r.contacts.size(); ++k) {
            const DriveContact& c = r.contacts[k];
            cell << (k ? ", " : "") << c.object << " " << c.where << " " << std::setprecision(2)
                 << c.speed_mps << " m/s";
          }
        } else {
          cell << (r.goal_reached ? "goal" : (r.fell ? "fell" : "stopped"));
        }
        cell << ", " << std::setprecision(1) << r.time_s << " s";
        if (r.needless_stop_cycles > 0) cell << ", " << r.needless_stop_cycles << " needless";
      }
      out << " " << cell.str() << " |";
    }
    out << "\n";
  }
}

}  // namespace tofguard::app
