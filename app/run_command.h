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
  bool header_printed = false;  // a real-time run said what runs at its start already
  std::string config_source;
  std::string preset;
  std::vector<std::string> floor_methods;  // "name:method" per camera
  std::string floor_model;                 // where the floor models came from, "" = none
  // The optional floor-model features the options ask for, per camera (engine/steps.h).
  struct FloorFeature {
    std::string camera;
    engine::FloorModelFeature feature;
  };
  std::vector<FloorFeature> floor_features;
  std::string scene_name;
  int threads = 0;
  bool realtime = false;
  engine::RunStats stats;
  robot::DetectionScore detection;
};

nlohmann::json SummaryJson(const RunSummary& summary);
// The summary's first line: scene, config, preset, threads, real-time or fast.
std::string RunHeader(const RunSummary& summary);

// What the live status line shows (engine::LiveStatus, read twice a second).
struct LiveStatus {
  uint64_t cycles = 0;
  uint64_t total_cycles = 0;  // 0 = not known
  double rate_hz = 0.0;       // since the last reading
  double latency_ms = 0.0;
  float nearest_m = 0.0f;  // +inf = none
  double max_speed_mps = 0.0;
  uint64_t dropped = 0;
  // The newest cycle's sources out, "left: overlap" (name: nodes::InputFaultName); with any,
  // the line starts with DEGRADED, or STOP when max_speed_mps is 0.
  std::vector<std::string> out;
};
// "cycle 120 of 300, 18 s left  10.0 Hz  latency 1.2 ms  nearest 0.52 m  max speed 0.50 m/s
// dropped 0", after "STOP left: overlap, right: overlap | " while a source is out; cut to a
// terminal `width` columns wide (the verdict, then the cycle and time left first).
std::string StatusText(const LiveStatus& status, int width);
void PrintSummary(const RunSummary& summary, std::ostream& out);

// Runs the job; returns the process exit status. Throws ConfigError on bad input.
int RunCommand(const robot::RunOptions& options);

struct CalibrateFloorOptions {
  std::string config_path;
  std::string preset;
  std::vector<std::string> overrides;
  std::string scene_path;      // "" = the embedded default scene
  bool with_objects = false;   // calibrate on the scene as it is, not on its free floor
  bool accept_anyway = false;  // write models that fail the free-flat-floor check
  std::string replay_dir;      // calibrate on a recording's frames instead of a scene
  bool first_seq_given = false;
  uint64_t first_seq = 0;  // the recording's first frame to use (default: its first)
  std::string out_path;
  int frames = 0;  // 0 = floor_calibration.frames of the config
};

// `tofguard calibrate-floor`: calibrates the configured cameras on the scene's free floor and
// writes the floor models to out_path, with a report on stdout; models whose floor is not free
// and flat (robot::JudgeFloorModel, the monitor wizard's rule) are refused with the numbers,
// nothing written, exit status 1, unless accept_anyway. Throws ConfigError on bad input.
int CalibrateFloorCommand(const CalibrateFloorOptions& options);

}  // namespace tofguard::app
