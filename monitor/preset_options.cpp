#include "monitor/preset_options.h"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "robot/config_file.h"

namespace tofguard::monitor {

namespace {

using engine::ProcessingOptions;

struct LiveOption {
  std::string key;
  bool (*differs)(const ProcessingOptions& a, const ProcessingOptions& b);
  void (*reset)(const ProcessingOptions& preset, ProcessingOptions* edit);
};

// One live option: its key and the member it is, compared and copied exactly.
#define TOFGUARD_LIVE_OPTION(key, member)                              \
  LiveOption {                                                         \
    key,                                                               \
        [](const ProcessingOptions& a, const ProcessingOptions& b) {   \
          return !(a.member == b.member);                              \
        },                                                             \
        [](const ProcessingOptions& preset, ProcessingOptions* edit) { \
          edit->member = preset.member;                                \
        }                                                              \
  }

const std::vector<LiveOption>& Options() {
  static const std::vector<LiveOption> options = {
      TOFGUARD_LIVE_OPTION("smoothing.kind", smoothing.kind),
      TOFGUARD_LIVE_OPTION("smoothing.kernel", smoothing.kernel),
      TOFGUARD_LIVE_OPTION("floor.method[0]", floor_method[0]),
      TOFGUARD_LIVE_OPTION("floor.method[1]", floor_method[1]),
      TOFGUARD_LIVE_OPTION("uncertainty.threshold_m", uncertainty.threshold_m),
      TOFGUARD_LIVE_OPTION("floor.threshold", floor.threshold),
      TOFGUARD_LIVE_OPTION("floor.unreliable_negative_threshold",
                           floor.unreliable_negative_threshold),
      TOFGUARD_LIVE_OPTION("floor.noise_sigmas", floor.noise_sigmas),
      TOFGUARD_LIVE_OPTION("floor.frame_offset_max_m", floor.frame_offset_max_m),
      TOFGUARD_LIVE_OPTION("floor.extrapolate_reference", floor.extrapolate_reference),
      TOFGUARD_LIVE_OPTION("floor.amplitude_correction_below", floor.amplitude_correction_below),
      TOFGUARD_LIVE_OPTION("floor.amplitude_correction_above", floor.amplitude_correction_above),
      TOFGUARD_LIVE_OPTION("floor.ransac.inlier_distance_m", ransac.inlier_distance_m),
      TOFGUARD_LIVE_OPTION("floor.ransac.max_iterations", ransac.max_iterations),
      TOFGUARD_LIVE_OPTION("projection.max_height_m", projection.max_height_m),
      TOFGUARD_LIVE_OPTION("projection.range_correction_above", projection.range_correction_above),
      TOFGUARD_LIVE_OPTION("projection.range_correction_margin_m",
                           projection.range_correction_margin_m),
      TOFGUARD_LIVE_OPTION("speed.detection_distance_m", speed.detection_distance_m),
      TOFGUARD_LIVE_OPTION("speed.deceleration_mps2", speed.deceleration_mps2),
  };
  return options;
}

#undef TOFGUARD_LIVE_OPTION

const LiveOption& Find(const std::string& key) {
  for (const LiveOption& o : Options()) {
    if (o.key == key) return o;
  }
  throw std::invalid_argument("not a live option: " + key);
}

}  // namespace

engine::RobotConfig PresetRobot(const engine::RobotConfig& robot, const std::string& name) {
  // The robot written out in full, its processing section dropped, the preset put under it.
  YAML::Node document = YAML::Load(robot::RobotConfigYaml(robot));
  document.remove("processing");
  document["preset"] = name;
  YAML::Emitter out;
  out << document;
  return robot::ParseRobotConfig(out.c_str(), "<" + robot.source + " under preset " + name + ">");
}

const std::vector<std::string>& LiveOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const LiveOption& o : Options()) k.push_back(o.key);
    return k;
  }();
  return keys;
}

std::vector<std::string> DifferingOptions(const engine::ProcessingOptions& edit,
                                          const engine::ProcessingOptions& preset) {
  std::vector<std::string> keys;
  for (const LiveOption& o : Options()) {
    if (o.differs(edit, preset)) keys.push_back(o.key);
  }
  return keys;
}

bool Differs(const std::string& key, const engine::ProcessingOptions& edit,
             const engine::ProcessingOptions& preset) {
  return Find(key).differs(edit, preset);
}

void ResetOption(const std::string& key, const engine::ProcessingOptions& preset,
                 engine::ProcessingOptions* edit) {
  Find(key).reset(preset, edit);
}

void ResetAll(const engine::ProcessingOptions& preset, engine::ProcessingOptions* edit) {
  *edit = preset;
}

}  // namespace tofguard::monitor
