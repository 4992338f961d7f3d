// The simulated robot: a scene, its cameras, laser and ground truth built from a robot config,
// the floor models it needs, and the options that choose them (shared by every command).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "hw/scene.h"
#include "robot/floor_calibration_job.h"
#include "robot/scoring.h"

namespace tofguard::robot {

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
  // Record and replay (app/recording_run.h, docs/recording-format.md).
  bool cycles_given = false;     // --cycles was given (a replay defaults to its length)
  std::string record_dir;        // record the run into this new directory
  int record_backlog = 16;       // cycles queued for the recording's writer thread
  std::string record_when_full;  // "block", "drop"; "" = block in fast mode, drop in real time
  std::string replay_dir;        // run on this recording instead of the simulator
};

// The simulated robot: scene, cameras, laser and ground truth built from a config.
struct SimulatedRobot {
  std::shared_ptr<const hw::Scene> scene;
  std::vector<std::unique_ptr<hw::TofCamera>> cameras;  // in config order
  std::unique_ptr<hw::LaserScanner> laser;
  std::unique_ptr<hw::TruthSource> truth;

  engine::Sensors sensors() const;
  std::vector<hw::TofCamera*> camera_pointers() const;
};

// Loads the scene at `scene_path` ("" = embedded default). Throws ConfigError.
std::shared_ptr<const hw::Scene> LoadScene(const std::string& scene_path);
// Throws ConfigError for a config with ros2.enabled: its sensors are ROS 2 topics, and a
// simulation of it (a floor model calibrated on a simulated floor, above all) would pass for
// the real robot's. `tofguard sim --publish`, the simulator standing in for those topics, clears
// the flag on its copy.
SimulatedRobot MakeSimulatedRobot(const engine::RobotConfig& config,
                                  std::shared_ptr<const hw::Scene> scene);

// The scene without its objects and drops: the floor a camera is calibrated on.
hw::Scene FreeFloorOf(const hw::Scene& scene);

// The robot configuration a command runs with: the file (or the embedded default), the preset
// chosen on the command line (if any) and the --set overrides. Throws ConfigError.
engine::RobotConfig LoadCommandConfig(const std::string& config_path, const std::string& preset,
                                      const std::vector<std::string>& overrides);

// Calibrates both simulated cameras of `config` on `free_floor` (CalibrateFloor, frames as
// there), and, with floor_calibration.card_reflectivity > 0, on the same floor under that card
// for the amplitude slope. `on_frame` as CalibrateFloor's.
engine::FloorModels CalibrateOnFloor(const engine::RobotConfig& config,
                                     const std::shared_ptr<const hw::Scene>& free_floor, int frames,
                                     FloorCalibrationReport* report,
                                     const FrameProgress& on_frame = {});

// The floor models the engine needs for `config`: loaded from floor_calibration.file when set
// (and checked against the cameras), else, if a camera's floor method is "calibrated",
// calibrated on the free floor of `scene` (its floor without objects or drops). Returns no
// models when none are needed; *note says where they came from.
std::optional<engine::FloorModels> PrepareFloorModels(const engine::RobotConfig& config,
                                                      const hw::Scene& scene, std::string* note);

}  // namespace tofguard::robot
