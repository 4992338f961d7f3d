// The `tofguard run` job: the simulated robot in a scene, headless, a bounded number of cycles,
// ending in a summary (text on stdout, optionally JSON) and optionally the scans as CSV; and
// `tofguard calibrate-floor`.
#pragma once

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robot/scoring.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

struct RunSummary {
  std::string config_source;
  std::string preset;
  std::vector<std::string> floor_methods;  // "name:method" per camera
  std::string floor_model;                 // where the floor models came from, "" = none
  std::string scene_name;
  int threads = 0;
  bool realtime = false;
  engine::RunStats stats;
  robot::DetectionScore detection;
};

nlohmann::json SummaryJson(const RunSummary& summary);
void PrintSummary(const RunSummary& summary, std::ostream& out);

// Runs the job; returns the process exit status. Throws ConfigError on bad input.
int RunCommand(const robot::RunOptions& options);

struct CalibrateFloorOptions {
  std::string config_path;
  std::string preset;
  std::vector<std::string> overrides;
  std::string scene_path;  // "" = the free floor of the embedded default scene
  std::string out_path;
  int frames = 0;  // 0 = floor_calibration.frames of the config
};

// `tofguard calibrate-floor`: calibrates the configured cameras on the scene and writes the
// floor models to out_path, with a report on stdout. Throws ConfigError on bad input.
int CalibrateFloorCommand(const CalibrateFloorOptions& options);

}  // namespace tofguard::app
