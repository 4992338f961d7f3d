#include "engine/config.h"

#include <vector>

namespace tofguard::engine {

std::vector<std::string> EngineOptions::DisabledFailSafes() const {
  std::vector<std::string> off;
  if (input.max_invalid_share >= 1.0) {
    off.push_back("engine.max_invalid_share 1: a frame of nothing but invalid pixels is used");
  }
  if (input.max_saturated_share >= 1.0) {
    off.push_back("engine.max_saturated_share 1: saturated frames are never refused");
  }
  if (!input.reject_overlap) {
    off.push_back("engine.reject_overlap false: frames lit by the other camera are used");
  }
  if (input.laser_frozen_min_beams == 0) {
    off.push_back("engine.laser_frozen_min_beams 0: a laser repeating its ranges is not refused");
  }
  if (degraded_speed_factor >= 1.0) {
    off.push_back("engine.degraded_speed_factor 1: one camera out does not slow the robot");
  }
  return off;
}

void EngineOptions::Describe(OptionVisitor& v) {
  v.Int("max_in_flight", max_in_flight, 1, 64, "cycles",
        "cycles between acquisition and scan output (tokens)");
  v.Int("pending_depth", pending_depth, 1, 64, "cycles",
        "acquired cycles that may wait for a token; beyond, the oldest drops");
  v.Int("memory_limit_mb", memory_limit_mb, 16, 1 << 20, "MB",
        "a configuration estimated to need more is refused before it allocates");
  input.Describe(v);
  v.Number("degraded_speed_factor", degraded_speed_factor, 0.0, 1.0, unit::kNone,
           "max speed with one camera out, as a share of eq. 4.1's");
  v.Int("reaction_window_cycles", reaction_window_cycles, 1, 10000, "cycles",
        "cycles whose latency p99 is the governor's reaction time");
}

std::string EngineOptions::Validate() const { return ValidateOptions(*this, "engine"); }

void ProcessingOptions::Describe(OptionVisitor& v) {
  v.Section("smoothing", smoothing);
  v.Section("uncertainty", uncertainty);
  v.Section("flying_pixels", flying_pixels);
  v.BeginSection("floor", false);
  v.EnumEach("method", floor_method, nodes::kFloorMethodNames,
             "floor test: one for all cameras, or a list of one per camera");
  floor.Describe(v);
  v.Section("ransac", ransac);
  v.Section("slope", slope);
  v.EndSection();
  v.Section("hidden_obstacles", hidden_obstacles);
  v.Section("projection", projection);
  v.Section("temporal", temporal);
  v.Section("merge", merge);
  v.Section("speed", speed);
  v.Section("memory", memory);
}

std::string ProcessingOptions::Validate() const { return ValidateOptions(*this, ""); }

void FloorCalibrationConfig::Describe(OptionVisitor& v) {
  v.Text("file", file, "floor models from calibrate-floor --out; empty: calibrate in simulation");
  v.Int("frames", frames, 1, 1000, "frames", "frames averaged per pixel (thesis: 15)");
  v.Number("card_reflectivity", card_reflectivity, 0.0, 1.0, unit::kNone,
           "simulation: a darker card for the amplitude slope; 0 = none");
}

void RobotConfig::Describe(OptionVisitor& v) {
  // Read before the rest (its options go under the file's); written when there is one.
  if (!preset.empty()) v.Text("preset", preset, "config/presets/<name>.yaml, or a file");
  v.Number("rate_hz", rate_hz, 0.1, 100.0, unit::kHertz, "cycle rate");
  v.Section("footprint", footprint, true);
  v.Section("trigger", trigger);
  v.List("cameras", cameras, 1, kMaxCameras, "the ToF cameras, in trigger order");
  // A name finds a camera's floor model, recording folder and --pin (a file's cameras without
  // one are named A, B, ... after reading).
  bool unique = true;
  for (size_t i = 0; i < cameras.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      unique = unique && (cameras[i].name.empty() || cameras[i].name != cameras[j].name);
    }
  }
  v.Rule(unique, "cameras", "must have a different name for each camera");
  v.Required("laser");
  v.Section("laser", laser);
  v.Section("floor_calibration", floor_calibration);
  v.Section("simulation", simulation);
  v.Section("processing", processing);
  v.Section("engine", engine);
  v.Section("ros2", ros2);
  v.Rule(ros2.cameras.empty() || ros2.cameras.size() == cameras.size(), "ros2.cameras",
         "must list one entry per camera, or none");
}

std::string RobotConfig::Validate() const { return ValidateOptions(*this, ""); }

std::vector<double> IntegrationTimes(const RobotConfig& config) {
  std::vector<double> t;
  for (const CameraConfig& camera : config.cameras) t.push_back(camera.integration_s);
  return t;
}

}  // namespace tofguard::engine
