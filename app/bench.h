// `tofguard bench`: throughput of the engine, not of the simulator. Frames are rendered by the
// simulator before timing starts and replayed from memory through the same graph; each size
// runs warm-up cycles, then `repeats` rounds, each round one timed run of every thread count
// (and, with --monitor, headless and attached), in reversed order every other round, so that
// a change of the machine's load lands on both sides of a ratio. A point reports its median
// run; a ratio (2-thread speedup, attached / headless) is the median of the per-round ratios,
// with their range.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robot/latest_snapshot_sink.h"

namespace tofguard::app {

struct BenchOptions {
  std::string config_path;  // "" = embedded default robot
  std::string scene_path;   // "" = embedded default scene
  // Presets to measure, each on top of the config; {""} = the config as it is.
  std::vector<std::string> presets = {""};
  std::vector<std::pair<int, int>> sizes = {{64, 48}, {224, 172}, {640, 480}};
  std::vector<int> threads = {1, 2};
  // Cameras per robot: 0 = the config's; else N copies of its first camera fanned out across
  // +-30 deg of yaw (each its own seed and trigger slot). The trigger chain must fit the rate.
  int cameras = 0;
  std::vector<std::string> overrides;  // KEY=VALUE on top of config and preset
  double seconds = 1.0;                // target length of one timed run
  int repeats = 3;
  int frames = 8;  // distinct pre-rendered frames per camera
  std::string json_path;
  // Also measure every point with the monitor attached: a LatestSnapshotSink on the engine and a
  // viewer thread taking the newest snapshot viewer_hz times a second and handing it, when new,
  // to a viewer made by `viewer` (none: the take alone). Each repeat runs one headless and one
  // attached run back to back, headless first in even repeats and attached first in odd ones,
  // after the same warm-up for both.
  bool monitor = false;
  double viewer_hz = 60.0;
  robot::SnapshotViewerFactory viewer;
  std::string viewer_name = "monitor";  // what is attached, in the report
  // The attached sink copies a cycle at most this often (LatestSnapshotSink).
  std::chrono::nanoseconds sink_interval = robot::kDefaultMinCopyInterval;
  // ... and decimates its images as the monitor stream does (ros2.monitor_max_pixels).
  bool sink_decimates = false;
  // Called just before every timed run with its round, its threads and whether it is the
  // attached one (tests).
  std::function<void(int repeat, int threads, bool monitor)> on_timed_run;
};

// One repeat of a monitor point: its headless and attached runs, back to back.
struct PairedRun {
  bool attached_first = false;
  double headless_cycles_per_s = 0.0;
  double attached_cycles_per_s = 0.0;
  double headless_latency_p99_ms = 0.0;
  double attached_latency_p99_ms = 0.0;
  double rate_ratio = 0.0;         // attached / headless cycles/s (0: headless measured 0)
  double latency_p99_ratio = 0.0;  // attached / headless latency p99 (0: headless measured 0)
};

struct RatioSummary {
  double median = 0.0;  // of an even count: the mean of the middle two
  double min = 0.0;
  double max = 0.0;
};

struct BenchResult {
  std::string preset;  // "" = the config as it is
  int width = 0;
  int height = 0;
  int threads = 0;
  uint64_t cycles = 0;
  double cycles_per_s = 0.0;  // median over repeats
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  double allocations_per_cycle = -1.0;  // -1 = not counted in this build
  bool monitor = false;                 // measured with the monitor attached
  uint64_t viewer_frames = 0;           // monitor: new snapshots the viewer took (median run)
  uint64_t sink_copies = 0;             // monitor: cycles the sink copied (median run)
  // monitor, median run: the viewer thread's CPU time and the sink's copies (on the engine's
  // delivery node), per second of the run.
  double viewer_cpu_ms_per_s = 0.0;
  double copy_ms_per_s = 0.0;
  // Monitor rows: the pairs, one per repeat, and the verdict over them.
  std::vector<PairedRun> paired;
  RatioSummary rate_ratio;
  RatioSummary latency_p99_ratio;
  // Rows of more than one thread: per round this run's cycles/s over the 1-thread run's of the
  // same round (headless or attached alike), and their summary; empty without a 1-thread run.
  std::vector<double> speedups;
  RatioSummary speedup;
  double load_average_1min = -1.0;  // after the point's last round; -1 = unknown
};

// What the numbers were measured on: the CPU, its cores and the load around the bench.
struct BenchMachine {
  std::string cpu_model;  // /proc/cpuinfo's "model name", "" if unknown
  int cores = 0;          // std::thread::hardware_concurrency()
  std::array<double, 3> load_average{-1.0, -1.0, -1.0};  // 1, 5, 15 min; -1 = unknown
};
BenchMachine MachineNow();

std::vector<BenchResult> RunBench(const BenchOptions& options);

// The performance targets (issue 24, docs/performance.md), measured in one run and printed as
// the README's Markdown table with met / not met beside each: every shipped preset at 64x48
// and 640x480 on 1 and 2 threads (interleaved), three 224x172 cameras at 30 Hz on one
// thread, the default chain against the reference kernel at every size, allocations.
// `base` gives seconds, repeats and the config; returns 0.
int BenchTargetsCommand(const BenchOptions& base, std::ostream& out);
// With `before` and `after`, also the machine and its load at the start and the end.
nlohmann::json BenchJson(const std::vector<BenchResult>& results,
                         const BenchMachine* before = nullptr, const BenchMachine* after = nullptr);
int BenchCommand(const BenchOptions& options);

}  // namespace tofguard::app
