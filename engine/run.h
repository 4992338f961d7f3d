// The `tofguard run` job: the simulated robot in a scene, headless, a bounded number of cycles,
// ending in a summary (text on stdout, optionally JSON) and optionally the scans as CSV.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.h"
#include "engine/engine.h"
#include "engine/scoring.h"
#include "hw/scene.h"

namespace tofguard::engine {

struct RunOptions {
  std::string config_path;             // "" = embedded default robot
  std::vector<std::string> overrides;  // KEY=VALUE, applied on top of the config file
  bool print_config = false;           // print the effective config and exit
  std::string scene_path;              // "" = embedded default scene
  uint64_t cycles = 300;
  bool realtime = false;
  int threads = 0;  // 0 = all cores
  std::string json_path;
  std::string scan_csv_path;
  bool status_line = true;  // shown only when stderr is a terminal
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

struct RunSummary {
  std::string config_source;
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

}  // namespace tofguard::engine
