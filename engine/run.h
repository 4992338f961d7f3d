// The `tofguard run` job: the simulated robot in a scene, headless, a bounded number of cycles,
// ending in a summary (text on stdout, optionally JSON) and optionally the scans as CSV.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.h"
#include "engine/engine.h"
#include "engine/floor_calibration_job.h"
#include "engine/scoring.h"
#include "hw/scene.h"

namespace tofguard::engine {

struct RunOptions {
  std::string config_path;             // "" = embedded default robot
  std::string preset;                  // "" = the config's own preset key
  std::vector<std::string> overrides;  // KEY=VALUE, applied on top of the config file
  bool print_config = false;           // print the effective config and exit
  std::string scene_path;              // "" = embedded default scene
  uint64_t cycles = 300;
  bool realtime = false;
  int threads = 0;  // 0 = all cores
  std::string json_path;
  std::string scan_csv_path;
  bool status_line = true;  // shown only when stderr is a terminal
  // Record and replay (engine/recording_run.h, docs/recording-format.md).
  bool cycles_given = false;     // --cycles was given (a replay defaults to its length)
  std::string record_dir;        // record the run into this new directory
  int record_backlog = 16;       // cycles queued for the recording's writer thread
  std::string record_when_full;  // "block", "drop"; "" = block in fast mode, drop in real time
  std::string replay_dir;        // run on this recording instead of the simulator
};

// The simulated robot: scene, cameras, laser and ground truth built from a config.
struct SimulatedRobot {
  std::shared_ptr<const hw::Scene> scene;
  std::array<std::unique_ptr<hw::TofCamera>, kCameraCount> cameras;
  std::unique_ptr<hw::LaserScanner> laser;
  std::unique_ptr<hw::TruthSource> truth;

  Sensors sensors() const;
};

// Loads the scene at `scene_path` ("" = embedded default). Throws ConfigError.
std::shared_ptr<const hw::Scene> LoadScene(const std::string& scene_path);
SimulatedRobot MakeSimulatedRobot(const RobotConfig& config,
                                  std::shared_ptr<const hw::Scene> scene);

// The robot configuration a command runs with: the file (or the embedded default), the preset
// chosen on the command line (if any) and the --set overrides. Throws ConfigError.
RobotConfig LoadCommandConfig(const std::string& config_path, const std::string& preset,
                              const std::vector<std::string>& overrides);

// Calibrates both simulated cameras of `config` on `free_floor` (CalibrateFloor, frames as
// there), and, with floor_calibration.card_reflectivity > 0, on the same floor under that card
// for the amplitude slope.
FloorModels CalibrateOnFloor(const RobotConfig& config,
                             const std::shared_ptr<const hw::Scene>& free_floor, int frames,
                             FloorCalibrationReport* report);

// The floor models the engine needs for `config`: loaded from floor_calibration.file when set
// (and checked against the cameras), else, if a camera's floor method is "calibrated",
// calibrated on the free floor of `scene` (its floor without objects or drops). Returns no
// models when none are needed; *note says where they came from.
std::optional<FloorModels> PrepareFloorModels(const RobotConfig& config, const hw::Scene& scene,
                                              std::string* note);

struct RunSummary {
  std::string config_source;
  std::string preset;
  std::array<std::string, kCameraCount> floor_methods;
  std::string floor_model;  // where the floor models came from, "" = none
  std::string scene_name;
  int threads = 0;
  bool realtime = false;
  RunStats stats;
  DetectionScore detection;
};

nlohmann::json SummaryJson(const RunSummary& summary);
void PrintSummary(const RunSummary& summary, std::ostream& out);

// Runs the job; returns the process exit status. Throws ConfigError on bad input.
int RunCommand(const RunOptions& options);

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

}  // namespace tofguard::engine
