#include "engine/bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "engine/alloc_count.h"
#include "engine/config.h"
#include "engine/engine.h"
#include "engine/latest_snapshot_sink.h"
#include "engine/run.h"
#include "engine/yaml_reader.h"
#include "hw/memory_sensors.h"

namespace tofguard::engine {

namespace {

// The robot with both cameras resized to width x height, same field of view.
RobotConfig Resized(RobotConfig config, int width, int height) {
  for (CameraConfig& c : config.cameras) {
    c.intrinsics.width = width;
    c.intrinsics.height = height;
  }
  return config;
}

struct Recorded {
  std::array<std::unique_ptr<hw::TofCamera>, kCameraCount> cameras;
  std::unique_ptr<hw::LaserScanner> laser;
  std::unique_ptr<hw::TruthSource> truth;
};

// Renders `frames` cycles with the simulator and wraps them in memory replays.
Recorded Record(const RobotConfig& config, std::shared_ptr<const hw::Scene> scene, int frames) {
  SimulatedRobot sim = MakeSimulatedRobot(config, scene);
  hw::TriggerChain chain(config.trigger, config.rate_hz,
                         {config.cameras[0].integration_s, config.cameras[1].integration_s});
  Recorded out;
  for (int i = 0; i < kCameraCount; ++i) {
    out.cameras[i] = std::make_unique<hw::MemoryTofCamera>(
        config.cameras[i], hw::RecordTofFrames(*sim.cameras[i], chain, i, 0, frames));
  }
  std::vector<LaserScan> scans = hw::RecordLaserScans(*sim.laser, chain, 0, frames);
  std::vector<GroundTruth> truths(frames);
  for (int k = 0; k < frames; ++k) sim.truth->Fill(k, &truths[k]);
  out.laser = std::make_unique<hw::MemoryLaser>(config.laser, std::move(scans));
  out.truth = std::make_unique<hw::MemoryTruth>(std::move(truths));
  return out;
}

struct Measured {
  uint64_t cycles = 0;
  double rate = 0.0;
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double allocations_per_cycle = -1.0;
  uint64_t viewer_frames = 0;
  uint64_t sink_copies = 0;
};

// A viewer thread as the monitor's GUI loop: every 1/hz s it takes the newest snapshot and, when
// it is new, hands it to `viewer`. Runs from construction to destruction.
class ViewerThread {
 public:
  ViewerThread(LatestSnapshotSink* sink, SnapshotViewer* viewer, double hz)
      : thread_([this, sink, viewer, hz] {
          const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>(1.0 / hz));
          auto next = std::chrono::steady_clock::now();
          uint64_t seen = 0;
          while (!stop_.load()) {
            const CycleSnapshot& s = sink->Latest();
            if (s.valid && s.seq != seen) {
              seen = s.seq;
              if (viewer != nullptr) viewer->View(s);
              frames_.fetch_add(1);
            }
            next += period;
            std::this_thread::sleep_until(next);
          }
        }) {}
  ~ViewerThread() {
    stop_.store(true);
    thread_.join();
  }
  ViewerThread(const ViewerThread&) = delete;
  ViewerThread& operator=(const ViewerThread&) = delete;
  uint64_t frames() const { return frames_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  std::thread thread_;  // last: starts when the rest is ready
};

// One engine of a bench point, headless or with the monitor's sink and viewer attached.
struct BenchEngine {
  BenchEngine(const RobotConfig& config, const Sensors& sensors, int threads,
              const FloorModels* floor_models, const BenchOptions& options, bool monitor)
      : engine(config, sensors, RunSettings{threads, /*realtime=*/false}, floor_models) {
    if (monitor) {
      sink = std::make_unique<LatestSnapshotSink>();
      engine.AddSink(sink.get());
      if (options.viewer) viewer = options.viewer(config);
    }
  }
  // One timed run of `cycles`.
  Measured Run(uint64_t cycles, double viewer_hz) {
    std::optional<ViewerThread> thread;
    if (sink) thread.emplace(sink.get(), viewer.get(), viewer_hz);
    engine.ResetStats();
    const uint64_t copies_before = sink ? sink->copies() : 0;
    const uint64_t allocations_before = AllocationCount();
    engine.Run(cycles);
    const uint64_t allocations = AllocationCount() - allocations_before;
    const RunStats stats = engine.Stats();
    Measured m;
    m.cycles = stats.cycles;
    m.rate = stats.rate_hz;
    m.p50_ms = stats.engine_latency.p50_s * 1e3;
    m.p99_ms = stats.engine_latency.p99_s * 1e3;
    if (AllocationCountingAvailable()) {
      m.allocations_per_cycle = static_cast<double>(allocations) / stats.cycles;
    }
    if (thread) m.viewer_frames = thread->frames();
    if (sink) m.sink_copies = sink->copies() - copies_before;
    return m;
  }
  Engine engine;
  std::unique_ptr<LatestSnapshotSink> sink;
  std::unique_ptr<SnapshotViewer> viewer;
};

}  // namespace

std::vector<BenchResult> RunBench(const BenchOptions& options) {
  std::shared_ptr<const hw::Scene> scene = LoadScene(options.scene_path);
  std::vector<BenchResult> results;
  for (const std::string& preset : options.presets) {
    const RobotConfig base = LoadCommandConfig(options.config_path, preset, {});
    for (const auto& [width, height] : options.sizes) {
      const RobotConfig config = Resized(base, width, height);
      std::string floor_note;
      const std::optional<FloorModels> floor_models =
          PrepareFloorModels(config, *scene, &floor_note);
      Recorded recorded = Record(config, scene, options.frames);
      Sensors sensors;
      for (int i = 0; i < kCameraCount; ++i) sensors.cameras[i] = recorded.cameras[i].get();
      sensors.laser = recorded.laser.get();
      sensors.truth = recorded.truth.get();

      for (int threads : options.threads) {
        std::vector<std::unique_ptr<BenchEngine>> engines;
        engines.push_back(std::make_unique<BenchEngine>(
            config, sensors, threads, floor_models ? &*floor_models : nullptr, options, false));
        if (options.monitor) {
          engines.push_back(std::make_unique<BenchEngine>(
              config, sensors, threads, floor_models ? &*floor_models : nullptr, options, true));
        }
        // Warm-up: sizes every buffer and the task pools, and estimates the rate.
        for (auto& e : engines) e->engine.Run(50);
        engines[0]->engine.ResetStats();
        engines[0]->engine.Run(200);
        const double warm_rate = std::max(1.0, engines[0]->engine.Stats().rate_hz);
        const uint64_t cycles =
            std::max<uint64_t>(100, static_cast<uint64_t>(warm_rate * options.seconds));

        // Headless and attached runs alternate, so that drift in the machine's load hits both.
        std::vector<std::vector<Measured>> runs(engines.size());
        for (int r = 0; r < options.repeats; ++r) {
          for (size_t e = 0; e < engines.size(); ++e) {
            runs[e].push_back(engines[e]->Run(cycles, options.viewer_hz));
          }
        }
        for (size_t e = 0; e < engines.size(); ++e) {
          std::sort(runs[e].begin(), runs[e].end(),
                    [](const Measured& a, const Measured& b) { return a.rate < b.rate; });
          const Measured& median = runs[e][runs[e].size() / 2];
          BenchResult result;
          result.preset = base.preset;
          result.width = width;
          result.height = height;
          result.threads = engines[e]->engine.threads();
          result.cycles = median.cycles;
          result.cycles_per_s = median.rate;
          result.latency_p50_ms = median.p50_ms;
          result.latency_p99_ms = median.p99_ms;
          result.allocations_per_cycle = median.allocations_per_cycle;
          result.monitor = e == 1;
          result.viewer_frames = median.viewer_frames;
          result.sink_copies = median.sink_copies;
          results.push_back(result);
        }
      }
    }
  }
  return results;
}

namespace {

double SpeedupOf(const std::vector<BenchResult>& results, const BenchResult& r) {
  for (const BenchResult& one : results) {
    if (one.preset == r.preset && one.width == r.width && one.height == r.height &&
        one.threads == 1 && one.monitor == r.monitor) {
      return one.cycles_per_s > 0 ? r.cycles_per_s / one.cycles_per_s : 0.0;
    }
  }
  return 0.0;
}

}  // namespace

nlohmann::json BenchJson(const std::vector<BenchResult>& results) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchResult& r : results) {
    rows.push_back({{"preset", r.preset},
                    {"width", r.width},
                    {"height", r.height},
                    {"threads", r.threads},
                    {"cycles", r.cycles},
                    {"cycles_per_s", r.cycles_per_s},
                    {"latency_ms", {{"p50", r.latency_p50_ms}, {"p99", r.latency_p99_ms}}},
                    {"allocations_per_cycle", r.allocations_per_cycle},
                    {"monitor", r.monitor},
                    {"viewer_frames", r.viewer_frames},
                    {"sink_copies", r.sink_copies},
                    {"speedup_vs_1_thread", SpeedupOf(results, r)}});
  }
  return {{"results", rows}};
}

int BenchCommand(const BenchOptions& options) {
  const std::vector<BenchResult> results = RunBench(options);
  std::printf("tofguard bench: engine throughput, frames replayed from memory (median of %d)\n",
              options.repeats);
  std::printf("%-7s %-9s %-8s %7s %12s %12s %12s %13s %9s\n", "preset", "sensor", "monitor",
              "threads", "cycles/s", "lat p50 ms", "lat p99 ms", "allocs/cycle", "speedup");
  for (const BenchResult& r : results) {
    char size[32];
    std::snprintf(size, sizeof(size), "%dx%d", r.width, r.height);
    char allocs[32];
    if (r.allocations_per_cycle < 0) {
      std::snprintf(allocs, sizeof(allocs), "n/a");
    } else {
      std::snprintf(allocs, sizeof(allocs), "%.2f", r.allocations_per_cycle);
    }
    std::printf("%-7s %-9s %-8s %7d %12.0f %12.3f %12.3f %13s %9.2f\n",
                r.preset.empty() ? "-" : r.preset.c_str(), size, r.monitor ? "attached" : "-",
                r.threads, r.cycles_per_s, r.latency_p50_ms, r.latency_p99_ms, allocs,
                SpeedupOf(results, r));
  }
  // The attached runs against the headless ones of the same point.
  for (size_t k = 1; k < results.size(); ++k) {
    const BenchResult& a = results[k];
    const BenchResult& h = results[k - 1];
    if (!a.monitor || h.monitor || h.cycles_per_s <= 0 || h.latency_p99_ms <= 0) continue;
    std::printf(
        "monitor attached, %dx%d, %d thread(s): rate %.1f %% of headless, latency p99 "
        "%+.1f %%, viewer took %llu snapshots, sink copied %llu of %llu cycles\n",
        a.width, a.height, a.threads, 100.0 * a.cycles_per_s / h.cycles_per_s,
        100.0 * (a.latency_p99_ms / h.latency_p99_ms - 1.0),
        static_cast<unsigned long long>(a.viewer_frames),
        static_cast<unsigned long long>(a.sink_copies), static_cast<unsigned long long>(a.cycles));
  }
  if (!options.json_path.empty()) {
    std::ofstream out(options.json_path);
    if (!out) throw ConfigError(options.json_path + ": cannot open for writing");
    out << BenchJson(results).dump(2) << "\n";
    if (!out) throw ConfigError(options.json_path + ": write failed");
  }
  return 0;
}

}  // namespace tofguard::engine
