#include "app/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

#include "app/progress.h"
#include "app/shipped_config.h"
#include "core/yaml_reader.h"
#include "engine/engine.h"
#include "hw/ground_truth.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "hw/swappable_camera.h"
#include "robot/recording_reader.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kDetected:
      return "detected";
    case Verdict::kEnough:
      return "enough";
    case Verdict::kMissed:
      return "missed";
    case Verdict::kFails:
      return "fails";
    case Verdict::kDrivable:
      return "drivable";
    case Verdict::kNone:
      break;
  }
  return "-";
}

Verdict JudgeScore(const robot::DetectionScore& s, const VerdictRules& rules) {
  if (s.scans == 0) return Verdict::kNone;
  const double scans = static_cast<double>(s.scans);
  const double false_per_scan = static_cast<double>(s.false_obstacle) / scans;
  if (s.hazard_beams == 0) {
    if (false_per_scan <= rules.detected_false_per_scan) return Verdict::kDrivable;
    if (false_per_scan <= rules.enough_false_per_scan_free) return Verdict::kEnough;
    return Verdict::kFails;
  }
  const double hit_per_scan = static_cast<double>(s.hit) / scans;
  if (false_per_scan > rules.fails_false_per_scan && false_per_scan > hit_per_scan) {
    return Verdict::kFails;
  }
  const double hit_rate = static_cast<double>(s.hit) / static_cast<double>(s.hazard_beams);
  if (hit_rate >= rules.detected_hit_rate && false_per_scan <= rules.detected_false_per_scan) {
    return Verdict::kDetected;
  }
  if (hit_rate >= rules.enough_hit_rate) return Verdict::kEnough;
  return Verdict::kMissed;
}

// SPEC §6 in this file's words: "detected" for the thesis's detected / good, "enough" for
// enough / mostly drivable / a small phantom, "missed" for missed / insufficient / not handled
// and for the objects whose measurements did not resemble them (tin, bottle: the thesis's
// "fails" is a failure to detect), "fails" for a scene drowned in false obstacles (the ramp
// under A and B, the corner's phantom far in front of the wall).
const std::vector<ThesisVerdicts>& ThesisTable() {
  using V = Verdict;
  static const std::vector<ThesisVerdicts> table = {
      {"cube",
       {V::kDetected, V::kDetected, V::kDetected},
       {"detected", "detected, grown by light scattering", "detected, few false points beside it"}},
      {"tape",
       {V::kEnough, V::kDetected, V::kEnough},
       {"enough (one sensor weak)", "good", "enough"}},
      {"pencil_case",
       {V::kEnough, V::kDetected, V::kDetected},
       {"enough", "good, sides too", "good"}},
      {"cup",
       {V::kMissed, V::kDetected, V::kMissed},
       {"missed (read as floor)", "detected",
        "insufficient (one sensor puts it in the floor plane)"}},
      {"ramp",
       {V::kFails, V::kFails, V::kEnough},
       {"fails (ramp = obstacle)", "fails (almost all obstacle)",
        "mostly drivable, some false obstacles"}},
      {"stairs",
       {V::kDetected, V::kDetected, V::kMissed},
       {"detected at the edge (virtual obstacles)", "as A", "not handled"}},
      {"corner",
       {V::kFails, V::kFails, V::kEnough},
       {"false obstacle at about 20 cm", "more false obstacles",
        "false obstacle about 7 cm in front of the wall"}},
      {"tin", {V::kMissed, V::kNone, V::kNone}, {"measurements do not resemble it: fails", "", ""}},
      {"bottle", {V::kMissed, V::kNone, V::kNone}, {"only the cap is seen: fails", "", ""}},
      {"range_cube_50", {V::kNone, V::kDetected, V::kNone}, {"", "cube found at 50 cm", ""}},
      {"range_cube_80", {V::kNone, V::kMissed, V::kNone}, {"", "cube lost at 80 cm", ""}},
      {"range_tape_50", {V::kNone, V::kMissed, V::kNone}, {"", "tape lost at 50 cm", ""}},
  };
  return table;
}

namespace {

const ThesisVerdicts* FindThesis(const std::string& scene) {
  for (const ThesisVerdicts& t : ThesisTable()) {
    if (scene == t.scene) return &t;
  }
  return nullptr;
}

int ThesisColumn(const std::string& preset) {
  if (preset == "A") return 0;
  if (preset == "B") return 1;
  if (preset == "C") return 2;
  return -1;
}

}  // namespace

Verdict ThesisVerdict(const std::string& scene, const std::string& preset) {
  const ThesisVerdicts* t = FindThesis(scene);
  const int column = ThesisColumn(preset);
  return t != nullptr && column >= 0 ? t->verdict[column] : Verdict::kNone;
}

const char* ThesisNote(const std::string& scene, const std::string& preset) {
  const ThesisVerdicts* t = FindThesis(scene);
  const int column = ThesisColumn(preset);
  return t != nullptr && column >= 0 ? t->note[column] : "";
}

double HitRate(const robot::DetectionScore& score) {
  return score.hazard_beams > 0
             ? static_cast<double>(score.hit) / static_cast<double>(score.hazard_beams)
             : NAN;
}

double PerScan(const robot::DetectionScore& score, uint64_t count) {
  return score.scans > 0 ? static_cast<double>(count) / static_cast<double>(score.scans) : 0.0;
}

double ComboResult::hit_rate() const { return HitRate(score); }

double ComboResult::per_scan(uint64_t count) const { return PerScan(score, count); }

double DetectingShare(const robot::DetectionScore& score) {
  return score.scans_seeing > 0
             ? static_cast<double>(score.scans_detecting) / static_cast<double>(score.scans_seeing)
             : NAN;
}

std::optional<bool> EveryCameraDetects(const ComboResult& combo, const VerdictRules& rules) {
  std::optional<bool> all;
  for (const robot::DetectionScore& c : combo.camera_score) {
    if (c.scans == 0 || 2 * c.scans_seeing < c.scans) continue;
    all = all.value_or(true) && DetectingShare(c) >= rules.camera_detected_share;
  }
  return all;
}

std::optional<double> FirstConsecutiveDetection(const std::vector<double>& distance_m,
                                                const std::vector<bool>& detected, int run) {
  int streak = 0;
  const size_t n = std::min(distance_m.size(), detected.size());
  for (size_t i = 0; i < n; ++i) {
    streak = detected[i] ? streak + 1 : 0;
    if (streak == run) return distance_m[i + 1 - static_cast<size_t>(run)];
  }
  return std::nullopt;
}

FalseBeamSummary SummarizeFalseBeams(const ApproachResult& approach) {
  FalseBeamSummary f;
  for (const ApproachPass& p : approach.passes) {
    const size_t n = std::min(p.distance_m.size(), p.false_beams.size());
    for (size_t i = 0; i < n; ++i) {
      ++f.scans;
      const int k = p.false_beams[i];
      f.false_beams += static_cast<uint64_t>(k);
      f.most_in_one_scan = std::max(f.most_in_one_scan, k);
      if (k == 0) continue;
      ++f.scans_with_false;
      const double d = p.distance_m[i];
      if (std::isnan(f.nearest_m) || d < f.nearest_m) f.nearest_m = d;
      if (std::isnan(f.farthest_m) || d > f.farthest_m) f.farthest_m = d;
    }
  }
  return f;
}

hw::SceneSpec ShiftedScene(const hw::SceneSpec& spec, double dx) {
  hw::SceneSpec s = spec;
  for (hw::Drop& d : s.drops) {
    d.x_min_m += dx;
    d.x_max_m += dx;
  }
  for (hw::Box& b : s.boxes) b.x_m += dx;
  for (hw::Cylinder& c : s.cylinders) c.x_m += dx;
  for (hw::LyingCylinder& c : s.lying_cylinders) c.x_m += dx;
  for (hw::Tube& t : s.tubes) t.x_m += dx;
  for (hw::Wedge& w : s.wedges) w.x_m += dx;
  for (hw::Wall& w : s.walls) {
    w.x1_m += dx;
    w.x2_m += dx;
  }
  return s;
}

namespace {

// Smallest x of a rectangle of the given size centred at x, turned by yaw.
double RectangleMinX(double x, double size_along, double size_across, double yaw) {
  return x - 0.5 * (size_along * std::abs(std::cos(yaw)) + size_across * std::abs(std::sin(yaw)));
}

}  // namespace

std::optional<NearestObject> FindNearestObject(const hw::SceneSpec& spec) {
  std::optional<NearestObject> best;
  auto consider = [&](const std::string& name, double front_x, double y, bool drivable = false) {
    if (!best || front_x < best->front_x_m) best = NearestObject{name, front_x, y, drivable};
  };
  for (const hw::Box& b : spec.boxes) {
    consider(b.name, RectangleMinX(b.x_m, b.size_x_m, b.size_y_m, b.yaw_rad), b.y_m);
  }
  for (const hw::Cylinder& c : spec.cylinders) {
    if (c.z_m > 0.0) continue;  // a part resting on another (a cap)
    consider(c.name, c.x_m - c.radius_m, c.y_m);
  }
  for (const hw::LyingCylinder& c : spec.lying_cylinders) {
    consider(c.name, RectangleMinX(c.x_m, c.length_m, 2.0 * c.radius_m, c.yaw_rad), c.y_m);
  }
  for (const hw::Tube& t : spec.tubes) consider(t.name, t.x_m - t.outer_radius_m, t.y_m);
  for (const hw::Wedge& w : spec.wedges) {
    // (x, y) is the low edge's centre; the footprint runs length_m along yaw from there.
    const double front_x = w.x_m + std::min(0.0, w.length_m * std::cos(w.yaw_rad)) -
                           0.5 * w.width_m * std::abs(std::sin(w.yaw_rad));
    consider(w.name, front_x, w.y_m, w.drivable);
  }
  return best;
}

namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

engine::RobotConfig PresetConfig(const std::string& preset, const EvaluateOptions& options) {
  return robot::LoadCommandConfig(options.config_path, preset, options.overrides);
}

}  // namespace

namespace {

// One scene under one preset; the ground truth counts obstacles from `min_obstacle_height_m`.
ComboResult RunCombo(const std::shared_ptr<const hw::Scene>& scene, const std::string& scene_path,
                     const std::string& preset, const EvaluateOptions& options,
                     double min_obstacle_height_m = hw::TruthOptions{}.min_obstacle_height_m) {
  const auto start = std::chrono::steady_clock::now();
  const engine::RobotConfig config = PresetConfig(preset, options);
  robot::SimulatedRobot robot = robot::MakeSimulatedRobot(config, scene);
  hw::TruthOptions truth;
  truth.min_obstacle_height_m = min_obstacle_height_m;
  robot.truth = std::make_unique<hw::SceneTruth>(
      scene, std::vector<CameraConfig>(config.cameras.begin(), config.cameras.end()), config.laser,
      truth);
  std::string note;
  const std::optional<engine::FloorModels> models =
      robot::PrepareFloorModels(config, *scene, &note);
  engine::Engine engine(config, robot.sensors(), engine::RunSettings{options.threads, false},
                        models ? &*models : nullptr);
  robot::ScoreSink score;
  engine.AddSink(&score);
  engine.Run(options.cycles);

  ComboResult r;
  r.scene = scene->name();
  r.scene_path = scene_path;
  r.preset = preset;
  r.score = score.score();
  r.camera_score = score.camera_scores();
  for (const CameraConfig& camera : config.cameras) r.camera_name.push_back(camera.name);
  r.verdict = JudgeScore(r.score, options.rules);
  r.thesis = ThesisVerdict(r.scene, preset);
  r.wall_s = SecondsSince(start);
  return r;
}

}  // namespace

ComboResult EvaluateCombo(const std::string& scene_path, const std::string& preset,
                          const EvaluateOptions& options) {
  return RunCombo(robot::LoadScene(scene_path), scene_path, preset, options);
}

double MinObjectHeight(const engine::RobotConfig& config, bool* from_key) {
  double height = 0.0;
  *from_key = false;
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    const CameraConfig& camera = config.cameras[i];
    double h = camera.min_object_height_m;
    if (h > 0.0) {
      *from_key = true;
    } else if (i < config.processing.floor_method.size() &&
               config.processing.floor_method[i] == nodes::FloorMethod::kRansac) {
      h = config.processing.ransac.inlier_distance_m;
    } else {
      h = config.processing.floor.threshold * camera.mount.z_m;
    }
    height = std::max(height, h);
  }
  return height;
}

hw::SceneSpec HeightCheckScene(double box_height_m, double front_ahead_m, double robot_front_m) {
  hw::SceneSpec spec;
  spec.name = "box " + std::to_string(static_cast<int>(std::lround(box_height_m * 1000.0))) +
              " mm high, " + std::to_string(static_cast<int>(std::lround(front_ahead_m * 100.0))) +
              " cm ahead";
  hw::Box box;
  box.name = "box";
  box.size_x_m = 0.10;
  box.size_y_m = 0.20;
  box.height_m = box_height_m;
  box.x_m = robot_front_m + front_ahead_m + 0.5 * box.size_x_m;
  box.y_m = 0.0;
  box.surface.reflectivity = 0.5;
  spec.boxes.push_back(box);
  return spec;
}

HeightCheck CheckMinObjectHeight(const std::string& preset, const EvaluateOptions& options) {
  const engine::RobotConfig config = PresetConfig(preset, options);
  HeightCheck c;
  c.preset = preset;
  c.min_height_m = MinObjectHeight(config, &c.from_key);
  const double front = config.footprint.front_m;
  const auto run = [&](const hw::SceneSpec& spec) {
    return RunCombo(std::make_shared<const hw::Scene>(spec), "", preset, options, c.min_height_m);
  };
  hw::SceneSpec floor;
  floor.name = "free floor";
  c.floor = run(floor);
  for (double ahead : kHeightCheckAhead_m) {
    HeightCheck::At at;
    at.ahead_m = ahead;
    // A minimum of 1 cm or less (set C's band) has no box below it to place.
    at.below_checked = c.min_height_m - kHeightCheckMargin_m >= kHeightCheckLowest_m;
    if (at.below_checked) {
      at.below = run(HeightCheckScene(c.min_height_m - kHeightCheckMargin_m, ahead, front));
    }
    at.above = run(HeightCheckScene(c.min_height_m + kHeightCheckMargin_m, ahead, front));
    const double floor_false = c.floor.per_scan(c.floor.score.false_obstacle);
    at.below_unreported =
        !at.below_checked || at.below.per_scan(at.below.score.false_obstacle) <=
                                 floor_false + options.rules.dominance_missed_per_scan;
    at.above_reported = at.above.hit_rate() >= options.rules.detected_hit_rate;
    c.at.push_back(at);
  }
  return c;
}

namespace {

// The robot driving at a constant speed towards the scene: cycle k of the run sees the scene
// moved by -(start + k * step) along x. Each device is rebuilt when its cycle's scene changes
// (SimTofCamera precomputes its optical paths per scene, so a camera costs 14-60 ms); the engine
// calls every device from one serial node, so no locking is needed per device, and the scenes
// are cached under a mutex for the four devices.
class DriveTowards {
 public:
  DriveTowards(const engine::RobotConfig& config, const hw::SceneSpec& spec,
               std::vector<double> shift_m)
      : config_(config), spec_(spec), shift_m_(std::move(shift_m)) {}

  std::shared_ptr<const hw::Scene> SceneAt(uint64_t cycle) {
    const size_t k = std::min<size_t>(cycle, shift_m_.size() - 1);
    std::lock_guard<std::mutex> lock(mutex_);
    if (scenes_.size() <= k) scenes_.resize(k + 1);
    if (!scenes_[k])
      scenes_[k] = std::make_shared<const hw::Scene>(ShiftedScene(spec_, shift_m_[k]));
    // Keep the last few only: a scene holds nothing large, but there is no need to.
    if (k >= 4) scenes_[k - 4].reset();
    return scenes_[k];
  }
  size_t StepOf(uint64_t cycle) const { return std::min<size_t>(cycle, shift_m_.size() - 1); }
  const engine::RobotConfig& config() const { return config_; }

 private:
  engine::RobotConfig config_;
  hw::SceneSpec spec_;
  std::vector<double> shift_m_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const hw::Scene>> scenes_;
};

class DrivingCamera : public hw::SwappableCamera {
 public:
  DrivingCamera(DriveTowards* drive, int index)
      : SwappableCamera(drive->config().cameras[index]), drive_(drive) {}
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    const size_t step = drive_->StepOf(cycle);
    if (!has_camera() || step != step_) {
      Swap(std::make_unique<hw::SimTofCamera>(config(), drive_->SceneAt(cycle),
                                              drive_->config().simulation));
      step_ = step;
    }
    return SwappableCamera::Acquire(cycle, timing, frame);
  }

 private:
  DriveTowards* drive_;
  size_t step_ = 0;
};

// The laser and the ground truth, both from the laser's node.
class DrivingLaser : public hw::LaserScanner, public hw::TruthSource {
 public:
  explicit DrivingLaser(DriveTowards* drive) : drive_(drive) {}
  const LaserConfig& config() const override { return drive_->config().laser; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    Update(cycle);
    return laser_->Acquire(cycle, stamp_ns, scan);
  }
  void Fill(uint64_t cycle, GroundTruth* truth) override {
    Update(cycle);
    truth_->Fill(cycle, truth);
  }

 private:
  void Update(uint64_t cycle) {
    const size_t step = drive_->StepOf(cycle);
    if (laser_ && step == step_) return;
    const std::shared_ptr<const hw::Scene> scene = drive_->SceneAt(cycle);
    const engine::RobotConfig& c = drive_->config();
    laser_ = std::make_unique<hw::SimLaser>(c.laser, scene);
    truth_ = std::make_unique<hw::SceneTruth>(
        scene, std::vector<CameraConfig>(c.cameras.begin(), c.cameras.end()), c.laser);
    step_ = step;
  }

  DriveTowards* drive_;
  std::unique_ptr<hw::SimLaser> laser_;
  std::unique_ptr<hw::SceneTruth> truth_;
  size_t step_ = 0;
};

// Scores every cycle on its own.
class PerCycleScore : public engine::ScanSink {
 public:
  void Consume(const engine::CycleSlot& slot) override {
    robot::DetectionScore s;
    if (slot.truth.valid) robot::ScoreScan(slot.scan, slot.truth, &s);
    cycles.push_back(s);
  }
  std::vector<robot::DetectionScore> cycles;
};

}  // namespace

ApproachResult ApproachTest(const std::string& scene_path, const std::string& preset,
                            const EvaluateOptions& options) {
  if (!(options.approach_speed_mps > 0.0)) throw ConfigError("--approach-speed must be > 0");
  if (!(options.approach_start_m > options.approach_end_m)) {
    throw ConfigError("--approach-from must be farther than --approach-to");
  }
  if (options.approach_passes < 1) throw ConfigError("--approach-passes must be >= 1");
  const engine::RobotConfig config = PresetConfig(preset, options);
  const std::shared_ptr<const hw::Scene> scene = robot::LoadScene(scene_path);
  const std::optional<NearestObject> object = FindNearestObject(scene->spec());
  if (!object) throw ConfigError(scene_path + ": the approach test needs an object to drive at");

  ApproachResult r;
  r.scene = scene->name();
  r.object = object->name;
  r.preset = preset;
  r.drivable = object->drivable;
  r.speed_mps = options.approach_speed_mps;
  r.step_m = options.approach_speed_mps / config.rate_hz;
  const double front = config.footprint.front_m;

  // The floor view on the object's line.
  {
    const hw::SceneTruth view(
        std::make_shared<const hw::Scene>(),
        std::vector<CameraConfig>(config.cameras.begin(), config.cameras.end()), config.laser);
    bool seen = false;
    for (double x = front; x < front + 3.0; x += 0.0025) {
      if (!view.InCameraFloorView(x, object->y_m)) continue;
      if (!seen) r.view_near_m = x - front;
      r.view_far_m = x - front;
      seen = true;
    }
  }

  // Floor models on the scene's free floor, once: the drive does not change the floor.
  std::string note;
  const std::optional<engine::FloorModels> models =
      robot::PrepareFloorModels(config, *scene, &note);
  const int steps =
      static_cast<int>(std::floor((options.approach_start_m - options.approach_end_m) / r.step_m)) +
      1;
  const double object_front = object->front_x_m - front;  // where the scene file has it
  std::vector<double> shifts;
  std::vector<double> distances;
  for (int p = 0; p < options.approach_passes; ++p) {
    const double start = options.approach_start_m - r.step_m * p / options.approach_passes;
    for (int k = 0; k < steps; ++k) {
      distances.push_back(start - r.step_m * k);
      shifts.push_back(distances.back() - object_front);
    }
  }
  // One engine for all passes, so every cycle draws fresh noise.
  DriveTowards drive(config, scene->spec(), shifts);
  DrivingCamera left(&drive, 0);
  DrivingCamera right(&drive, 1);
  DrivingLaser laser(&drive);
  engine::Sensors sensors;
  sensors.cameras = {&left, &right};
  sensors.laser = &laser;
  sensors.truth = &laser;
  engine::Engine engine(config, sensors, engine::RunSettings{options.threads, false},
                        models ? &*models : nullptr);
  PerCycleScore score;
  engine.AddSink(&score);
  engine.Run(shifts.size());

  for (int p = 0; p < options.approach_passes; ++p) {
    ApproachPass pass;
    for (int k = 0; k < steps; ++k) {
      const size_t i = static_cast<size_t>(p * steps + k);
      pass.distance_m.push_back(distances[i]);
      const bool scored = i < score.cycles.size();
      pass.detected.push_back(!r.drivable && scored && robot::DetectedInCycle(score.cycles[i]));
      pass.false_beams.push_back(scored ? static_cast<int>(score.cycles[i].false_obstacle) : 0);
    }
    pass.first_detected_m = FirstConsecutiveDetection(pass.distance_m, pass.detected);
    if (pass.first_detected_m) {
      for (size_t k = 0; k < pass.distance_m.size(); ++k) {
        if (pass.distance_m[k] > *pass.first_detected_m) continue;
        ++pass.cycles_after;
        if (!pass.detected[k]) ++pass.lost_after;
      }
    }
    r.passes.push_back(std::move(pass));
  }
  return r;
}

namespace {

// A path (with a '/' or ending in .yaml), not a name.
bool IsYamlPath(const std::string& name_or_path) {
  return name_or_path.find('/') != std::string::npos ||
         (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml");
}

std::string ScenePath(const std::string& name_or_path, const std::string& dir) {
  if (IsYamlPath(name_or_path)) return name_or_path;
  return dir + "/" + name_or_path + ".yaml";
}

std::vector<std::string> ScenePaths(const std::vector<std::string>& names, const std::string& dir) {
  return YamlPaths(names, dir, "scene");
}

std::vector<std::string> PresetList(const EvaluateOptions& options,
                                    const std::string& default_preset) {
  if (!options.presets.empty()) return options.presets;
  std::vector<std::string> presets = {"A", "B", "C", "drive", "slope"};
  if (!default_preset.empty() &&
      std::find(presets.begin(), presets.end(), default_preset) == presets.end()) {
    presets.push_back(default_preset);
  }
  return presets;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? NAN : sum / static_cast<double>(v.size());
}

std::vector<double> Detections(const ApproachResult& a) {
  std::vector<double> d;
  for (const ApproachPass& p : a.passes) {
    if (p.first_detected_m) d.push_back(*p.first_detected_m);
  }
  return d;
}

nlohmann::json NumberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

}  // namespace

EvaluateReport Evaluate(const EvaluateOptions& options) {
  if (options.cycles < 1) throw ConfigError("--cycles must be >= 1");
  const auto start = std::chrono::steady_clock::now();
  EvaluateReport report;
  report.cycles = options.cycles;
  report.default_preset =
      robot::LoadCommandConfig(options.config_path, "", options.overrides).preset;
  const std::vector<std::string> presets = PresetList(options, report.default_preset);
  const std::vector<std::string> scenes =
      options.matrix ? ScenePaths(options.scenes, options.scene_dir) : std::vector<std::string>();
  const std::vector<std::string> approach_scenes =
      options.approach ? ScenePaths(options.approach_scenes, options.scene_dir)
                       : std::vector<std::string>();
  // A run: a scene under a preset, a preset's height check, an approach.
  const uint64_t runs =
      (scenes.size() + approach_scenes.size() + (options.matrix && options.height_check)) *
      presets.size();
  uint64_t done = 0;
  Progress progress("evaluate", "runs");
  progress.Update(done, runs);
  for (const std::string& path : scenes) {
    for (const std::string& preset : presets) {
      report.combos.push_back(EvaluateCombo(path, preset, options));
      progress.Update(++done, runs);
    }
  }
  if (options.matrix && options.height_check) {
    for (const std::string& preset : presets) {
      report.heights.push_back(CheckMinObjectHeight(preset, options));
      progress.Update(++done, runs);
    }
  }
  for (const std::string& path : approach_scenes) {
    for (const std::string& preset : presets) {
      report.approaches.push_back(ApproachTest(path, preset, options));
      progress.Update(++done, runs);
    }
  }
  progress.Finish();
  report.wall_s = SecondsSince(start);
  return report;
}

bool Dominance::holds() const {
  bool scenes = false;
  for (const DominanceRow& r : rows) {
    if (!r.dominates) return false;
    scenes = scenes || !r.approach;
  }
  return !rows.empty() && (!scenes || false_default < false_a);
}

std::optional<Dominance> DefaultAgainstA(const EvaluateReport& report, const VerdictRules& rules) {
  const std::string& preset = report.default_preset;
  if (preset.empty() || preset == "A") return std::nullopt;
  Dominance d;
  d.preset = preset;
  for (const ComboResult& a : report.combos) {
    if (a.preset != "A") continue;
    const auto other = std::find_if(report.combos.begin(), report.combos.end(), [&](const auto& c) {
      return c.preset == preset && c.scene_path == a.scene_path;
    });
    if (other == report.combos.end()) continue;
    DominanceRow r;
    r.scene = a.scene;
    r.missed_a = a.per_scan(a.score.missed);
    r.missed_default = other->per_scan(other->score.missed);
    r.false_a = a.per_scan(a.score.false_obstacle);
    r.false_default = other->per_scan(other->score.false_obstacle);
    r.dominates = r.missed_default <= r.missed_a + rules.dominance_missed_per_scan;
    d.false_a += r.false_a;
    d.false_default += r.false_default;
    d.rows.push_back(r);
  }
  for (const ApproachResult& a : report.approaches) {
    if (a.preset != "A") continue;
    const auto other =
        std::find_if(report.approaches.begin(), report.approaches.end(),
                     [&](const auto& x) { return x.preset == preset && x.scene == a.scene; });
    if (other == report.approaches.end()) continue;
    DominanceRow r;
    r.scene = a.scene;
    r.approach = true;
    const FalseBeamSummary fa = SummarizeFalseBeams(a);
    const FalseBeamSummary fd = SummarizeFalseBeams(*other);
    r.false_a = fa.per_scan();
    r.false_default = fd.per_scan();
    if (a.drivable) {
      r.missed_a = r.missed_default = NAN;
      r.dominates = r.false_default <= r.false_a + rules.dominance_missed_per_scan;
    } else {
      const std::vector<double> da = Detections(a);
      const std::vector<double> dd = Detections(*other);
      r.missed_a = Mean(da);
      r.missed_default = Mean(dd);
      const auto lost = [](const ApproachResult& x) {
        int n = 0;
        for (const ApproachPass& p : x.passes) n += p.lost_after;
        return n;
      };
      r.dominates = dd.size() >= da.size() &&
                    (da.empty() || r.missed_default >= r.missed_a - rules.dominance_detection_m) &&
                    lost(*other) <= lost(a) + rules.dominance_lost_cycles;
    }
    d.rows.push_back(r);
  }
  if (d.rows.empty()) return std::nullopt;
  return d;
}

namespace {

// The default against set A, a row per scene and approach both ran.
void PrintDominance(const Dominance& d, const VerdictRules& rules, std::ostringstream& s) {
  s << "\nthe default (" << d.preset << ") against set A: it dominates a scene when it misses "
    << "at most " << std::setprecision(1) << rules.dominance_missed_per_scan
    << " hazard beams per scan more than A (the noise of a run); an approach when it finds the "
       "object in as many drives, at most "
    << std::setprecision(0) << rules.dominance_detection_m * 100.0 << " cm nearer and lost for at "
    << "most " << rules.dominance_lost_cycles << " more cycles, or puts no more false beams on "
    << "a drivable incline\n";
  s << "| scene | A missed/scan | " << d.preset << " missed/scan | A false/scan | " << d.preset
    << " false/scan | dominates A |\n|---|---:|---:|---:|---:|---|\n";
  for (const DominanceRow& r : d.rows) {
    // An approach at an object: where it was first found; onto an incline: nothing to miss.
    const auto missed = [&](double x) {
      std::ostringstream m;
      m << std::fixed << std::setprecision(1);
      if (!r.approach) {
        m << x;
      } else if (std::isfinite(x)) {
        m << "found at " << x * 100.0 << " cm";
      } else {
        m << "-";
      }
      return m.str();
    };
    s << "| " << (r.approach ? "approach " : "") << r.scene << " | " << missed(r.missed_a) << " | "
      << missed(r.missed_default) << " | ";
    s << std::setprecision(1) << r.false_a << " | " << r.false_default << " | "
      << (r.dominates ? "yes" : "NO") << " |\n";
  }
  s << "false beams per scan over the scenes: A " << std::setprecision(1) << d.false_a << ", "
    << d.preset << " " << d.false_default << "; the default "
    << (d.holds() ? "dominates set A" : "does NOT dominate set A") << "\n";
}

// Per camera, the runs in which some camera sees hazards (EveryCameraDetects has a value).
void PrintCameraTable(const EvaluateReport& report, const VerdictRules& rules,
                      std::ostringstream& s) {
  const ComboResult* first = nullptr;
  for (const ComboResult& c : report.combos) {
    if (EveryCameraDetects(c, rules).has_value()) {
      first = &c;
      break;
    }
  }
  if (first == nullptr) return;
  s << "\nper camera: each camera's own beams against the hazards it can see; scans detecting = "
       "of the scans with at least 2 such hazard beams, the share in which at least half of them "
       "were hits; every camera = each camera that sees hazards in at least half of the scans "
       "detects them in at least "
    << std::setprecision(0) << rules.camera_detected_share * 100.0 << " % of them\n";
  s << "| scene | preset |";
  for (const std::string& name : first->camera_name) {
    s << " " << name << " hazard/scan | hit rate | missed/scan | scans detecting |";
  }
  s << " every camera |\n|---|---|";
  for (size_t c = 0; c < first->camera_name.size(); ++c) s << "---:|---:|---:|---:|";
  s << "---|\n";
  for (const ComboResult& c : report.combos) {
    const std::optional<bool> every = EveryCameraDetects(c, rules);
    if (!every) continue;
    s << "| " << c.scene << " | " << c.preset << " |";
    for (const robot::DetectionScore& d : c.camera_score) {
      s << " " << std::setprecision(1) << PerScan(d, d.hazard_beams) << " | ";
      if (std::isfinite(HitRate(d))) {
        s << std::setprecision(2) << HitRate(d);
      } else {
        s << "-";
      }
      s << " | " << std::setprecision(1) << PerScan(d, d.missed) << " | ";
      if (std::isfinite(DetectingShare(d))) {
        s << std::setprecision(2) << DetectingShare(d);
      } else {
        s << "-";
      }
      s << " |";
    }
    s << " " << (*every ? "yes" : "no") << " |\n";
  }
}

}  // namespace

void PrintEvaluation(const EvaluateReport& report, const EvaluateOptions& options,
                     std::ostream& out) {
  std::ostringstream s;
  s << std::fixed;
  if (!report.combos.empty()) {
    s << "tofguard evaluate: " << report.combos.size() << " scene x preset runs of "
      << report.cycles << " cycles (per scan: 361 beams)\n";
    s << "| scene | preset | hazard/scan | hit rate | missed/scan | false/scan | mean error cm | "
         "verdict | thesis |\n";
    s << "|---|---|---:|---:|---:|---:|---:|---|---|\n";
    for (const ComboResult& c : report.combos) {
      s << "| " << c.scene << " | " << c.preset << " | " << std::setprecision(1)
        << c.per_scan(c.score.hazard_beams) << " | ";
      if (std::isfinite(c.hit_rate())) {
        s << std::setprecision(2) << c.hit_rate();
      } else {
        s << "-";
      }
      s << " | " << std::setprecision(1) << c.per_scan(c.score.missed) << " | "
        << c.per_scan(c.score.false_obstacle) << " | ";
      if (c.score.hit > 0) {
        s << std::setprecision(1) << c.score.mean_error_m() * 100.0;
      } else {
        s << "-";
      }
      s << " | " << VerdictName(c.verdict) << " | " << VerdictName(c.thesis) << " |\n";
    }
    int agree = 0;
    int compared = 0;
    for (const ComboResult& c : report.combos) {
      if (c.thesis == Verdict::kNone) continue;
      ++compared;
      agree += c.thesis == c.verdict ? 1 : 0;
    }
    s << "verdict as the thesis's in " << agree << " of " << compared << " compared runs\n";
    PrintCameraTable(report, options.rules, s);
  }

  if (!report.heights.empty()) {
    s << "\nminimum object height: per preset, a 20 x 10 cm box 1 cm below it is never reported "
         "(false beams per scan at most the free floor's + "
      << std::setprecision(1) << options.rules.dominance_missed_per_scan
      << ") and one 1 cm above it is (hit rate at least " << std::setprecision(2)
      << options.rules.detected_hit_rate
      << "); the ground truth counts obstacles from the minimum height\n";
    s << "| preset | min height cm | from | free floor false/scan | ahead cm | below: false/scan "
         "| never reported | above: hit rate | missed/scan | reported |\n";
    s << "|---|---:|---|---:|---:|---:|---|---:|---:|---|\n";
    for (const HeightCheck& h : report.heights) {
      for (const HeightCheck::At& at : h.at) {
        s << "| " << h.preset << " | " << std::setprecision(1) << h.min_height_m * 100.0 << " | "
          << (h.from_key ? "min_object_height_m" : "floor window") << " | "
          << h.floor.per_scan(h.floor.score.false_obstacle) << " | " << std::setprecision(0)
          << at.ahead_m * 100.0 << " | " << std::setprecision(1);
        if (at.below_checked) {
          s << at.below.per_scan(at.below.score.false_obstacle) << " | "
            << (at.below_unreported ? "yes" : "NO");
        } else {
          s << "- | -";
        }
        s << " | " << std::setprecision(2) << at.above.hit_rate() << " | " << std::setprecision(1)
          << at.above.per_scan(at.above.score.missed) << " | " << (at.above_reported ? "yes" : "NO")
          << " |\n";
      }
    }
  }
  const auto drivable = [](const ApproachResult& a) { return a.drivable; };
  const size_t drives_onto_inclines =
      std::count_if(report.approaches.begin(), report.approaches.end(), drivable);
  if (drives_onto_inclines < report.approaches.size()) {
    const ApproachResult& first =
        *std::find_if_not(report.approaches.begin(), report.approaches.end(), drivable);
    s << "\napproach test: the robot drives at " << std::setprecision(2) << first.speed_mps
      << " m/s (" << std::setprecision(1) << first.step_m * 100.0 << " cm per cycle) from "
      << std::setprecision(2) << options.approach_start_m << " m to " << options.approach_end_m
      << " m, " << options.approach_passes
      << " drive(s) each; distance of the object front ahead of the robot front at the first of "
         "3 consecutive detecting cycles; lost after = cycles from there to the end of the drive "
         "that did not detect it\n";
    s << "| scene | object | preset | floor view on its line, cm | first detected, cm (mean) | "
         "min..max | drives detecting | cycles lost after |\n";
    s << "|---|---|---|---|---:|---|---:|---:|\n";
    for (const ApproachResult& a : report.approaches) {
      if (a.drivable) continue;
      const std::vector<double> d = Detections(a);
      s << "| " << a.scene << " | " << a.object << " | " << a.preset << " | "
        << std::setprecision(0) << a.view_near_m * 100.0 << "-" << a.view_far_m * 100.0 << " | ";
      if (d.empty()) {
        s << "not detected | - | ";
      } else {
        s << std::setprecision(1) << Mean(d) * 100.0 << " | "
          << *std::min_element(d.begin(), d.end()) * 100.0 << ".."
          << *std::max_element(d.begin(), d.end()) * 100.0 << " | ";
      }
      int lost = 0;
      int after = 0;
      for (const ApproachPass& p : a.passes) {
        lost += p.lost_after;
        after += p.cycles_after;
      }
      s << d.size() << "/" << a.passes.size() << " | " << lost << "/" << after << " |\n";
    }
  }
  if (drives_onto_inclines > 0) {
    const ApproachResult& first =
        *std::find_if(report.approaches.begin(), report.approaches.end(), drivable);
    s << "\ndrive onto a drivable incline: the robot drives at " << std::setprecision(2)
      << first.speed_mps << " m/s from " << options.approach_start_m << " m to "
      << options.approach_end_m << " m, " << options.approach_passes
      << " drive(s) each; false obstacle beams the scan puts on the way, and the distances of "
         "the incline's low edge ahead of the robot front at which a scan had any\n";
    s << "| scene | incline | preset | floor view on its line, cm | false/scan | scans with "
         "false beams | at, cm (nearest..farthest) | most in one scan |\n";
    s << "|---|---|---|---|---:|---:|---|---:|\n";
    for (const ApproachResult& a : report.approaches) {
      if (!a.drivable) continue;
      const FalseBeamSummary f = SummarizeFalseBeams(a);
      s << "| " << a.scene << " | " << a.object << " | " << a.preset << " | "
        << std::setprecision(0) << a.view_near_m * 100.0 << "-" << a.view_far_m * 100.0 << " | "
        << std::setprecision(1) << f.per_scan() << " | " << f.scans_with_false << "/" << f.scans
        << " | ";
      if (f.scans_with_false > 0) {
        s << std::setprecision(0) << f.nearest_m * 100.0 << ".." << f.farthest_m * 100.0;
      } else {
        s << "-";
      }
      s << " | " << f.most_in_one_scan << " |\n";
    }
  }
  if (const std::optional<Dominance> d = DefaultAgainstA(report, options.rules)) {
    PrintDominance(*d, options.rules, s);
  }
  s << "(" << std::setprecision(1) << report.wall_s << " s)\n";
  out << s.str();
}

namespace {

nlohmann::json HeightJson(const std::vector<HeightCheck>& heights) {
  nlohmann::json out = nlohmann::json::array();
  for (const HeightCheck& h : heights) {
    nlohmann::json at = nlohmann::json::array();
    for (const HeightCheck::At& a : h.at) {
      at.push_back({{"ahead_m", a.ahead_m},
                    {"below_false_per_scan", a.below_checked ? nlohmann::json(a.below.per_scan(
                                                                   a.below.score.false_obstacle))
                                                             : nlohmann::json(nullptr)},
                    {"below_unreported", a.below_unreported},
                    {"above_hit_rate", NumberOrNull(a.above.hit_rate())},
                    {"above_missed_per_scan", a.above.per_scan(a.above.score.missed)},
                    {"above_reported", a.above_reported}});
    }
    out.push_back({{"preset", h.preset},
                   {"min_height_m", h.min_height_m},
                   {"from_key", h.from_key},
                   {"floor_false_per_scan", h.floor.per_scan(h.floor.score.false_obstacle)},
                   {"at", at}});
  }
  return out;
}

nlohmann::json DominanceJson(const std::optional<Dominance>& d) {
  if (!d) return nullptr;
  nlohmann::json rows = nlohmann::json::array();
  for (const DominanceRow& r : d->rows) {
    rows.push_back(
        {{"scene", r.scene},
         {"approach", r.approach},
         {r.approach ? "first_detected_a_m" : "missed_per_scan_a", NumberOrNull(r.missed_a)},
         {r.approach ? "first_detected_default_m" : "missed_per_scan_default",
          NumberOrNull(r.missed_default)},
         {"false_per_scan_a", r.false_a},
         {"false_per_scan_default", r.false_default},
         {"dominates", r.dominates}});
  }
  return {{"preset", d->preset},
          {"rows", rows},
          {"false_per_scan_a", d->false_a},
          {"false_per_scan_default", d->false_default},
          {"holds", d->holds()}};
}

}  // namespace

nlohmann::json EvaluationJson(const EvaluateReport& report, const EvaluateOptions& options) {
  const VerdictRules& r = options.rules;
  nlohmann::json combos = nlohmann::json::array();
  for (const ComboResult& c : report.combos) {
    const robot::DetectionScore& d = c.score;
    nlohmann::json cameras = nlohmann::json::array();
    for (size_t k = 0; k < c.camera_score.size(); ++k) {
      const robot::DetectionScore& e = c.camera_score[k];
      cameras.push_back({{"name", c.camera_name[k]},
                         {"hazard_beams", e.hazard_beams},
                         {"hit", e.hit},
                         {"missed", e.missed},
                         {"false_obstacle", e.false_obstacle},
                         {"hit_rate", NumberOrNull(HitRate(e))},
                         {"scans_seeing", e.scans_seeing},
                         {"scans_detecting", e.scans_detecting},
                         {"detecting_share", NumberOrNull(DetectingShare(e))},
                         {"hazard_per_scan", PerScan(e, e.hazard_beams)},
                         {"missed_per_scan", PerScan(e, e.missed)},
                         {"false_per_scan", PerScan(e, e.false_obstacle)}});
    }
    const std::optional<bool> every = EveryCameraDetects(c, r);
    combos.push_back({{"scene", c.scene},
                      {"scene_file", c.scene_path},
                      {"preset", c.preset},
                      {"scans", d.scans},
                      {"hazard_beams", d.hazard_beams},
                      {"hit", d.hit},
                      {"missed", d.missed},
                      {"false_obstacle", d.false_obstacle},
                      {"free_beams", d.free_beams},
                      {"hit_rate", NumberOrNull(c.hit_rate())},
                      {"hazard_per_scan", c.per_scan(d.hazard_beams)},
                      {"missed_per_scan", c.per_scan(d.missed)},
                      {"false_per_scan", c.per_scan(d.false_obstacle)},
                      {"mean_error_m", d.hit > 0 ? nlohmann::json(d.mean_error_m()) : nullptr},
                      {"verdict", VerdictName(c.verdict)},
                      {"thesis", VerdictName(c.thesis)},
                      {"thesis_note", ThesisNote(c.scene, c.preset)},
                      {"cameras", cameras},
                      {"every_camera_detects", every ? nlohmann::json(*every) : nullptr},
                      {"wall_s", c.wall_s}});
  }
  nlohmann::json approaches = nlohmann::json::array();
  for (const ApproachResult& a : report.approaches) {
    nlohmann::json passes = nlohmann::json::array();
    for (const ApproachPass& p : a.passes) {
      passes.push_back(
          {{"distance_m", p.distance_m},
           {"detected", p.detected},
           {"false_beams", p.false_beams},
           {"first_detected_m",
            p.first_detected_m ? nlohmann::json(*p.first_detected_m) : nlohmann::json(nullptr)},
           {"cycles_after", p.cycles_after},
           {"lost_after", p.lost_after}});
    }
    const std::vector<double> d = Detections(a);
    const FalseBeamSummary f = SummarizeFalseBeams(a);
    approaches.push_back({{"scene", a.scene},
                          {"object", a.object},
                          {"preset", a.preset},
                          {"drivable", a.drivable},
                          {"false_per_scan", f.per_scan()},
                          {"scans_with_false", f.scans_with_false},
                          {"false_nearest_m", NumberOrNull(f.nearest_m)},
                          {"false_farthest_m", NumberOrNull(f.farthest_m)},
                          {"speed_mps", a.speed_mps},
                          {"step_m", a.step_m},
                          {"view_near_m", a.view_near_m},
                          {"view_far_m", a.view_far_m},
                          {"first_detected_mean_m", NumberOrNull(Mean(d))},
                          {"passes", passes}});
  }
  return {{"cycles", report.cycles},
          {"wall_s", report.wall_s},
          {"rules",
           {{"detected_hit_rate", r.detected_hit_rate},
            {"enough_hit_rate", r.enough_hit_rate},
            {"detected_false_per_scan", r.detected_false_per_scan},
            {"fails_false_per_scan", r.fails_false_per_scan},
            {"enough_false_per_scan_free", r.enough_false_per_scan_free},
            {"camera_detected_share", r.camera_detected_share}}},
          {"results", combos},
          {"default_preset", report.default_preset},
          {"min_object_height", HeightJson(report.heights)},
          {"default_against_a", DominanceJson(DefaultAgainstA(report, r))},
          {"approach",
           {{"speed_mps", options.approach_speed_mps},
            {"from_m", options.approach_start_m},
            {"to_m", options.approach_end_m},
            {"results", approaches}}}};
}

namespace {

// Counts the beams a camera put an obstacle or drop on, per scan: what a recording without
// ground truth can still show.
class ObstacleBeamSink : public engine::ScanSink {
 public:
  void Consume(const engine::CycleSlot& slot) override {
    ++scans;
    for (size_t i = 0; i < slot.scan.tof_range_m.size(); ++i) {
      beams += std::isfinite(slot.scan.tof_range_m[i]) && !slot.scan.degraded[i];
    }
  }
  uint64_t scans = 0;
  uint64_t beams = 0;
};

// evaluate --replay: each recording under its own options ("") and each preset asked for.
int EvaluateReplays(const EvaluateOptions& options, std::ostream& out, nlohmann::json* json) {
  std::vector<std::string> presets = {""};
  presets.insert(presets.end(), options.presets.begin(), options.presets.end());
  out << "tofguard evaluate: " << options.replays.size() << " recording(s) x " << presets.size()
      << " option set(s)\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-32s %-10s %6s %10s %8s %10s %10s  %s\n", "recording",
                "options", "scans", "hazard/sc", "hit %", "missed/sc", "false/sc", "verdict");
  out << line;
  const uint64_t runs = options.replays.size() * presets.size();
  uint64_t done = 0;
  Progress progress("evaluate", "runs");
  for (const std::string& dir : options.replays) {
    for (const std::string& preset : presets) {
      progress.Update(done++, runs);
      const std::string name = preset.empty() ? "recorded" : preset;
      std::unique_ptr<robot::Replay> replay;
      try {
        replay = robot::OpenReplay(dir, options.overrides, {options.config_path, preset});
      } catch (const ConfigError& e) {
        // (a preset that needs a floor model the recording does not have, say): this row only.
        out << "  " << dir << " " << name << ": cannot run: " << e.what() << "\n";
        (*json)["replays"].push_back({{"recording", dir}, {"options", name}, {"error", e.what()}});
        continue;
      }
      engine::Engine engine(replay->config, replay->sensors(),
                            engine::RunSettings{options.threads, false},
                            replay->floor_models ? &*replay->floor_models : nullptr);
      robot::ScoreSink score;
      ObstacleBeamSink obstacles;
      engine.AddSink(&score);
      engine.AddSink(&obstacles);
      engine.Run(replay->cycles());
      const robot::DetectionScore& d = score.score();
      const double scans = std::max<double>(1.0, static_cast<double>(obstacles.scans));
      nlohmann::json j = {{"recording", dir},
                          {"options", name},
                          {"scans", obstacles.scans},
                          {"tof_obstacle_beams_per_scan", obstacles.beams / scans},
                          {"truth", d.scans > 0}};
      if (d.scans > 0) {
        const Verdict verdict = JudgeScore(d);
        std::snprintf(line, sizeof line, "  %-32s %-10s %6llu %10.1f %8.1f %10.2f %10.2f  %s\n",
                      dir.c_str(), name.c_str(), static_cast<unsigned long long>(d.scans),
                      d.hazard_beams / scans,
                      d.hazard_beams > 0 ? 100.0 * d.hit / d.hazard_beams : 0.0, d.missed / scans,
                      d.false_obstacle / scans, VerdictName(verdict));
        j["hazard_beams"] = d.hazard_beams;
        j["hit"] = d.hit;
        j["missed"] = d.missed;
        j["false_obstacle"] = d.false_obstacle;
        j["verdict"] = VerdictName(verdict);
      } else {
        std::snprintf(line, sizeof line,
                      "  %-32s %-10s %6llu  no ground truth: %.1f ToF obstacle beams per scan\n",
                      dir.c_str(), name.c_str(), static_cast<unsigned long long>(obstacles.scans),
                      obstacles.beams / scans);
      }
      out << line;
      (*json)["replays"].push_back(j);
    }
  }
  return 0;
}

}  // namespace

int EvaluateCommand(const EvaluateOptions& options) {
  std::ofstream json_out;
  if (!options.json_path.empty()) {
    json_out.open(options.json_path);
    if (!json_out) throw ConfigError(options.json_path + ": cannot open for writing");
  }
  if (!options.replays.empty()) {
    if (!options.scenes.empty() || options.approach) {
      throw ConfigError(
          "evaluate --replay evaluates recordings; --scene and --approach do "
          "not apply");
    }
    nlohmann::json json = {{"replays", nlohmann::json::array()}};
    const int status = EvaluateReplays(options, std::cout, &json);
    if (json_out.is_open()) json_out << json.dump(2) << "\n";
    if (json_out.is_open() && !json_out) throw ConfigError(options.json_path + ": write failed");
    return status;
  }
  const EvaluateReport report = Evaluate(options);
  PrintEvaluation(report, options, std::cout);
  if (json_out.is_open()) {
    json_out << EvaluationJson(report, options).dump(2) << "\n";
    if (!json_out) throw ConfigError(options.json_path + ": write failed");
  }
  return 0;
}

std::vector<std::string> YamlPaths(const std::vector<std::string>& names,
                                   const std::string& given_dir, const std::string& kind) {
  // The shipped directory is looked for only when a name needs it.
  std::string found_dir;
  const auto dir_of = [&]() -> const std::string& {
    if (!given_dir.empty()) return given_dir;
    if (found_dir.empty()) found_dir = FindShippedConfigDir(kind + "s", "--" + kind + "-dir");
    return found_dir;
  };
  std::vector<std::string> paths;
  if (names.empty()) {
    const std::string& dir = dir_of();
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
      if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
    }
    if (error) throw ConfigError(dir + ": cannot list " + kind + "s: " + error.message());
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) throw ConfigError(dir + ": no " + kind + " files (*.yaml)");
    return paths;
  }
  for (const std::string& n : names) {
    const std::string path = IsYamlPath(n) ? n : ScenePath(n, dir_of());
    if (!std::filesystem::is_regular_file(path)) {
      throw ConfigError(path + ": no such " + kind + " file");
    }
    paths.push_back(path);
  }
  return paths;
}

}  // namespace tofguard::app
