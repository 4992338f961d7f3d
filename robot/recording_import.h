// `tofguard import`: frames and scans from elsewhere (another ToF camera, another tool) made into
// a recording (docs/recording-format.md, "Importing"), written by the recorder's own files
// (RecordingFiles), so that every verb that takes --replay runs on them.
//
// Per camera a folder with stamps.csv (stamp_ns,distance,amplitude[,intensity]) and its images; an
// optional laser CSV (stamp_ns,ranges). The laser's rows define the cycles (without a laser, the
// cameras' frames do). Stamps are rebased (the first scan is the laser's input of cycle 0) and
// kept; each input belongs to the cycle in which the trigger chain expects its source's input
// nearest to its stamp, so the replay judges its offset as a recorded run's. Everything
// is checked before it is used; the recording is written under a temporary name and renamed
// when whole, so an error leaves no recording behind.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/config.h"

namespace tofguard::robot {

struct ImportOptions {
  std::string out_dir;  // must not exist (or be an empty directory)
  // (robot camera name, folder), one per camera of the robot config.
  std::vector<std::pair<std::string, std::string>> cameras;
  // (robot camera name, CameraInfo YAML file): replaces that camera's size, K and D.
  std::vector<std::pair<std::string, std::string>> camera_infos;
  std::string laser_csv;  // "" = no laser: every cycle's laser delivered nothing
};

struct ImportedSource {
  std::string name;
  uint64_t rows = 0;          // frames (scans) in the input
  uint64_t used = 0;          // written into a cycle
  uint64_t outside = 0;       // nearest to no cycle of the recording (before the first scan, ...)
  uint64_t superseded = 0;    // another input was nearer to the same cycle
  uint64_t empty_cycles = 0;  // cycles in which the source delivered nothing
  int64_t max_offset_ns = 0;  // largest |stamp - the chain's expected time| of the used inputs
  uint64_t beyond_tolerance = 0;  // used inputs off by more than engine.stamp_tolerance_s
  bool amplitude = true;          // cameras: an amplitude stream was given
  bool intensity = false;         // cameras: an intensity stream was given
  std::string camera_info;        // cameras: the CameraInfo file applied, "" = none
};

struct ImportSummary {
  std::string dir;
  uint64_t cycles = 0;
  uint64_t first_seq = 0;
  uint64_t last_seq = 0;
  int64_t time_base_ns = 0;  // the input time that became 0 on the recording's sensor clock
  double rate_hz = 0.0;
  double stamp_tolerance_s = 0.0;
  ImportedSource laser;                 // rows = 0 without a laser
  std::vector<ImportedSource> cameras;  // in config order
};

// Imports into options.out_dir for the robot `config` (its cameras, mounts, laser, trigger
// chain, rate and processing). Throws ConfigError naming the file, line and column or key of
// the first problem; then nothing is left at out_dir.
ImportSummary ImportRecording(const engine::RobotConfig& config, const ImportOptions& options);

}  // namespace tofguard::robot
