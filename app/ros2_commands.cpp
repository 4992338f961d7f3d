#include "app/ros2_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "app/stop_signal.h"
#include "core/yaml_reader.h"
#include "hw/trigger_chain.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"
#if TOFGUARD_ROS2
#include "robot/ros2_monitor_stream.h"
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

struct MonitorStreamRun {
  std::unique_ptr<robot::MonitorStream> stream;
};
void MonitorStreamDeleter::operator()(MonitorStreamRun* run) const { delete run; }

MonitorStreamPtr StartMonitorStream(const engine::RobotConfig& config, engine::Engine* engine) {
  if (config.ros2.monitor_rate_hz <= 0.0) return nullptr;
  MonitorStreamPtr run(new MonitorStreamRun);
  run->stream = std::make_unique<robot::MonitorStream>(config, engine);
  return run;
}

uint64_t MonitorStreamPublished(const MonitorStreamRun* run) {
  return run != nullptr ? run->stream->published() : 0;
}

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
  if (options.wait_s > 0.0 && !publisher.WaitForSubscribers(options.wait_s)) {
    std::cerr << "tofguard sim: no subscriber on every topic within " << options.wait_s
              << " s; publishing anyway\n";
  }
  std::cerr << "tofguard sim: publishing " << scene->name() << " on domain "
            << config.ros2.domain_id << " at " << config.rate_hz << " Hz\n";

  // Each sensor publishes as soon as it has read out, as its driver would: the odometry at the
  // cycle start, camera i when its frame is ready in the trigger chain (chained: B after A),
  // the laser when its sweep of scan_time (one period) is over. Every message is stamped with
  // its sensor's own time: the camera's exposure start, the laser's scan start. The sensor clock
  // (ns since the run started) maps to the steady clock for the due times and to the system
  // clock for the stamps; the messages of one cycle can fall in the next (107 ms of chain at
  // 10 Hz under preset C), so one thread sends them all in the order they are due, and
  // simulates each sensor's next reading ahead while nothing is due.
  enum : int { kLaser = -1, kOdometry = -2 };
  struct Due {
    int64_t at_ns;  // sensor clock
    uint64_t cycle;
    int sensor;        // camera index, kLaser or kOdometry
    int64_t stamp_ns;  // sensor clock
    hw::ExposureTiming timing;
    bool made = false;  // simulated into the sensor's buffer
    bool have = false;  // and delivered
  };
  const float scan_time_s = static_cast<float>(1.0 / config.rate_hz);
  const auto scan_time_ns = static_cast<int64_t>(std::llround(1e9 / config.rate_hz));
  std::vector<Due> pending;  // by at_ns, then as pushed
  auto push = [&](const Due& due) {
    pending.insert(std::upper_bound(pending.begin(), pending.end(), due,
                                    [](const Due& a, const Due& b) { return a.at_ns < b.at_ns; }),
                   due);
  };
  // One buffer per sensor: only its next message (its first pending) can be made.
  std::vector<TofFrame> frames(config.cameras.size());
  LaserScan scan;
  auto make = [&](Due* due) {
    if (due->sensor >= 0) {
      due->have = sim.cameras[static_cast<size_t>(due->sensor)]->Acquire(
          due->cycle, due->timing, &frames[static_cast<size_t>(due->sensor)]);
    } else if (due->sensor == kLaser) {
      due->have = sim.laser->Acquire(due->cycle, due->stamp_ns, &scan);
    } else {
      due->have = true;
    }
    due->made = true;
  };
  const hw::SystemClock clock;
  const auto start = std::chrono::steady_clock::now();
  const int64_t start_system_ns = clock.NowNs();
  auto sensor_now_ns = [&] {
    return static_cast<int64_t>((std::chrono::steady_clock::now() - start).count());
  };
  uint64_t next_cycle = 0, published = 0, late = 0;
  int64_t worst_late_ns = 0;
  while (stop.signal() == 0) {
    // A cycle's messages are all due at or after its start: add the next cycle's before one
    // that is due later.
    const bool more = options.cycles == 0 || next_cycle < options.cycles;
    if (more && (pending.empty() || pending.front().at_ns >= chain.Timing(next_cycle).start_ns)) {
      const hw::CycleTiming timing = chain.Timing(next_cycle);
      push({timing.start_ns, next_cycle, kOdometry, timing.start_ns, {}});
      for (int i = 0; i < timing.cameras; ++i) {
        push({timing.camera[i].ready_ns, next_cycle, i, timing.camera[i].exposure_start_ns,
              timing.camera[i]});
      }
      push({timing.laser_stamp_ns + scan_time_ns, next_cycle, kLaser, timing.laser_stamp_ns, {}});
      ++next_cycle;
      continue;
    }
    if (pending.empty()) break;
    // Ahead: each sensor's next message, unless one is due within a millisecond.
    std::vector<int> seen;
    for (Due& due : pending) {
      if (sensor_now_ns() + 1'000'000 >= pending.front().at_ns) break;
      if (std::find(seen.begin(), seen.end(), due.sensor) != seen.end()) continue;
      seen.push_back(due.sensor);
      if (!due.made) make(&due);
    }
    Due& due = pending.front();
    if (!due.made) make(&due);
    const auto due_time = start + std::chrono::nanoseconds(due.at_ns);
    std::this_thread::sleep_until(due_time);
    if (stop.signal() != 0) break;
    const int64_t late_ns = (std::chrono::steady_clock::now() - due_time).count();
    if (late_ns > 1'000'000) ++late;
    worst_late_ns = std::max(worst_late_ns, late_ns);
    const int64_t stamp_ns = start_system_ns + due.stamp_ns;
    if (due.sensor >= 0) {
      if (due.have) {
        publisher.PublishCamera(due.sensor, frames[static_cast<size_t>(due.sensor)], stamp_ns);
      }
    } else if (due.sensor == kLaser) {
      if (due.have) publisher.PublishLaser(scan, config.laser, stamp_ns, scan_time_s);
      ++published;  // one laser scan per cycle
    } else {
      hw::ros2::OdometrySample odometry;  // the simulated robot stands still
      odometry.valid = true;
      odometry.stamp_ns = stamp_ns;
      publisher.PublishOdometry(odometry, "base_link");
    }
    pending.erase(pending.begin());
  }
  std::cout << "tofguard sim: published " << published << " cycles";
  if (late > 0) {
    std::cout << " (" << late << " messages more than 1 ms late, worst "
              << worst_late_ns / 1'000'000 << " ms)";
  }
  std::cout << "\n";
  return 0;
}

#else

struct Ros2Run {};
struct MonitorStreamRun {};
void MonitorStreamDeleter::operator()(MonitorStreamRun* run) const { delete run; }
MonitorStreamPtr StartMonitorStream(const engine::RobotConfig& config, engine::Engine*) {
  if (config.ros2.monitor_rate_hz <= 0.0) return nullptr;
  throw ConfigError(config.source + ": ros2.monitor_rate_hz, but this tofguard is built without " +
                    "ROS 2 (TOFGUARD_ROS2=OFF)");
}
uint64_t MonitorStreamPublished(const MonitorStreamRun*) { return 0; }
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
