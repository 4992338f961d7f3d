#include "robot/drive_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/yaml_reader.h"
#include "engine/steps.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "hw/swappable_camera.h"
#include "planner/cdl_planner.h"
#include "robot/recording_writer.h"
#include "robot/simulated_robot.h"

namespace tofguard::robot {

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

// Everything a drive keeps from cycle to cycle besides its result.
struct DriveSession::Sensors {
  Sensors(const engine::RobotConfig& config, const DriveConfig& drive, const hw::Course& course)
      : laser(config.laser),
        planner(drive.planner, config.footprint, config.laser.mount),
        base(course.start, drive.motion),
        wheels(course.start, drive.odometry) {
    for (const CameraConfig& c : config.cameras) {
      cameras.push_back(std::make_unique<PosedCamera>(c, config.simulation));
    }
  }

  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  std::shared_ptr<const hw::Scene> scene;  // without what contacts pushed aside
  HazardSamples hazards;
  std::vector<double> clearance;
  std::vector<bool> touched;
  std::vector<std::string> gone;
  std::vector<std::unique_ptr<PosedCamera>> cameras;
  PosedLaser laser;
  DriveOdometry odometry;
  std::unique_ptr<RecordingWriter> recorder;
  LastScan last;
  planner::CdlPlanner planner;
  hw::DiffDrive base;
  hw::WheelOdometry wheels;
  int fault_camera = -1;
  size_t waypoint = 0;
  LaserScan laser_scan;
  VirtualScan laser_only_scan;
  uint64_t cycle = 0;
};

DriveSession::DriveSession(const DriveOptions& options)
    : options_(options),
      course_(hw::LoadCourseFile(options.course_path)),
      drive_(LoadDriveConfig(options.drive_config_path)),
      config_(LoadCommandConfig(options.config_path, options.preset, options.overrides)) {
  if (options.memory) config_.processing.memory.enabled = *options.memory;
  if (config_.ros2.enabled) {
    throw ConfigError(config_.source +
                      ": ros2.enabled: its sensors are ROS 2 topics; drive simulates the robot");
  }
  // The governor promises a stop within the detection distance at its deceleration: a base
  // that brakes less hard would overrun it.
  if (drive_.motion.deceleration_mps2 < config_.processing.speed.deceleration_mps2) {
    std::ostringstream s;
    s << "motion.deceleration_mps2 " << drive_.motion.deceleration_mps2
      << " is below the robot's processing.speed.deceleration_mps2 "
      << config_.processing.speed.deceleration_mps2
      << ": the speed governor would promise stops the base cannot make";
    throw ConfigError((options.drive_config_path.empty() ? std::string("config/drive.yaml")
                                                         : options.drive_config_path) +
                      ": " + s.str());
  }
  if (options.speed_mps < 0.0) throw ConfigError("--speed must be > 0");
  const double speed = options.speed_mps > 0.0 ? options.speed_mps : course_.speed_mps;
  drive_.planner.max_speed_mps = speed;
  if (const std::string p = drive_.planner.Validate(); !p.empty()) {
    throw ConfigError("--speed: " + p);
  }

  DriveResult& r = result_;
  r.course = course_.name;
  r.memory = !options.laser_only && config_.processing.memory.enabled;
  r.mode = options.laser_only ? "laser only" : config_.preset + (r.memory ? "+memory" : "");
  r.speed_mps = speed;
  if (course_.fault) {
    r.fault = hw::CourseFaultName(course_.fault->kind);
    if (!course_.fault->camera.empty()) r.fault += " " + course_.fault->camera;
  }
  sensors_ = std::make_unique<Sensors>(config_, drive_, course_);
  Sensors& s = *sensors_;
  if (course_.fault && course_.fault->kind == hw::CourseFault::Kind::kCameraDies) {
    for (size_t i = 0; i < config_.cameras.size(); ++i) {
      if (config_.cameras[i].name == course_.fault->camera) s.fault_camera = static_cast<int>(i);
    }
    if (s.fault_camera < 0) {
      throw ConfigError(options.course_path + ": course.fault.camera: no camera named '" +
                        course_.fault->camera + "' in the robot config");
    }
  }
  s.scene = course_.scene;
  s.hazards = SampleHazards(*s.scene, course_, drive_.contact);
  s.clearance.assign(s.hazards.names.size(), std::numeric_limits<double>::infinity());
  s.touched.assign(s.hazards.names.size(), false);

  if (!options.laser_only) {
    std::string note;
    models_ = PrepareFloorModels(config_, *s.scene, &note);
    engine::Sensors sensors;
    for (auto& c : s.cameras) sensors.cameras.push_back(c.get());
    sensors.laser = &s.laser;
    sensors.odometry = &s.odometry;
    engine::RunSettings settings;
    settings.threads = options.threads;
    settings.modeled_processing_s = drive_.processing_s;
    engine_ =
        std::make_unique<engine::Engine>(config_, sensors, settings, models_ ? &*models_ : nullptr);
    if (!options.record_dir.empty()) {
      s.recorder = std::make_unique<RecordingWriter>(
          options.record_dir, config_, models_ ? &*models_ : nullptr, RecordingOptions{});
      engine_->AddSink(s.recorder.get());
    }
    engine_->AddSink(&s.last);
  } else if (!options.record_dir.empty()) {
    throw ConfigError("--record: a laser-only drive has no camera data to record");
  }
  Publish();
}

DriveSession::~DriveSession() {
  engine_.reset();  // before the sensors and sinks it uses
}

bool DriveSession::Step() {
  if (result_.finished) return false;
  Sensors& s = *sensors_;
  DriveResult& r = result_;
  const double period = 1.0 / config_.rate_hz;
  const int substeps = 10;
  const uint64_t cycle = s.cycle++;
  const double t = cycle * period;
  if (t > course_.time_limit_s) {
    Finish();
    return false;
  }
  if (course_.fault && t >= course_.fault->at_s) {
    if (s.fault_camera >= 0) s.cameras[s.fault_camera]->Kill();
    if (course_.fault->kind == hw::CourseFault::Kind::kLaserFreezes) s.laser.Freeze();
  }
  // Sense from the true pose, lifted and tilted by what the robot stands on.
  const Terrain terrain = TerrainAt(*s.scene, s.base.pose(), config_.footprint, drive_.contact);
  s.laser.Place(s.scene, s.base.pose(), terrain);
  s.odometry.Set(s.wheels.pose());
  const VirtualScan* scan = nullptr;
  if (options_.laser_only) {
    const int64_t stamp = static_cast<int64_t>(std::llround(t * 1e9));
    if (!s.laser.Acquire(cycle, stamp, &s.laser_scan)) {
      engine::BlankLaserScan(config_.laser, cycle, stamp, &s.laser_scan);
    }
    LaserOnlyScan(s.laser_scan, r.speed_mps, config_.processing.merge.laser_blocked_range_m,
                  &s.laser_only_scan);
    scan = &s.laser_only_scan;
  } else {
    for (auto& c : s.cameras) c->Place(s.scene, s.base.pose(), terrain);
    engine_->Run(1);
    if (!s.last.have) throw std::runtime_error("drive: the engine delivered no scan");
    scan = &s.last.scan;
  }

  // Plan on the scan and the odometry.
  const hw::Pose2 goal_local = hw::Relative(s.wheels.pose(), course_.waypoints[s.waypoint]);
  const planner::Command cmd =
      s.planner.Plan(*scan, planner::Motion{s.base.v_mps(), s.base.w_radps()},
                     Eigen::Vector2d(goal_local.x_m, goal_local.y_m), period);

  DriveSample sample;
  sample.t_s = t;
  sample.pose = s.base.pose();
  sample.odometry = s.wheels.pose();
  sample.v_mps = s.base.v_mps();
  sample.w_radps = s.base.w_radps();
  sample.governed_mps = scan->max_speed_mps;
  sample.note = cmd.note;
  if (scan->max_speed_mps == 0.0) ++r.stop_scans;
  // Detections: the scan's camera beams at the true pose.
  {
    const Mount lm = AtPose(config_.laser.mount, s.base.pose());
    for (size_t b = 0; b < scan->tof_range_m.size() && !options_.laser_only; ++b) {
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
    if (s.waypoint + 1 >= course_.waypoints.size()) {
      r.goal_reached = true;
      Finish();
      return false;
    }
    ++s.waypoint;
  }
  // A needless stop: commanded to stand with nothing of the course near, every sensor in (a
  // stop for a sensor fault is the fail-safe's, counted in stop_scans).
  if (cmd.v_mps == 0.0 && std::abs(cmd.w_radps) < 1e-9 && !cmd.goal_reached &&
      !scan->degraded_any && scan->max_speed_mps > 0.0) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : s.hazards.points) {
      nearest = std::min(nearest, ToFootprint(config_.footprint, s.base.pose(), p));
    }
    if (nearest > drive_.needless_stop_clearance_m) ++r.needless_stop_cycles;
  }

  // Move, checking the footprint every substep.
  for (int k = 0; k < substeps && !r.fell; ++k) {
    double ds = 0.0, dyaw = 0.0;
    s.base.Step(cmd.v_mps, cmd.w_radps, period / substeps, &ds, &dyaw);
    s.wheels.Update(ds, dyaw);
    r.path_m += std::abs(ds);
    for (size_t i = 0; i < s.hazards.points.size(); ++i) {
      const int h = s.hazards.name_of[i];
      s.clearance[h] = std::min(s.clearance[h],
                                ToFootprint(config_.footprint, s.base.pose(), s.hazards.points[i]));
    }
    const hw::Contact contact =
        hw::FootprintContact(*s.scene, s.base.pose(), config_.footprint, drive_.contact);
    if (!contact.any) continue;
    DriveContact c;
    c.t_s = t + (k + 1) * period / substeps;
    c.speed_mps = s.base.v_mps();
    c.x_m = contact.x_m;
    c.y_m = contact.y_m;
    if (contact.drop) {
      c.object = "drop";
      c.where = "wheel drop";
      r.fell = true;
    } else {
      c.object = ObjectAt(*s.scene, contact.x_m, contact.y_m);
      c.where = Where(config_.footprint, s.base.pose(), contact.x_m, contact.y_m);
      // The bumper pushes it aside: the drive goes on without it.
      s.gone.push_back(c.object);
      s.scene = Without(course_.scene->spec(), s.gone);
    }
    for (size_t h = 0; h < s.hazards.names.size(); ++h) {
      if (s.hazards.names[h] == c.object) s.touched[h] = true;
    }
    r.contacts.push_back(c);
  }
  if (r.fell) {
    Finish();
    return false;
  }
  Publish();
  return true;
}

void DriveSession::Finish() {
  Sensors& s = *sensors_;
  DriveResult& r = result_;
  r.finished = true;
  r.hazards.clear();
  for (size_t h = 0; h < s.hazards.names.size(); ++h) {
    r.hazards.push_back(HazardPass{s.hazards.names[h], s.clearance[h], s.touched[h]});
  }
  if (s.recorder) s.recorder->Close();
  const bool contact_free = r.contacts.empty();
  r.passed = contact_free && (r.goal_reached || !course_.must_reach_goal);
  if (!contact_free) {
    const DriveContact& c = r.contacts.front();
    std::ostringstream text;
    text << std::fixed << std::setprecision(2) << c.object << " hit (" << c.where << ", "
         << c.speed_mps << " m/s)";
    if (r.contacts.size() > 1) text << " and " << r.contacts.size() - 1 << " more";
    r.verdict = text.str();
  } else if (r.goal_reached) {
    r.verdict = "goal reached";
  } else {
    r.verdict = course_.must_reach_goal ? "goal not reached" : "stopped short, no contact";
  }
  Publish();
}

void DriveSession::Publish() {
  Sensors& s = *sensors_;
  DriveResult& r = result_;
  r.cycles = static_cast<int>(r.samples.size());
  r.time_s = r.samples.empty() ? 0.0 : r.samples.back().t_s;
  r.odometry_error_m =
      std::hypot(s.wheels.pose().x_m - s.base.pose().x_m, s.wheels.pose().y_m - s.base.pose().y_m);
  r.wall_s = SecondsSince(s.wall_start);
  if (!r.finished) {
    r.verdict = r.contacts.empty() ? "driving" : std::to_string(r.contacts.size()) + " contact(s)";
  }
  std::lock_guard<std::mutex> lock(progress_mutex_);
  progress_ = r;
}

DriveResult DriveSession::Progress() const {
  std::lock_guard<std::mutex> lock(progress_mutex_);
  return progress_;
}

DriveResult RunDrive(const DriveOptions& options) {
  DriveSession session(options);
  while (session.Step()) {
  }
  return session.result();
}

CourseArea CourseAreaOf(const hw::Course& course, const std::vector<DriveSample>& path,
                        double pad_m, double max_px) {
  CourseArea a;
  a.x0 = a.x1 = course.start.x_m;
  a.y0 = a.y1 = course.start.y_m;
  auto grow = [&](double x, double y) {
    a.x0 = std::min(a.x0, x), a.x1 = std::max(a.x1, x);
    a.y0 = std::min(a.y0, y), a.y1 = std::max(a.y1, y);
  };
  for (const hw::Pose2& w : course.waypoints) grow(w.x_m, w.y_m);
  for (const DriveSample& s : path) grow(s.pose.x_m, s.pose.y_m);
  a.x0 -= pad_m, a.x1 += pad_m, a.y0 -= pad_m, a.y1 += pad_m;
  a.px_per_m = std::clamp(max_px / (a.x1 - a.x0), 80.0, 250.0);
  return a;
}

cv::Mat DrawCourse(const hw::Scene& scene, const hw::ContactOptions& contact,
                   const CourseArea& area) {
  cv::Mat map(area.height(), area.width(), CV_8UC3, cv::Scalar(255, 255, 255));
  const double step = 0.01;
  auto at = [&](double x, double y) {
    const cv::Point2d p = area.At(x, y);
    return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  };
  for (double x = area.x0; x < area.x1; x += step) {
    for (double y = area.y0; y < area.y1; y += step) {
      const double ground = scene.GroundHeightAt(x, y);
      const double hazard = scene.HazardHeightAt(x, y);
      cv::Scalar c;
      if (hazard >= contact.clearance_m) {
        c = cv::Scalar(90, 90, 90);
      } else if (ground <= -contact.wheel_drop_m) {
        const double shade = std::clamp(1.0 + ground / 0.5, 0.3, 1.0);
        c = cv::Scalar(230, 160 * shade, 90 * shade);
      } else {
        const hw::RayHit hit =
            scene.Cast(Eigen::Vector3d(x, y, 5.0), Eigen::Vector3d(0, 0, -1), 10.0);
        if (!hit.hit || hit.object_id == hw::kGroundId) continue;
        c = cv::Scalar(170, 215, 235);  // driven over: a threshold, a drivable ramp
      }
      cv::rectangle(map, at(x, y + step), at(x + step, y), c, cv::FILLED);
    }
  }
  // A 0.5 m grid.
  for (double x = std::ceil(area.x0 * 2) / 2; x < area.x1; x += 0.5) {
    cv::line(map, at(x, area.y0), at(x, area.y1), cv::Scalar(225, 225, 225), 1);
  }
  for (double y = std::ceil(area.y0 * 2) / 2; y < area.y1; y += 0.5) {
    cv::line(map, at(area.x0, y), at(area.x1, y), cv::Scalar(225, 225, 225), 1);
  }
  return map;
}

}  // namespace tofguard::robot
