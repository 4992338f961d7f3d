#include "robot/recording_reader.h"

#include <sys/stat.h>

#include <algorithm>

#include "core/yaml_reader.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"
#include "robot/simulated_robot.h"

namespace tofguard::robot {

namespace rec = hw::recording;

namespace {

// A small text file of the recording, refused when it is not a regular file or too big to be
// one of ours.
std::string ReadSmallFile(const std::string& path) {
  std::vector<uint8_t> bytes;
  if (const std::string problem = rec::ReadFileBytes(path, rec::kMaxYamlBytes, &bytes);
      !problem.empty()) {
    throw ConfigError(path + ": " + problem);
  }
  return std::string(bytes.begin(), bytes.end());
}

bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

}  // namespace

RecordingManifest ParseRecordingManifest(const std::string& text, const std::string& source) {
  YamlMap root(ParseYaml(text, source), source, "");
  root.RejectUnknown({"format_version", "robot", "preset", "config_source", "scales"});
  RecordingManifest m;
  if (!root.Has("format_version")) root.Fail("format_version", "missing required key");
  m.format_version = root.Int("format_version", 0, 0, 1000000);
  if (m.format_version < rec::kOldestFormatVersion || m.format_version > rec::kFormatVersion) {
    root.Fail("format_version", "version " + std::to_string(m.format_version) +
                                    " is not supported; this tofguard reads versions " +
                                    std::to_string(rec::kOldestFormatVersion) + " to " +
                                    std::to_string(rec::kFormatVersion));
  }
  if (!root.Has("robot")) root.Fail("robot", "missing required key");
  m.robot_file = root.String("robot", "");
  if (!IsPlainFileName(m.robot_file)) {
    root.Fail("robot",
              "expected a file name in the recording directory, got '" + m.robot_file + "'");
  }
  m.preset = root.String("preset", "");
  m.config_source = root.String("config_source", "");
  // Version 1 stores scaled 16-bit PNGs and says how they are scaled; version 2 the floats.
  if (m.format_version == 1) {
    if (!root.Has("scales")) root.Fail("scales", "missing required key");
    YamlMap scales = root.Map("scales");
    m.scales.distance_per_m = scales.RequiredDouble("distance_per_m", 1e-6, 1e6);
    m.scales.amplitude = scales.RequiredDouble("amplitude", 1e-6, 1e6);
    m.scales.intensity = scales.RequiredDouble("intensity", 1e-6, 1e6);
    scales.Finish();
  } else if (root.Has("scales")) {
    root.Fail("scales", "version 2 stores the frames as floats: it has no scales");
  }
  root.Finish();
  return m;
}

engine::RobotConfig ParseRecordedRobot(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& overrides) {
  YamlMap root(ParseYaml(text, source), source, "");
  if (root.Has("preset")) {
    const std::string preset = root.String("preset", "");
    const std::vector<std::string> names = PresetNames();
    if (!preset.empty() && std::find(names.begin(), names.end(), preset) == names.end()) {
      root.Fail("preset", "'" + preset +
                              "' is not a built-in preset: a preset file would be read from "
                              "outside the recording (write its options out instead)");
    }
  }
  return ParseRobotConfig(text, source, overrides);
}

engine::Sensors Replay::sensors() const {
  engine::Sensors s;
  for (const auto& camera : cameras) s.cameras.push_back(camera.get());
  s.laser = laser.get();
  s.truth = truth.get();
  s.cycle_map = index.get();
  return s;
}

std::unique_ptr<Replay> OpenReplay(const std::string& dir,
                                   const std::vector<std::string>& overrides,
                                   const ReplayOptions& options) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw ConfigError(dir + ": not a recording directory (no such directory)");
  }
  auto replay = std::make_unique<Replay>();
  replay->dir = dir;
  const std::string manifest_path = dir + "/recording.yaml";
  replay->manifest = ParseRecordingManifest(ReadSmallFile(manifest_path), manifest_path);
  const RecordingManifest& m = replay->manifest;

  const std::string robot_path = dir + "/" + m.robot_file;
  replay->config = ParseRecordedRobot(ReadSmallFile(robot_path), robot_path, overrides);
  engine::RobotConfig& config = replay->config;
  config.preset = m.preset;
  if (!options.config_path.empty() || !options.preset.empty()) {
    // The processing of another config or preset on the recorded sensors.
    const engine::RobotConfig other =
        LoadCommandConfig(options.config_path, options.preset, overrides);
    if (other.cameras.size() != config.cameras.size()) {
      throw ConfigError((other.source) + ": " + std::to_string(other.cameras.size()) +
                        " cameras, the recording has " + std::to_string(config.cameras.size()));
    }
    config.processing = other.processing;
    config.engine = other.engine;
    config.preset = other.preset;
    config.source = robot_path + " with the options of " + other.source;
  }

  // --set floor_calibration.file=FILE: that file's models instead of the recorded ones.
  std::string models_path = dir + "/floor_models.yaml";
  for (const std::string& setting : overrides) {
    static const std::string kKey = "floor_calibration.file=";
    if (setting.rfind(kKey, 0) != 0) continue;
    models_path = setting.substr(kKey.size());
    if (models_path.empty()) {
      throw ConfigError(
          "--set floor_calibration.file=: a replay takes its floor models from the "
          "recording, or from the file named here");
    }
    if (::stat(models_path.c_str(), &st) != 0) {
      throw ConfigError("--set floor_calibration.file=" + models_path + ": no such file");
    }
  }
  if (::stat(models_path.c_str(), &st) == 0) {
    replay->floor_models = LoadFloorModels(models_path, config);
    config.floor_calibration.file = models_path;
  } else {
    for (size_t i = 0; i < config.cameras.size(); ++i) {
      if (nodes::NeedsFloorModel(config.processing.floor_method[i])) {
        throw ConfigError(
            models_path + ": missing, and camera " + config.cameras[i].name +
            " uses a floor method that needs a floor model (record with it, or replay with "
            "--set floor.method=simple)");
      }
    }
    config.floor_calibration.file.clear();
  }

  hw::RecordingLayout layout;
  layout.dir = dir;
  layout.cameras.assign(config.cameras.begin(), config.cameras.end());
  layout.laser = config.laser;
  layout.scales = m.scales;
  layout.format_version = m.format_version;
  replay->index = hw::RecordingIndex::Open(layout);
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    replay->cameras.push_back(
        std::make_unique<hw::ReplayTofCamera>(replay->index, static_cast<int>(i)));
  }
  replay->laser = std::make_unique<hw::ReplayLaser>(replay->index);
  if (replay->index->has_truth()) {
    replay->truth = std::make_unique<hw::ReplayTruth>(replay->index);
  }
  return replay;
}

}  // namespace tofguard::robot
