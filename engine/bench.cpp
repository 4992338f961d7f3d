#include "engine/bench.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "engine/alloc_count.h"
#include "engine/config.h"
#include "engine/engine.h"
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
        Engine engine(config, sensors, RunSettings{threads, /*realtime=*/false},
                      floor_models ? &*floor_models : nullptr);
        // Warm-up: sizes every buffer and the task pools, and estimates the rate.
        engine.Run(50);
        engine.ResetStats();
        engine.Run(200);
        const double warm_rate = std::max(1.0, engine.Stats().rate_hz);
        const uint64_t cycles =
            std::max<uint64_t>(100, static_cast<uint64_t>(warm_rate * options.seconds));

        std::vector<Measured> runs;
        for (int r = 0; r < options.repeats; ++r) {
          engine.ResetStats();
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
          runs.push_back(m);
        }
        std::sort(runs.begin(), runs.end(),
                  [](const Measured& a, const Measured& b) { return a.rate < b.rate; });
        const Measured& median = runs[runs.size() / 2];
        BenchResult result;
        result.preset = base.preset;
        result.width = width;
        result.height = height;
        result.threads = engine.threads();
        result.cycles = median.cycles;
        result.cycles_per_s = median.rate;
        result.latency_p50_ms = median.p50_ms;
        result.latency_p99_ms = median.p99_ms;
        result.allocations_per_cycle = median.allocations_per_cycle;
        results.push_back(result);
      }
    }
  }
  return results;
}

namespace {

double SpeedupOf(const std::vector<BenchResult>& results, const BenchResult& r) {
  for (const BenchResult& one : results) {
    if (one.preset == r.preset && one.width == r.width && one.height == r.height &&
        one.threads == 1) {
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
                    {"speedup_vs_1_thread", SpeedupOf(results, r)}});
  }
  return {{"results", rows}};
}

int BenchCommand(const BenchOptions& options) {
  const std::vector<BenchResult> results = RunBench(options);
  std::printf("tofguard bench: engine throughput, frames replayed from memory (median of %d)\n",
              options.repeats);
  std::printf("%-7s %-9s %7s %12s %12s %12s %13s %9s\n", "preset", "sensor", "threads", "cycles/s",
              "lat p50 ms", "lat p99 ms", "allocs/cycle", "speedup");
  for (const BenchResult& r : results) {
    char size[32];
    std::snprintf(size, sizeof(size), "%dx%d", r.width, r.height);
    char allocs[32];
    if (r.allocations_per_cycle < 0) {
      std::snprintf(allocs, sizeof(allocs), "n/a");
    } else {
      std::snprintf(allocs, sizeof(allocs), "%.2f", r.allocations_per_cycle);
    }
    std::printf("%-7s %-9s %7d %12.0f %12.3f %12.3f %13s %9.2f\n",
                r.preset.empty() ? "-" : r.preset.c_str(), size, r.threads, r.cycles_per_s,
                r.latency_p50_ms, r.latency_p99_ms, allocs, SpeedupOf(results, r));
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
