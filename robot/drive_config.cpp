#include "robot/drive_config.h"

#include "core/yaml_reader.h"
#include "robot/embedded_config.h"
#include "robot/option_yaml.h"

namespace tofguard::robot {

namespace {
constexpr Unit kRadps2{"rad/s^2", unit::Same, unit::Same};
}  // namespace

void DriveConfig::Describe(OptionVisitor& v) {
  v.Section("planner", planner);
  v.BeginSection("motion", false);
  v.Number("acceleration_mps2", motion.acceleration_mps2, 0.01, 10.0, unit::kMps2,
           "the base speeds up at most this fast (the planner plans with it)");
  v.Number("deceleration_mps2", motion.deceleration_mps2, 0.01, 10.0, unit::kMps2,
           "and brakes at most this hard");
  v.Number("yaw_acceleration_radps2", motion.yaw_acceleration_radps2, 0.01, 100.0, kRadps2,
           "turn rate change per second");
  v.EndSection();
  v.BeginSection("odometry", false);
  v.Number("scale_error", odometry.scale_error, -0.2, 0.2, unit::kNone,
           "wheel odometry reads distances this share long");
  v.Number("heading_noise_rad_per_m", odometry.heading_noise_rad_per_m, 0.0, 1.0, unit::kNone,
           "heading error, standard deviation per sqrt(metre) driven");
  v.Int("seed", odometry.seed, 0, 1'000'000'000, "", "the drift's noise");
  v.EndSection();
  v.BeginSection("contact", false);
  v.Number("clearance_m", contact.clearance_m, 0.0, 0.5, unit::kMetres,
           "objects lower than this are driven over");
  v.Number("wheel_drop_m", contact.wheel_drop_m, 0.001, 0.5, unit::kMetres,
           "a wheel over ground this much lower drops");
  v.Number("track_m", contact.track_m, 0.05, 2.0, unit::kMetres, "between the wheels");
  v.Number("grid_m", contact.grid_m, 0.002, 0.1, unit::kMetres, "footprint sampled on this grid");
  v.EndSection();
  v.Number("processing_s", processing_s, 0.0, 1.0, unit::kSeconds,
           "processing latency the speed governor is given (the drive is not real time)");
  v.Number("needless_stop_clearance_m", needless_stop_clearance_m, 0.0, 5.0, unit::kMetres,
           "a stop with nothing this near the footprint is needless");
}

std::string DriveConfig::Validate() const { return ValidateOptions(*this, ""); }

DriveConfig ParseDriveConfig(const std::string& yaml_text, const std::string& source) {
  DriveConfig config;
  ReadOptions(YamlMap(ParseYaml(yaml_text, source), source, ""), &config);
  // One set of limits: the base's, which the planner plans with.
  const planner::PlannerOptions defaults;
  if (config.planner.acceleration_mps2 != defaults.acceleration_mps2 ||
      config.planner.deceleration_mps2 != defaults.deceleration_mps2) {
    throw ConfigError(source +
                      ": planner.acceleration_mps2 and planner.deceleration_mps2 are "
                      "the base's: set motion.acceleration_mps2 and "
                      "motion.deceleration_mps2 instead");
  }
  config.planner.acceleration_mps2 = config.motion.acceleration_mps2;
  config.planner.deceleration_mps2 = config.motion.deceleration_mps2;
  if (const std::string problem = config.Validate(); !problem.empty()) {
    throw ConfigError(source + ": " + problem);
  }
  return config;
}

DriveConfig LoadDriveConfig(const std::string& path) {
  if (path.empty()) return ParseDriveConfig(kDriveYaml, "config/drive.yaml (embedded)");
  return ParseDriveConfig(ReadTextFile(path), path);
}

}  // namespace tofguard::robot
