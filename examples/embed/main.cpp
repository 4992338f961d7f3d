// A program of its own running the tofguard engine on the simulated robot: the default robot in
// the default scene, a sink reading each virtual scan, and the engine's statistics at the end.
// Exits 1 when a cycle delivered no scan or a scan saw no obstacle in front of the robot.
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "engine/engine.h"
#include "robot/config_file.h"
#include "robot/simulated_robot.h"

namespace {

// Called once per cycle, in cycle order, from one engine thread.
class NearestObstacle : public tofguard::engine::ScanSink {
 public:
  void Consume(const tofguard::engine::CycleSlot& slot) override {
    float nearest = INFINITY;
    for (float r : slot.scan.tof_range_m) nearest = std::fmin(nearest, r);
    if (std::isfinite(nearest)) ++scans_with_obstacle_;
    ++scans_;
    std::printf("cycle %3llu: nearest camera obstacle %5.2f m, max speed %.2f m/s\n",
                static_cast<unsigned long long>(slot.scan.cycle), nearest,
                slot.scan.max_speed_mps);
  }
  int scans() const { return scans_; }
  int scans_with_obstacle() const { return scans_with_obstacle_; }

 private:
  int scans_ = 0;
  int scans_with_obstacle_ = 0;
};

}  // namespace

int main() {
  namespace engine = tofguard::engine;
  namespace robot = tofguard::robot;
  try {
    const engine::RobotConfig config = robot::LoadRobotConfig("");  // the embedded default
    const auto scene = robot::LoadScene("");                        // ... and its scene
    robot::SimulatedRobot sim = robot::MakeSimulatedRobot(config, scene);
    std::string note;
    const std::optional<engine::FloorModels> models =
        robot::PrepareFloorModels(config, *scene, &note);

    engine::Engine tofguard(config, sim.sensors(), engine::RunSettings{},
                            models ? &*models : nullptr);
    NearestObstacle sink;
    tofguard.AddSink(&sink);
    constexpr int kCycles = 20;
    tofguard.Run(kCycles);

    const engine::RunStats stats = tofguard.Stats();
    std::printf("%llu scans, latency p50 %.1f ms, max speed %.2f m/s\n",
                static_cast<unsigned long long>(stats.cycles), stats.latency.p50_s * 1e3,
                stats.max_speed_mps);
    if (sink.scans() != kCycles || sink.scans_with_obstacle() != kCycles) {
      std::fprintf(stderr, "embed: expected %d scans, each with an obstacle; got %d, %d\n",
                   kCycles, sink.scans(), sink.scans_with_obstacle());
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 1;
  }
}
