#include "app/ros2_commands.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "app/stop_signal.h"
#include "core/yaml_reader.h"
#include "hw/trigger_chain.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"
#if TOFGUARD_ROS2
#include "robot/ros2_robot.h"
#endif

namespace tofguard::app {

void CheckRos2Run(const robot::RunOptions& options) {
  if (!options.scene_path.empty()) {
    throw ConfigError("--scene: ros2.enabled runs on the robot's topics, not on a scene");
  }
}

std::optional<engine::FloorModels> FileFloorModels(const engine::RobotConfig& config) {
  if (!config.floor_calibration.file.empty()) {
    return robot::LoadFloorModels(config.floor_calibration.file, config);
  }
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    if (nodes::NeedsFloorModel(config.processing.floor_method[i])) {
      throw ConfigError(config.source + ": camera " + config.cameras[i].name + ": floor method '" +
                        nodes::FloorMethodName(config.processing.floor_method[i]) +
                        "' needs floor_calibration.file on real sensors");
    }
  }
  return std::nullopt;
}

#if TOFGUARD_ROS2

struct Ros2Run {
  std::unique_ptr<robot::Ros2Robot> robot;
};

void Ros2RunDeleter::operator()(Ros2Run* run) const { delete run; }

Ros2RunPtr StartRos2(engine::RobotConfig* config) {
  Ros2RunPtr run(new Ros2Run);
  std::cerr << "tofguard: ros2: waiting for CameraInfo and a laser scan on domain "
            << config->ros2.domain_id << "\n";
  run->robot = std::make_unique<robot::Ros2Robot>(config);
  return run;
}

engine::Sensors Ros2Sensors(const Ros2Run& run) { return run.robot->sensors(); }

namespace {

template <typename Each>
void ForEachSource(const Ros2Run& run, Each&& each) {
  for (const auto& camera : run.robot->cameras()) {
    each("camera " + camera->config().name, camera->counters());
  }
  each(std::string("laser"), run.robot->laser().counters());
  if (run.robot->odometry() != nullptr)
    each(std::string("odometry"), run.robot->odometry()->counters());
}

}  // namespace

nlohmann::json Ros2SourcesJson(const Ros2Run& run) {
  nlohmann::json sources = nlohmann::json::object();
  ForEachSource(run, [&](const std::string& name, const hw::ros2::SourceCounters& c) {
    nlohmann::json refused = nlohmann::json::object();
    for (int k = 0; k < hw::ros2::kRefusalCount; ++k) {
      refused[hw::ros2::RefusalName(static_cast<hw::ros2::Refusal>(k))] = c.refused[k].load();
    }
    sources[name] = {{"received", c.received.load()},
                     {"delivered", c.delivered.load()},
                     {"superseded", c.superseded.load()},
                     {"refused", refused}};
  });
  return sources;
}

void PrintRos2Sources(const Ros2Run& run, std::ostream& out) {
  out << "  ROS 2 messages (received / superseded / refused by reason):\n";
  ForEachSource(run, [&](const std::string& name, const hw::ros2::SourceCounters& c) {
    out << "    " << name << ": " << c.received.load() << " / " << c.superseded.load() << " /";
    if (c.refused_total() == 0) out << " none";
    for (int k = 0; k < hw::ros2::kRefusalCount; ++k) {
      if (c.refused[k].load() == 0) continue;
      out << " " << hw::ros2::RefusalName(static_cast<hw::ros2::Refusal>(k)) << " "
          << c.refused[k].load();
    }
    out << "\n";
  });
}

std::unique_ptr<engine::ScanSink> MakeRos2Sink(const Ros2Run& run,
                                               const engine::RobotConfig& config,
                                               const engine::Engine& engine) {
  return std::make_unique<robot::Ros2Sink>(run.robot->participant(), config, run.robot.get(),
                                           &engine.live());
}

int SimCommand(const SimOptions& options) {
  if (!options.publish) throw ConfigError("sim: nothing to do without --publish");
  StopOnSignal stop;
  const engine::RobotConfig config =
      robot::LoadCommandConfig(options.config_path, options.preset, options.overrides);
  const std::shared_ptr<const hw::Scene> scene = robot::LoadScene(options.scene_path);
  // The simulator plays the sensors the config's topics carry.
  engine::RobotConfig simulated = config;
  simulated.ros2.enabled = false;
  robot::SimulatedRobot sim = robot::MakeSimulatedRobot(simulated, scene);
  hw::ros2::Participant participant(config.ros2.domain_id, config.ros2.dds_config);
  hw::ros2::Ros2SensorPublisher publisher(participant, config.cameras, config.ros2);
  const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  std::vector<TofFrame> frames(config.cameras.size());
  LaserScan scan;
  if (options.wait_s > 0.0 && !publisher.WaitForSubscribers(options.wait_s)) {
    std::cerr << "tofguard sim: no subscriber on every topic within " << options.wait_s
              << " s; publishing anyway\n";
  }
  std::cerr << "tofguard sim: publishing " << scene->name() << " on domain "
            << config.ros2.domain_id << " at " << config.rate_hz << " Hz\n";
  const hw::SystemClock clock;
  const auto period = std::chrono::duration<double>(1.0 / config.rate_hz);
  const auto start = std::chrono::steady_clock::now();
  uint64_t published = 0;
  for (uint64_t n = 0; options.cycles == 0 || n < options.cycles; ++n) {
    std::this_thread::sleep_until(start + n * period);
    if (stop.signal() != 0) break;
    const hw::CycleTiming timing = chain.Timing(n);
    // Each message is stamped when its sensor took it: that long before the cycle completed.
    const int64_t complete_ns = clock.NowNs();
    for (size_t i = 0; i < frames.size(); ++i) {
      const hw::ExposureTiming& t = timing.camera[i];
      if (!sim.cameras[i]->Acquire(n, t, &frames[i])) continue;
      publisher.PublishCamera(static_cast<int>(i), frames[i],
                              complete_ns - (timing.complete_ns() - t.exposure_start_ns));
    }
    if (sim.laser->Acquire(n, timing.laser_stamp_ns, &scan)) {
      publisher.PublishLaser(scan, config.laser,
                             complete_ns - (timing.complete_ns() - timing.laser_stamp_ns),
                             static_cast<float>(1.0 / config.rate_hz));
    }
    hw::ros2::OdometrySample odometry;  // the simulated robot stands still
    odometry.valid = true;
    odometry.stamp_ns = complete_ns;
    publisher.PublishOdometry(odometry, "base_link");
    ++published;
  }
  std::cout << "tofguard sim: published " << published << " cycles\n";
  return 0;
}

#else

struct Ros2Run {};
void Ros2RunDeleter::operator()(Ros2Run* run) const { delete run; }

Ros2RunPtr StartRos2(engine::RobotConfig* config) {
  throw ConfigError(config->source + ": ros2.enabled, but this tofguard is built without ROS 2 " +
                    "(TOFGUARD_ROS2=OFF)");
}
engine::Sensors Ros2Sensors(const Ros2Run&) { return {}; }
nlohmann::json Ros2SourcesJson(const Ros2Run&) { return nlohmann::json::object(); }
void PrintRos2Sources(const Ros2Run&, std::ostream&) {}
std::unique_ptr<engine::ScanSink> MakeRos2Sink(const Ros2Run&, const engine::RobotConfig&,
                                               const engine::Engine&) {
  return nullptr;
}
int SimCommand(const SimOptions&) {
  throw ConfigError("sim --publish: this tofguard is built without ROS 2 (TOFGUARD_ROS2=OFF)");
}

#endif

}  // namespace tofguard::app
