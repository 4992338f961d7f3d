// The recorder (robot/recording_writer.h) writing format 2 as a run would: two cameras' float
// frames and the laser scan per cycle, handed over by Consume() and written by its writer
// thread, with the backlog blocking so that nothing is dropped. One iteration is a recording of
// kCycles cycles, timed from the first Consume() to Close() returning (everything on disk), so
// the time per cycle is what the disk and the encoder sustain. Budget: at 10 Hz a cycle must be
// written in under 100 ms (counter `at_10hz` > 1: it keeps up, with that headroom).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "engine/engine.h"
#include "robot/config_file.h"
#include "robot/recording_writer.h"

namespace tofguard::robot {
namespace {

constexpr int kCycles = 20;

void BM_RecordCycle(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  engine::RobotConfig config = LoadRobotConfig("");
  engine::CycleSlot slot(static_cast<int>(config.cameras.size()));
  cv::RNG rng(7);
  for (size_t c = 0; c < config.cameras.size(); ++c) {
    config.cameras[c].intrinsics.width = width;
    config.cameras[c].intrinsics.height = height;
    TofFrame& frame = slot.frames[c];
    // Noisy readings, as a sensor's: nothing for an encoder to exploit.
    frame.distance_m.create(height, width);
    frame.amplitude.create(height, width);
    frame.intensity.create(height, width);
    rng.fill(frame.distance_m, cv::RNG::UNIFORM, 0.3, 3.0);
    rng.fill(frame.amplitude, cv::RNG::UNIFORM, 20.0, 4000.0);
    rng.fill(frame.intensity, cv::RNG::UNIFORM, 20.0, 4000.0);
    frame.integration_s = config.cameras[c].integration_s;
    slot.frame_ok[c] = true;
  }
  slot.laser.ranges_m.assign(config.laser.beams, 2.0f);
  slot.laser_ok = true;

  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("tofguard_recording_bench_" + std::to_string(getpid()));
  double bytes = 0.0;
  double seconds = 0.0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    const auto start = std::chrono::steady_clock::now();
    RecordingWriter writer(dir.string(), config, nullptr, RecordingOptions{});
    for (int k = 0; k < kCycles; ++k) {
      slot.cycle = k;
      writer.Consume(slot);
    }
    const RecordingStats stats = writer.Close();
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(took.count());
    seconds += took.count();
    if (!stats.error.empty() || stats.cycles_written != kCycles) {
      state.SkipWithError(("recording failed: " + stats.error).c_str());
      break;
    }
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      if (entry.is_regular_file()) bytes += static_cast<double>(entry.file_size());
    }
  }
  std::filesystem::remove_all(dir);
  // Rates over the wall time (the writer thread works while this one waits).
  const double cycles = static_cast<double>(state.iterations()) * kCycles;
  state.counters["ms_per_cycle"] = seconds > 0.0 ? 1e3 * seconds / cycles : 0.0;
  state.counters["MB_per_s"] = seconds > 0.0 ? bytes / seconds / 1e6 : 0.0;
  // Cycles written per second over the 10 Hz a robot needs: > 1 keeps up.
  state.counters["at_10hz"] = seconds > 0.0 ? cycles / seconds / 10.0 : 0.0;
}
BENCHMARK(BM_RecordCycle)
    ->Args({64, 48})
    ->Args({640, 480})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tofguard::robot
