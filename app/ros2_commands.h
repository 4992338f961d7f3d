// The ROS 2 paths of the command line: `run` on a robot whose ros2.enabled is set (its sensors
// are ROS 2 topics, its outputs published), and `sim --publish`, the simulated robot's sensors
// on the same topics, so that the two processes are the real-robot path on one machine. In a
// build without ROS 2 (TOFGUARD_ROS2 off) both refuse with a clear error.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.h"
#include "engine/engine.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

struct Ros2Run;  // the robot's ROS 2 subscriptions
struct Ros2RunDeleter {
  void operator()(Ros2Run* run) const;
};
using Ros2RunPtr = std::unique_ptr<Ros2Run, Ros2RunDeleter>;

// The remote monitor's stream on `engine` (robot/ros2_monitor_stream.h) while it lives, when
// ros2.monitor_rate_hz > 0; else null. Throws ConfigError (no DDS, or a build without ROS 2).
struct MonitorStreamRun;
struct MonitorStreamDeleter {
  void operator()(MonitorStreamRun* run) const;
};
using MonitorStreamPtr = std::unique_ptr<MonitorStreamRun, MonitorStreamDeleter>;
MonitorStreamPtr StartMonitorStream(const engine::RobotConfig& config, engine::Engine* engine);
// Snapshots the stream published so far (0 for null).
uint64_t MonitorStreamPublished(const MonitorStreamRun* run);

// Refuses run options that have no meaning on real sensors (--scene, --replay). Throws
// ConfigError.
void CheckRos2Run(const robot::RunOptions& options);
// Connects to the configured topics (waiting for CameraInfo and a first scan) and completes
// *config with the sensors' geometry. Throws ConfigError.
Ros2RunPtr StartRos2(engine::RobotConfig* config);
engine::Sensors Ros2Sensors(const Ros2Run& run);
std::unique_ptr<engine::ScanSink> MakeRos2Sink(const Ros2Run& run,
                                               const engine::RobotConfig& config,
                                               const engine::Engine& engine);
// Per ROS 2 source (cameras, laser, odometry): messages received, delivered, superseded and
// refused by reason, as JSON for the run summary.
nlohmann::json Ros2SourcesJson(const Ros2Run& run);
// The same, one line per source.
void PrintRos2Sources(const Ros2Run& run, std::ostream& out);
// Floor models from floor_calibration.file only (no scene to calibrate on); a calibrated floor
// method without one is a ConfigError.
std::optional<engine::FloorModels> FileFloorModels(const engine::RobotConfig& config);

struct SimOptions {
  std::string config_path;
  std::string preset;
  std::vector<std::string> overrides;
  std::string scene_path;
  bool publish = false;
  uint64_t cycles = 0;   // 0: until SIGINT / SIGTERM
  double wait_s = 10.0;  // for a subscriber to every topic before the first cycle (0: none)
};
// Publishes the simulated robot's camera images, CameraInfo, laser scan and odometry on the
// config's ros2 topics at rate_hz, stamped on the system clock as the sensors were exposed.
int SimCommand(const SimOptions& options);

}  // namespace tofguard::app
