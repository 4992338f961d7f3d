// The robot configuration: sensors, trigger chain, simulation physics, processing options and
// engine settings, loaded strictly from YAML (unknown keys, wrong types and impossible values
// are errors naming the file, line and key). The embedded default is config/robots/default.yaml.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/robot_model.h"
#include "hw/ros2_options.h"
#include "hw/sim_options.h"
#include "hw/trigger_chain.h"
#include "nodes/floor_calibration.h"
#include "nodes/floor_classifier.h"
#include "nodes/floor_simple.h"
#include "nodes/flying_pixels.h"
#include "nodes/hidden_obstacles.h"
#include "nodes/input_check.h"
#include "nodes/merge.h"
#include "nodes/obstacle_memory.h"
#include "nodes/projection.h"
#include "nodes/smoothing.h"
#include "nodes/speed_governor.h"
#include "nodes/temporal_confirm.h"
#include "nodes/uncertainty.h"

namespace tofguard::engine {

// The thesis's robot: two cameras. A config has 1 to kMaxCameras (core/types.h).
inline constexpr int kDefaultCameraCount = 2;

// Options of every processing step; swapped as a whole between cycles.
struct ProcessingOptions {
  nodes::SmoothingOptions smoothing;
  nodes::UncertaintyOptions uncertainty;
  // Applied after the dL step, on the raw distances: flying pixels become unreliable.
  nodes::FlyingPixelOptions flying_pixels;
  nodes::FloorOptions floor;
  // The floor test per camera, one entry per camera (config: processing.floor.method, one name
  // for all cameras or a list of one per camera).
  std::vector<nodes::FloorMethod> floor_method =
      std::vector<nodes::FloorMethod>(kDefaultCameraCount, nodes::FloorMethod::kSimple);
  nodes::RansacFloorOptions ransac;  // config: processing.floor.ransac
  nodes::SlopeFloorOptions slope;    // config: processing.floor.slope
  // After the floor test, on its classes: obstacles that return the floor's range or no
  // usable one (nodes/hidden_obstacles.h).
  nodes::HiddenObstacleOptions hidden_obstacles;
  nodes::ProjectionOptions projection;
  // Per camera, after the projection, in cycle order: one-cycle obstacle beams are dropped.
  nodes::TemporalOptions temporal;
  nodes::MergeOptions merge;
  nodes::SpeedGovernorOptions speed;
  // After the merge, in cycle order, with odometry: obstacles that left the cameras' view.
  nodes::ObstacleMemoryOptions memory;

  void Describe(OptionVisitor& v);
  // The first problem, naming the option, or "".
  std::string Validate() const;
};

struct EngineOptions {
  int max_in_flight = 3;  // cycles between acquisition and scan output (tokens)
  int pending_depth = 1;  // acquired cycles that may wait for a token; beyond, the oldest drops
  // Boundary checks of the inputs (config: flat keys under engine, e.g. engine.recovery_frames).
  nodes::InputCheckOptions input;
  // Max speed while one camera is missing or refused, as a share of eq. 4.1's speed (both
  // cameras or the laser missing: 0, stop).
  double degraded_speed_factor = 0.5;
  // Cycles whose latency p99 is the reaction time of the speed governor.
  int reaction_window_cycles = 50;
  // A configuration whose estimated memory (MemoryEstimate) is larger is refused before anything
  // is allocated.
  int memory_limit_mb = 2048;

  void Describe(OptionVisitor& v);
  std::string Validate() const;
  // The fail-safes these options turn off, one line each naming the key (empty when none): a
  // value at the end of its range that disables a check is allowed, but said at start.
  std::vector<std::string> DisabledFailSafes() const;
};

// One floor model per camera, in camera order.
using FloorModels = std::vector<nodes::FloorModel>;

// Floor calibration (thesis 4.5.5.2): where the floor model comes from.
struct FloorCalibrationConfig {
  // A model written by `tofguard calibrate-floor --out FILE`, checked against the cameras when
  // loaded; relative paths are taken from the working directory. Empty: in simulation, a
  // camera whose floor method is "calibrated" is calibrated on the scene's free floor (its
  // floor without objects or drops) before the run, as the thesis did before operation.
  std::string file;
  int frames = 15;  // frames averaged per pixel (chapter 5: 15)
  // Simulation: after the bare floor, the same floor under a darker card of this reflectivity
  // (a sheet covering the view; the floor's is 0.5), as many frames, from which each camera's
  // range change per e-fold of amplitude is measured (nodes/amplitude_correction.h) for
  // floor.amplitude_correction_below / _above. 0 = no card: the models carry no amplitude slope.
  double card_reflectivity = 0.15;

  void Describe(OptionVisitor& v);
};

struct RobotConfig {
  std::string source = "<embedded default>";  // where it was read from, for messages
  // The preset (config/presets/<name>.yaml, or a preset file's path) under this config, "" for
  // none: its options apply wherever the robot config does not set them.
  std::string preset;
  FloorCalibrationConfig floor_calibration;
  double rate_hz = 10.0;
  Footprint footprint;
  hw::TriggerOptions trigger;
  std::vector<CameraConfig> cameras = std::vector<CameraConfig>(kDefaultCameraCount);
  LaserConfig laser;
  hw::SimOptions simulation;
  ProcessingOptions processing;
  EngineOptions engine;
  hw::Ros2Options ros2;  // real sensors and outputs over ROS 2 (hw/ros2/)

  // Every key of the robot config file; `cameras` is a list of 1 to kMaxCameras.
  void Describe(OptionVisitor& v);
  // The first problem with any option, naming its key, or "".
  std::string Validate() const;
};

// Every camera's integration time, in config order: the trigger chain's.
std::vector<double> IntegrationTimes(const RobotConfig& config);

}  // namespace tofguard::engine
