// Opens a recording directory (docs/recording-format.md) for replay: recording.yaml (format
// version, required keys), the robot config it names, read by the same strict loader as a robot
// file (ParseRobotConfig), the floor models recorded with it, and the replay sensors
// (hw/replay_sensors.h) over its data files. Every problem is a ConfigError naming the file,
// the line where there is one, and what is wrong.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "hw/recording_format.h"
#include "hw/replay_sensors.h"
#include "robot/config_file.h"

namespace tofguard::robot {

// recording.yaml.
struct RecordingManifest {
  int format_version = 0;
  std::string robot_file;     // robot.yaml: a file name in the recording directory
  std::string preset;         // the preset the recorded options came from ("" = none)
  std::string config_source;  // where the recorded run's config was read from
  hw::recording::Scales scales;
};

// Parses recording.yaml's text; `source` names it in errors. Unknown keys, a missing required
// key and a format version other than 1 are refused. Throws ConfigError.
RecordingManifest ParseRecordingManifest(const std::string& text, const std::string& source);

// Reads a recording's robot.yaml (RobotConfigYaml's format, or --print-config's) with the robot
// config loader, plus `overrides`. A `preset:` naming a built-in preset applies under the file's
// options as in any robot file; a preset file's path is refused, as replaying the recording
// would read a file outside it. Throws ConfigError.
engine::RobotConfig ParseRecordedRobot(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& overrides = {});

// A recording ready to run: its config and floor models, and sensors that serve its cycles.
struct Replay {
  std::string dir;
  RecordingManifest manifest;
  engine::RobotConfig config;                       // the recorded robot (plus any overrides)
  std::optional<engine::FloorModels> floor_models;  // floor_models.yaml, when recorded
  std::shared_ptr<hw::RecordingIndex> index;
  std::vector<std::unique_ptr<hw::ReplayTofCamera>> cameras;  // in config order
  std::unique_ptr<hw::ReplayLaser> laser;
  std::unique_ptr<hw::ReplayTruth> truth;  // null without truth.csv

  // Whole cycles in the recording.
  uint64_t cycles() const { return index->cycles(); }
  engine::Sensors sensors() const;
};

// Where a replay's processing and engine options come from: the recorded robot's (both empty),
// or a robot config file and/or a preset, read as a live run reads them. The recorded robot's
// sensors (cameras, laser, trigger, rate, footprint) stay, since they made the frames.
struct ReplayOptions {
  std::string config_path;
  std::string preset;
};

// Opens `dir`. `overrides` are --set KEY=VALUE settings applied last (processing options, say,
// to replay the same frames with another threshold). `floor_calibration.file=FILE` among them
// replaces the recording's floor models with FILE's (checked against the cameras). Throws
// ConfigError.
std::unique_ptr<Replay> OpenReplay(const std::string& dir,
                                   const std::vector<std::string>& overrides = {},
                                   const ReplayOptions& options = {});

}  // namespace tofguard::robot
