// The simulated ToF camera (hw/sim_camera.h) with the default robot's left camera and the
// default SimOptions: constructing it (every optical path of the static scene, once per run)
// and acquiring one frame (scaling, interference, saturation, systematic error, noise; what
// runs every cycle). Items are pixels. Budget: a frame well under 5 ms of one core.
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/config.h"
#include "hw/scene.h"
#include "hw/sim_camera.h"
#include "robot/config_file.h"

namespace tofguard::hw {
namespace {

const char* const kScenes[] = {"flat_floor", "default", "corner", "cube"};

std::shared_ptr<const Scene> BenchScene(int index) {
  return std::make_shared<const Scene>(LoadSceneFile(std::string(TOFGUARD_SOURCE_DIR) +
                                                     "/config/scenes/" + kScenes[index] + ".yaml"));
}

void BM_SimTofCameraConstruct(benchmark::State& state) {
  const engine::RobotConfig robot = robot::LoadRobotConfig("");
  const auto scene = BenchScene(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    SimTofCamera camera(robot.cameras[0], scene, robot.simulation);
    benchmark::DoNotOptimize(&camera);
  }
  state.SetLabel(kScenes[state.range(0)]);
  state.SetItemsProcessed(state.iterations() * 64 * 48);
}
BENCHMARK(BM_SimTofCameraConstruct)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_SimTofCameraAcquire(benchmark::State& state) {
  const engine::RobotConfig robot = robot::LoadRobotConfig("");
  SimTofCamera camera(robot.cameras[0], BenchScene(static_cast<int>(state.range(0))),
                      robot.simulation);
  TofFrame frame;
  ExposureTiming timing;
  uint64_t cycle = 0;
  for (auto _ : state) {
    camera.Acquire(cycle++, timing, &frame);
    benchmark::DoNotOptimize(frame.distance_m.data);
  }
  state.SetLabel(kScenes[state.range(0)]);
  state.SetItemsProcessed(state.iterations() * 64 * 48);
}
BENCHMARK(BM_SimTofCameraAcquire)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tofguard::hw
