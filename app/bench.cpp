#include "app/bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "app/progress.h"
#include "bench/reference_pipeline.h"
#include "core/alloc_count.h"
#include "core/yaml_reader.h"
#include "engine/config.h"
#include "engine/engine.h"
#include "hw/memory_sensors.h"
#include "hw/trigger_chain.h"
#include "robot/latest_snapshot_sink.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

// The robot with its cameras resized to width x height, same field of view; with `cameras` >
// 0, that many copies of the first camera fanned out across +-30 deg of yaw.
engine::RobotConfig Resized(engine::RobotConfig config, int width, int height, int cameras) {
  if (cameras > 0) {
    if (cameras > kMaxCameras) {
      throw ConfigError("--cameras " + std::to_string(cameras) + ": at most " +
                        std::to_string(kMaxCameras));
    }
    const CameraConfig first = config.cameras[0];
    config.cameras.clear();
    for (int i = 0; i < cameras; ++i) {
      CameraConfig c = first;
      const double share = cameras == 1 ? 0.5 : static_cast<double>(i) / (cameras - 1);
      c.name = "camera" + std::to_string(i);
      c.mount.yaw_rad = (share - 0.5) * (60.0 * std::numbers::pi / 180.0);
      c.mount.y_m = first.mount.y_m * (1.0 - 2.0 * share);
      c.seed = first.seed + 12 * static_cast<uint64_t>(i);
      config.cameras.push_back(c);
    }
    config.processing.floor_method.assign(config.cameras.size(),
                                          config.processing.floor_method.front());
    const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
    if (chain.MaxInterferenceFreeRate() < config.rate_hz) {
      std::ostringstream s;
      s << "--cameras " << cameras << ": their trigger chain fits " << std::fixed
        << std::setprecision(1) << chain.MaxInterferenceFreeRate() << " Hz, the robot runs at "
        << config.rate_hz
        << " Hz: lower rate_hz or the trigger timings (--set "
           "trigger.readout_ms=...)";
      throw ConfigError(s.str());
    }
  }
  for (CameraConfig& c : config.cameras) {
    c.intrinsics.width = width;
    c.intrinsics.height = height;
  }
  return config;
}

struct Recorded {
  std::vector<std::unique_ptr<hw::TofCamera>> cameras;
  std::unique_ptr<hw::LaserScanner> laser;
  std::unique_ptr<hw::TruthSource> truth;
};

// Renders `frames` cycles with the simulator and wraps them in memory replays.
Recorded Record(const engine::RobotConfig& config, std::shared_ptr<const hw::Scene> scene,
                int frames) {
  robot::SimulatedRobot sim = robot::MakeSimulatedRobot(config, scene);
  hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  Recorded out;
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    out.cameras.push_back(std::make_unique<hw::MemoryTofCamera>(
        config.cameras[i],
        hw::RecordTofFrames(*sim.cameras[i], chain, static_cast<int>(i), 0, frames)));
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
  double viewer_cpu_ms_per_s = 0.0;
  double copy_ms_per_s = 0.0;
};

// One engine of a bench point, headless or with the monitor's sink and viewer attached.
struct BenchEngine {
  BenchEngine(const engine::RobotConfig& config, const engine::Sensors& sensors, int threads,
              const engine::FloorModels* floor_models, const BenchOptions& options, bool monitor)
      : engine(config, sensors, engine::RunSettings{threads, /*realtime=*/false}, floor_models) {
    if (monitor) {
      sink = std::make_unique<robot::LatestSnapshotSink>(
          0, options.sink_interval, options.sink_decimates ? config.ros2.monitor_max_pixels : 0);
      engine.AddSink(sink.get());
      if (options.viewer) viewer = options.viewer(config);
    }
  }
  // One timed run of `cycles`.
  Measured Run(uint64_t cycles, double viewer_hz) {
    std::optional<robot::SnapshotViewerThread> thread;
    if (sink) thread.emplace(sink.get(), viewer.get(), viewer_hz);
    engine.ResetStats();
    const uint64_t copies_before = sink ? sink->copies() : 0;
    const int64_t copy_ns_before = sink ? sink->copy_ns() : 0;
    const uint64_t allocations_before = AllocationCount();
    engine.Run(cycles);
    const uint64_t allocations = AllocationCount() - allocations_before;
    const engine::RunStats stats = engine.Stats();
    Measured m;
    m.cycles = stats.cycles;
    m.rate = stats.rate_hz;
    m.p50_ms = stats.engine_latency.p50_s * 1e3;
    m.p99_ms = stats.engine_latency.p99_s * 1e3;
    if (AllocationCountingAvailable()) {
      m.allocations_per_cycle = static_cast<double>(allocations) / stats.cycles;
    }
    const double seconds = m.rate > 0.0 ? static_cast<double>(m.cycles) / m.rate : 0.0;
    const auto per_s = [&](int64_t ns) { return seconds > 0.0 ? ns * 1e-6 / seconds : 0.0; };
    if (thread) {
      m.viewer_frames = thread->frames();
      m.viewer_cpu_ms_per_s = per_s(thread->cpu_ns());
    }
    if (sink) {
      m.sink_copies = sink->copies() - copies_before;
      m.copy_ms_per_s = per_s(sink->copy_ns() - copy_ns_before);
    }
    return m;
  }
  engine::Engine engine;
  std::unique_ptr<robot::LatestSnapshotSink> sink;
  std::unique_ptr<robot::SnapshotViewer> viewer;
};

double Ratio(double attached, double headless) { return headless > 0 ? attached / headless : 0.0; }

std::vector<PairedRun> Pairs(const std::vector<Measured>& headless,
                             const std::vector<Measured>& attached,
                             const std::vector<bool>& attached_first) {
  std::vector<PairedRun> out;
  for (size_t r = 0; r < headless.size(); ++r) {
    PairedRun p;
    p.attached_first = attached_first[r];
    p.headless_cycles_per_s = headless[r].rate;
    p.attached_cycles_per_s = attached[r].rate;
    p.headless_latency_p99_ms = headless[r].p99_ms;
    p.attached_latency_p99_ms = attached[r].p99_ms;
    p.rate_ratio = Ratio(attached[r].rate, headless[r].rate);
    p.latency_p99_ratio = Ratio(attached[r].p99_ms, headless[r].p99_ms);
    out.push_back(p);
  }
  return out;
}

RatioSummary Summarize(std::vector<double> v) {
  RatioSummary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

RatioSummary Summarize(const std::vector<PairedRun>& paired, double PairedRun::*ratio) {
  std::vector<double> v;
  for (const PairedRun& p : paired) v.push_back(p.*ratio);
  return Summarize(std::move(v));
}

}  // namespace

std::vector<BenchResult> RunBench(const BenchOptions& options) {
  std::shared_ptr<const hw::Scene> scene = robot::LoadScene(options.scene_path);
  std::vector<BenchResult> results;
  for (const std::string& preset : options.presets) {
    const engine::RobotConfig base =
        robot::LoadCommandConfig(options.config_path, preset, options.overrides);
    for (const auto& [width, height] : options.sizes) {
      const engine::RobotConfig config = Resized(base, width, height, options.cameras);
      std::string floor_note;
      const std::optional<engine::FloorModels> floor_models =
          robot::PrepareFloorModels(config, *scene, &floor_note);
      Recorded recorded = Record(config, scene, options.frames);
      engine::Sensors sensors;
      for (const auto& camera : recorded.cameras) sensors.cameras.push_back(camera.get());
      sensors.laser = recorded.laser.get();
      sensors.truth = recorded.truth.get();

      // Every variant of this size: each thread count, headless and (with the monitor)
      // attached; all warmed up alike, then timed round by round.
      struct Variant {
        int threads = 0;
        bool monitor = false;
        std::unique_ptr<BenchEngine> bench;
        uint64_t cycles = 0;
        std::vector<Measured> runs;  // per round
      };
      std::vector<Variant> variants;
      for (int threads : options.threads) {
        for (bool monitor : {false, true}) {
          if (monitor && !options.monitor) continue;
          Variant v;
          v.threads = threads;
          v.monitor = monitor;
          v.bench = std::make_unique<BenchEngine>(
              config, sensors, threads, floor_models ? &*floor_models : nullptr, options, monitor);
          variants.push_back(std::move(v));
        }
      }
      // Warm-up: sizes every buffer and the task pools, and estimates the rate (a thread
      // count's headless rate sets the length of its timed runs, attached ones included).
      for (Variant& v : variants) {
        v.bench->engine.Run(50);
        v.bench->engine.ResetStats();
        v.bench->engine.Run(200);
      }
      for (Variant& v : variants) {
        for (const Variant& h : variants) {
          if (h.threads != v.threads || h.monitor) continue;
          const double warm_rate = std::max(1.0, h.bench->engine.Stats().rate_hz);
          v.cycles = std::max<uint64_t>(100, static_cast<uint64_t>(warm_rate * options.seconds));
        }
      }
      for (int r = 0; r < options.repeats; ++r) {
        for (size_t k = 0; k < variants.size(); ++k) {
          Variant& v = variants[r % 2 == 1 ? variants.size() - 1 - k : k];
          if (options.on_timed_run) options.on_timed_run(r, v.threads, v.monitor);
          v.runs.push_back(v.bench->Run(v.cycles, options.viewer_hz));
        }
      }
      double load[3] = {-1.0, -1.0, -1.0};
      const bool have_load = getloadavg(load, 3) >= 1;

      for (Variant& v : variants) {
        BenchResult result;
        if (v.monitor) {
          for (const Variant& h : variants) {
            if (h.threads != v.threads || h.monitor) continue;
            std::vector<bool> attached_first;
            for (int r = 0; r < options.repeats; ++r) attached_first.push_back(r % 2 == 1);
            result.paired = Pairs(h.runs, v.runs, attached_first);
            result.rate_ratio = Summarize(result.paired, &PairedRun::rate_ratio);
            result.latency_p99_ratio = Summarize(result.paired, &PairedRun::latency_p99_ratio);
          }
        }
        if (v.threads != 1) {
          for (const Variant& one : variants) {
            if (one.threads != 1 || one.monitor != v.monitor) continue;
            for (size_t r = 0; r < v.runs.size(); ++r) {
              result.speedups.push_back(Ratio(v.runs[r].rate, one.runs[r].rate));
            }
            result.speedup = Summarize(result.speedups);
          }
        }
        std::vector<Measured> sorted = v.runs;
        std::sort(sorted.begin(), sorted.end(),
                  [](const Measured& a, const Measured& b) { return a.rate < b.rate; });
        const Measured& median = sorted[sorted.size() / 2];
        result.preset = base.preset;
        result.width = width;
        result.height = height;
        result.threads = v.bench->engine.threads();
        result.cycles = median.cycles;
        result.cycles_per_s = median.rate;
        result.latency_p50_ms = median.p50_ms;
        result.latency_p99_ms = median.p99_ms;
        result.allocations_per_cycle = median.allocations_per_cycle;
        result.monitor = v.monitor;
        result.viewer_frames = median.viewer_frames;
        result.sink_copies = median.sink_copies;
        result.viewer_cpu_ms_per_s = median.viewer_cpu_ms_per_s;
        result.copy_ms_per_s = median.copy_ms_per_s;
        result.load_average_1min = have_load ? load[0] : -1.0;
        results.push_back(result);
      }
    }
  }
  return results;
}

namespace {

// The median speedup over the rounds: 1 for a 1-thread row, 0 when no 1-thread run was made.
double SpeedupOf(const BenchResult& r) {
  if (r.threads == 1) return 1.0;
  return r.speedups.empty() ? 0.0 : r.speedup.median;
}

nlohmann::json RatioJson(const RatioSummary& s) {
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}};
}

}  // namespace

BenchMachine MachineNow() {
  BenchMachine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon != std::string::npos)
      m.cpu_model = line.substr(line.find_first_not_of(' ', colon + 1));
    break;
  }
  m.cores = static_cast<int>(std::thread::hardware_concurrency());
  double load[3];
  if (getloadavg(load, 3) == 3) m.load_average = {load[0], load[1], load[2]};
  return m;
}

nlohmann::json BenchJson(const std::vector<BenchResult>& results, const BenchMachine* before,
                         const BenchMachine* after) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchResult& r : results) {
    nlohmann::json row({{"preset", r.preset},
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
                        {"viewer_cpu_ms_per_s", r.viewer_cpu_ms_per_s},
                        {"copy_ms_per_s", r.copy_ms_per_s},
                        {"speedup_vs_1_thread", SpeedupOf(r)},
                        {"load_average_1min", r.load_average_1min}});
    if (!r.speedups.empty()) {
      // Per round this run over the same round's 1-thread run, and their median and range.
      row["speedup"] = RatioJson(r.speedup);
      row["speedup"]["rounds"] = r.speedups;
    }
    if (r.monitor) {
      nlohmann::json pairs = nlohmann::json::array();
      for (const PairedRun& p : r.paired) {
        pairs.push_back({{"attached_first", p.attached_first},
                         {"headless_cycles_per_s", p.headless_cycles_per_s},
                         {"attached_cycles_per_s", p.attached_cycles_per_s},
                         {"headless_latency_p99_ms", p.headless_latency_p99_ms},
                         {"attached_latency_p99_ms", p.attached_latency_p99_ms},
                         {"rate_ratio", p.rate_ratio},
                         {"latency_p99_ratio", p.latency_p99_ratio}});
      }
      // The verdict: medians of the per-repeat attached / headless ratios.
      row["paired"] = {{"repeats", pairs},
                       {"rate_ratio", RatioJson(r.rate_ratio)},
                       {"latency_p99_ratio", RatioJson(r.latency_p99_ratio)}};
    }
    rows.push_back(row);
  }
  nlohmann::json out = {{"results", rows}};
  if (before != nullptr && after != nullptr) {
    out["machine"] = {{"cpu_model", before->cpu_model},
                      {"cores", before->cores},
                      {"load_average_before", before->load_average},
                      {"load_average_after", after->load_average}};
  }
  return out;
}

int BenchCommand(const BenchOptions& given) {
  BenchOptions options = given;
  const uint64_t runs = options.presets.size() * options.sizes.size() * options.threads.size() *
                        options.repeats * (options.monitor ? 2 : 1);
  uint64_t started = 0;
  Progress progress("bench", "timed runs");
  options.on_timed_run = [&](int repeat, int threads, bool monitor) {
    progress.Update(started++, runs);
    if (given.on_timed_run) given.on_timed_run(repeat, threads, monitor);
  };
  const BenchMachine before = MachineNow();
  const std::vector<BenchResult> results = RunBench(options);
  progress.Finish();
  const BenchMachine after = MachineNow();
  std::printf(
      "tofguard bench: engine throughput, frames replayed from memory (median of %d rounds)\n"
      "  %s, %d cores, load average %.2f before, %.2f after\n",
      options.repeats, before.cpu_model.empty() ? "CPU unknown" : before.cpu_model.c_str(),
      before.cores, before.load_average[0], after.load_average[0]);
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
                SpeedupOf(r));
  }
  // The 2-thread speedup per point: the median (min..max) of the per-round ratios.
  for (const BenchResult& r : results) {
    if (r.speedups.empty()) continue;
    std::printf("speedup, %s %dx%d%s, %d threads over 1: median of %zu rounds %.2f (%.2f..%.2f)\n",
                r.preset.empty() ? "-" : r.preset.c_str(), r.width, r.height,
                r.monitor ? " attached" : "", r.threads, r.speedups.size(), r.speedup.median,
                r.speedup.min, r.speedup.max);
  }
  // The verdict per point: the median (min..max) of the per-repeat attached / headless ratios,
  // each repeat a headless and an attached run back to back in alternating order.
  for (const BenchResult& a : results) {
    if (!a.monitor || a.paired.empty()) continue;
    std::printf(
        "%s attached, %dx%d, %d thread(s), median of %zu paired ratios: rate %.1f %% of "
        "headless (%.1f..%.1f), latency p99 %+.1f %% (%+.1f..%+.1f), viewer took %llu "
        "snapshots, sink copied %llu of %llu cycles\n",
        options.viewer_name.c_str(), a.width, a.height, a.threads, a.paired.size(),
        100.0 * a.rate_ratio.median, 100.0 * a.rate_ratio.min, 100.0 * a.rate_ratio.max,
        100.0 * (a.latency_p99_ratio.median - 1.0), 100.0 * (a.latency_p99_ratio.min - 1.0),
        100.0 * (a.latency_p99_ratio.max - 1.0), static_cast<unsigned long long>(a.viewer_frames),
        static_cast<unsigned long long>(a.sink_copies), static_cast<unsigned long long>(a.cycles));
    // What it used, less noisy than the rates: the viewer thread's CPU and the copies, over
    // the engine's threads' time.
    std::printf(
        "  its CPU: viewer thread %.2f ms/s, sink copies %.2f ms/s, %.2f %% of %d "
        "thread(s)\n",
        a.viewer_cpu_ms_per_s, a.copy_ms_per_s,
        100.0 * (a.viewer_cpu_ms_per_s + a.copy_ms_per_s) / (1000.0 * a.threads), a.threads);
    for (size_t r = 0; r < a.paired.size(); ++r) {
      const PairedRun& p = a.paired[r];
      std::printf(
          "  repeat %zu (%s first): cycles/s %.0f / %.0f = %.1f %%, lat p99 ms %.3f / %.3f = "
          "%+.1f %%\n",
          r, p.attached_first ? "attached" : "headless", p.attached_cycles_per_s,
          p.headless_cycles_per_s, 100.0 * p.rate_ratio, p.attached_latency_p99_ms,
          p.headless_latency_p99_ms, 100.0 * (p.latency_p99_ratio - 1.0));
    }
  }
  if (!options.json_path.empty()) {
    std::ofstream out(options.json_path);
    if (!out) throw ConfigError(options.json_path + ": cannot open for writing");
    out << BenchJson(results, &before, &after).dump(2) << "\n";
    if (!out) throw ConfigError(options.json_path + ": write failed");
  }
  return 0;
}

namespace {

// A whole number with thousands separators: 20,000.
std::string Thousands(double x) {
  const std::string digits = std::to_string(static_cast<long long>(std::llround(x)));
  std::string out;
  for (size_t k = 0; k < digits.size(); ++k) {
    const size_t left = digits.size() - k;
    if (k > 0 && left % 3 == 0 && digits[k - 1] != '-') out += ',';
    out += digits[k];
  }
  return out;
}

const char* Met(bool met) { return met ? "**met**" : "not met"; }

const BenchResult* Find(const std::vector<BenchResult>& results, const std::string& preset,
                        int width, int threads) {
  for (const BenchResult& r : results) {
    if (r.preset == preset && r.width == width && r.threads == threads && !r.monitor) return &r;
  }
  return nullptr;
}

}  // namespace

int BenchTargetsCommand(const BenchOptions& base, std::ostream& out) {
  constexpr double kRate64 = 20000.0, kRate640 = 400.0, kSpeedup = 1.8, kCoreShare = 0.1;
  constexpr double kRatio = 1.5;
  const BenchMachine before = MachineNow();
  // Every shipped preset, 1 and 2 threads interleaved round by round.
  BenchOptions presets = base;
  presets.presets = {"A", "B", "C", "drive", "slope", "safe"};
  presets.sizes = {{64, 48}, {640, 480}};
  presets.threads = {1, 2};
  presets.monitor = false;
  presets.cameras = 0;
  // Progress over the timed runs of both benches and the three kernel sizes.
  const auto runs_of = [](const BenchOptions& o) {
    return static_cast<uint64_t>(o.presets.size() * o.sizes.size() * o.threads.size() * o.repeats);
  };
  // The three heads below are one preset, size and thread count.
  uint64_t done = 0, total = runs_of(presets) + static_cast<uint64_t>(base.repeats) + 3;
  Progress progress("bench --targets", "steps");
  presets.on_timed_run = [&](int, int, bool) { progress.Update(done++, total); };
  const std::vector<BenchResult> rows = RunBench(presets);
  // Three modern heads: 224x172 with the trigger timings of a sensor that reads out in 4 ms (so
  // that three fit the chain), on one thread. Frames are replayed as fast as the engine goes,
  // so the cycles per second give the cost of a cycle, and the share of a core at 30 Hz is
  // 30 Hz over them (the simulator itself models the O3, at most 25 Hz).
  BenchOptions heads = base;
  heads.presets = {""};
  heads.sizes = {{224, 172}};
  heads.threads = {1};
  heads.monitor = false;
  heads.cameras = 3;
  heads.overrides.insert(heads.overrides.end(),
                         {"trigger.phase_readout_ms=1", "trigger.readout_ms=4"});
  heads.on_timed_run = presets.on_timed_run;
  const std::vector<BenchResult> three = RunBench(heads);
  // The default chain against the reference kernel, at every size.
  std::vector<bench::ChainAgainstReference> kernels;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{64, 48}, {224, 172}, {640, 480}}) {
    bench::DefaultChain chain(w, h);
    const int rounds = w * h <= 64 * 48 ? 2000 : (w * h <= 224 * 172 ? 300 : 60);
    progress.Update(done++, total);
    kernels.push_back(bench::MeasureChainAgainstReference(&chain, rounds));
  }
  progress.Finish();
  const BenchMachine after = MachineNow();

  out << "| preset | 64x48, 2 threads, cycles/s | 640x480, 2 threads, cycles/s | 2-thread speedup "
         "at "
         "640x480 |\n|---|---|---|---|\n";
  int met64 = 0, met640 = 0, met_speedup = 0, presets_seen = 0;
  double max_allocs = 0.0;
  for (const BenchResult& r : rows) max_allocs = std::max(max_allocs, r.allocations_per_cycle);
  for (const std::string& p : presets.presets) {
    const BenchResult* a = Find(rows, p, 64, 2);
    const BenchResult* b = Find(rows, p, 640, 2);
    if (a == nullptr || b == nullptr) continue;
    ++presets_seen;
    met64 += a->cycles_per_s >= kRate64;
    met640 += b->cycles_per_s >= kRate640;
    met_speedup += b->speedup.median >= kSpeedup;
    std::ostringstream sp;
    sp << std::fixed << std::setprecision(2) << b->speedup.median << " (" << b->speedup.min << "-"
       << b->speedup.max << ")";
    out << "| " << p << " | " << Thousands(a->cycles_per_s) << " "
        << Met(a->cycles_per_s >= kRate64) << " | " << Thousands(b->cycles_per_s) << " "
        << Met(b->cycles_per_s >= kRate640) << " | " << sp.str() << " "
        << Met(b->speedup.median >= kSpeedup) << " |\n";
  }
  out << "\n| target | measured | |\n|---|---|---|\n";
  out << "| every preset at least 20,000 cycles/s at 64x48 on 2 threads | " << met64 << " of "
      << presets_seen << " | " << Met(met64 == presets_seen) << " |\n";
  out << "| every preset at least 400 cycles/s at 640x480 on 2 threads | " << met640 << " of "
      << presets_seen << " | " << Met(met640 == presets_seen) << " |\n";
  out << "| 2-thread speedup at least 1.8 at 640x480, every preset (median of interleaved rounds) "
         "| "
      << met_speedup << " of " << presets_seen << " | " << Met(met_speedup == presets_seen)
      << " |\n";
  if (!three.empty()) {
    const double share = three[0].cycles_per_s > 0 ? 30.0 / three[0].cycles_per_s : 0.0;
    std::ostringstream m;
    m << std::fixed << std::setprecision(3) << share << " core ("
      << Thousands(three[0].cycles_per_s) << " cycles/s on 1 thread, preset " << three[0].preset
      << ")";
    out << "| three 224x172 cameras at 30 Hz under a tenth of one core | " << m.str() << " | "
        << Met(share > 0 && share < kCoreShare) << " |\n";
  }
  for (const bench::ChainAgainstReference& k : kernels) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(2) << k.ratio() << "x (chain " << std::setprecision(0)
      << k.chain_s * 1e6 << " us, reference " << k.reference_s * 1e6 << " us, one image copied "
      << std::setprecision(1) << k.copy_s * 1e6 << " us)";
    out << "| the default chain (" << k.preset << ") within 1.5x of the reference kernel at "
        << k.width << "x" << k.height << " | " << m.str() << " | " << Met(k.ratio() <= kRatio)
        << " |\n";
  }
  std::ostringstream allocs;
  allocs << std::fixed << std::setprecision(2) << max_allocs;
  out << "| zero allocations per cycle (the most of any point) | "
      << (max_allocs < 0 ? "not counted in this build" : allocs.str()) << " | "
      << Met(max_allocs == 0.0) << " |\n";
  out << "\n"
      << (before.cpu_model.empty() ? "CPU unknown" : before.cpu_model) << ", " << before.cores
      << " cores; load average " << std::fixed << std::setprecision(2) << before.load_average[0]
      << " before, " << after.load_average[0] << " after; medians of " << base.repeats
      << " rounds of " << base.seconds << " s. `tofguard bench --targets`.\n";
  return 0;
}

}  // namespace tofguard::app
