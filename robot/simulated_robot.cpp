#include "robot/simulated_robot.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "core/periodic.h"
#include "core/yaml_reader.h"
#include "hw/ground_truth.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "robot/config_file.h"
#include "robot/floor_calibration_job.h"
#include "robot/floor_model_file.h"
#include "robot/scan_csv_sink.h"

namespace tofguard::robot {

engine::Sensors SimulatedRobot::sensors() const {
  engine::Sensors s;
  s.cameras = camera_pointers();
  s.laser = laser.get();
  s.truth = truth.get();
  return s;
}

std::vector<hw::TofCamera*> SimulatedRobot::camera_pointers() const {
  std::vector<hw::TofCamera*> p;
  for (const auto& camera : cameras) p.push_back(camera.get());
  return p;
}

std::shared_ptr<const hw::Scene> LoadScene(const std::string& scene_path) {
  if (scene_path.empty()) {
    return std::make_shared<const hw::Scene>(
        hw::ParseScene(DefaultSceneYaml(), "<embedded default scene>"));
  }
  return std::make_shared<const hw::Scene>(hw::LoadSceneFile(scene_path));
}

SimulatedRobot MakeSimulatedRobot(const engine::RobotConfig& config,
                                  std::shared_ptr<const hw::Scene> scene) {
  if (config.ros2.enabled) {
    throw ConfigError(config.source +
                      ": ros2.enabled: this robot's sensors are ROS 2 topics, so this command "
                      "cannot simulate it. `tofguard run` runs on the topics; record them with "
                      "`run --record DIR` and give this command --replay DIR, or simulate the "
                      "same robot with --set ros2.enabled=false");
  }
  if (const std::string problem = config.simulation.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": simulation: " + problem);
  }
  SimulatedRobot robot;
  robot.scene = scene;
  for (const CameraConfig& camera : config.cameras) {
    robot.cameras.push_back(std::make_unique<hw::SimTofCamera>(camera, scene, config.simulation));
  }
  robot.laser = std::make_unique<hw::SimLaser>(config.laser, scene);
  robot.truth = std::make_unique<hw::SceneTruth>(
      scene, std::vector<CameraConfig>(config.cameras.begin(), config.cameras.end()), config.laser);
  return robot;
}

engine::RobotConfig LoadCommandConfig(const std::string& config_path, const std::string& preset,
                                      const std::vector<std::string>& overrides) {
  std::vector<std::string> settings;
  if (!preset.empty()) settings.push_back("preset=" + preset);
  settings.insert(settings.end(), overrides.begin(), overrides.end());
  return LoadRobotConfig(config_path, settings);
}

hw::Scene FreeFloorOf(const hw::Scene& scene) {
  hw::SceneSpec spec;
  spec.name = "free floor of " + scene.name();
  spec.floor = scene.spec().floor;
  if (spec.floor.calibration_reflectivity >= 0.0) {
    // Calibrated on another covering than the one the run drives on (thesis Table 4.7).
    std::ostringstream covering;
    covering << ", another covering (reflectivity " << spec.floor.calibration_reflectivity << ")";
    spec.name += covering.str();
    spec.floor.reflectivity = spec.floor.calibration_reflectivity;
  }
  spec.floor.calibration_reflectivity = -1.0;
  return hw::Scene(spec);
}

namespace {

// The same free floor under the calibration's darker card (floor_calibration.card_reflectivity).
hw::Scene CardOf(const hw::Scene& free_floor, double card_reflectivity) {
  hw::SceneSpec spec = free_floor.spec();
  std::ostringstream name;
  name << free_floor.name() << " under a card (reflectivity " << card_reflectivity << ")";
  spec.name = name.str();
  spec.floor.reflectivity = card_reflectivity;
  return hw::Scene(spec);
}

}  // namespace

engine::FloorModels CalibrateOnFloor(const engine::RobotConfig& config,
                                     const std::shared_ptr<const hw::Scene>& free_floor, int frames,
                                     FloorCalibrationReport* report,
                                     const FrameProgress& on_frame) {
  SimulatedRobot robot = MakeSimulatedRobot(config, free_floor);
  if (config.floor_calibration.card_reflectivity <= 0.0) {
    return CalibrateFloor(config, robot.camera_pointers(), frames, report, 1ull << 40, nullptr,
                          on_frame);
  }
  SimulatedRobot card =
      MakeSimulatedRobot(config, std::make_shared<const hw::Scene>(CardOf(
                                     *free_floor, config.floor_calibration.card_reflectivity)));
  const std::vector<hw::TofCamera*> card_cameras = card.camera_pointers();
  return CalibrateFloor(config, robot.camera_pointers(), frames, report, 1ull << 40, &card_cameras,
                        on_frame);
}

std::optional<engine::FloorModels> PrepareFloorModels(const engine::RobotConfig& config,
                                                      const hw::Scene& scene, std::string* note) {
  if (!config.floor_calibration.file.empty()) {
    *note = config.floor_calibration.file;
    return LoadFloorModels(config.floor_calibration.file, config);
  }
  bool needed = false;
  for (nodes::FloorMethod m : config.processing.floor_method) {
    needed = needed || nodes::NeedsFloorModel(m);
  }
  if (!needed) {
    note->clear();
    return std::nullopt;
  }
  const auto free_floor = std::make_shared<const hw::Scene>(FreeFloorOf(scene));
  FloorCalibrationReport report;
  engine::FloorModels models = CalibrateOnFloor(config, free_floor, 0, &report);
  *note = "calibrated on the " + free_floor->name() + ", " +
          std::to_string(config.floor_calibration.frames) + " frames";
  return models;
}

}  // namespace tofguard::robot
