// The snapshot sink's copy of one cycle (robot::CopyCycle), which the engine's delivery node makes
// for a viewer: two cameras' six images, whole (the local monitor) or decimated to at most
// 320 x 240 (the remote monitor's stream, ros2.monitor_max_pixels). Arguments: width, height,
// max pixels (0 = every pixel).
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "engine/engine.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::robot {
namespace {

void BM_CopyCycle(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  const int max_pixels = static_cast<int>(state.range(2));
  engine::CycleSlot slot(2);
  cv::RNG rng(7);
  for (int c = 0; c < 2; ++c) {
    for (cv::Mat_<float>* m :
         {&slot.frames[c].distance_m, &slot.frames[c].amplitude, &slot.frames[c].intensity,
          &slot.results[c].distance_m, &slot.results[c].dl_m}) {
      m->create(height, width);
      rng.fill(*m, cv::RNG::UNIFORM, 0.3, 3.0);
    }
    slot.results[c].classes.create(height, width);
    rng.fill(slot.results[c].classes, cv::RNG::UNIFORM, 0, 5);
  }
  CycleSnapshot snapshot;
  for (auto _ : state) {
    CopyCycle(slot, &snapshot, max_pixels);
    benchmark::DoNotOptimize(snapshot.frames[0].distance_m.data);
  }
  state.counters["step"] = snapshot.image_step[0];
}
BENCHMARK(BM_CopyCycle)
    ->Args({640, 480, 0})
    ->Args({640, 480, 320 * 240})
    ->Args({224, 172, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tofguard::robot
