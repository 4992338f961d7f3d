#include "app/run_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/progress.h"
#include "app/recording_run.h"
#include "app/ros2_commands.h"
#include "app/stop_signal.h"
#include "core/alloc_count.h"
#include "core/periodic.h"
#include "core/yaml_reader.h"
#include "hw/ground_truth.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "hw/trigger_chain.h"
#include "robot/config_file.h"
#include "robot/floor_calibration_job.h"
#include "robot/floor_model_file.h"
#include "robot/scan_csv_sink.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

double Ms(double s) { return s * 1e3; }
double Us(double s) { return s * 1e6; }

nlohmann::json TimingJson(const TimingSummary& t, double scale) {
  return {{"count", t.count},
          {"mean", t.mean_s * scale},
          {"p50", t.p50_s * scale},
          {"p99", t.p99_s * scale},
          {"max", t.max_s * scale}};
}

// One live line on a terminal, refreshed twice a second until stopped, as wide as the terminal.
class StatusLine {
 public:
  // `sources`: the cameras' names in config order, then the laser's.
  StatusLine(const engine::Engine& engine, std::vector<std::string> sources, uint64_t total_cycles,
             bool enabled)
      : engine_(engine),
        sources_(std::move(sources)),
        total_cycles_(total_cycles),
        width_(TerminalWidth(STDERR_FILENO)) {
    if (enabled) ticker_.emplace(std::chrono::milliseconds(500), false, [this] { Print(); });
  }
  ~StatusLine() { Stop(); }
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  void Stop() {
    if (!ticker_) return;
    ticker_.reset();
    std::fputs("\r\033[K", stderr);
  }

 private:
  void Print() {
    const engine::LiveStatus& live = engine_.live();
    const uint64_t cycles = live.cycles.load();
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    const double rate = dt > 0 ? (cycles - last_cycles_) / dt : 0.0;
    last_cycles_ = cycles;
    last_ = now;
    LiveStatus status;
    status.cycles = cycles;
    status.total_cycles = total_cycles_;
    status.rate_hz = rate;
    status.latency_ms = live.last_latency_ns.load() * 1e-6;
    status.nearest_m = live.nearest_m.load();
    status.max_speed_mps = live.max_speed_mps.load();
    status.dropped = live.dropped.load();
    for (size_t i = 0; i < sources_.size(); ++i) {
      const size_t k = i + 1 == sources_.size() ? kMaxCameras : i;  // the laser last
      if (!live.out[k].load()) continue;
      const auto fault = static_cast<nodes::InputFault>(live.fault[k].load());
      status.out.push_back(
          sources_[i] + ": " +
          (fault == nodes::InputFault::kOk ? "step failed" : nodes::InputFaultName(fault)));
    }
    std::fprintf(stderr, "\r%s\033[K", StatusText(status, width_).c_str());
    std::fflush(stderr);
  }

  const engine::Engine& engine_;
  const std::vector<std::string> sources_;
  const uint64_t total_cycles_;
  const int width_;
  uint64_t last_cycles_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::optional<Periodic> ticker_;  // last: ticks only once the members above exist
};

// What the run cost the process: CPU time (all threads) and heap allocations.
struct RunCost {
  double cpu_s = 0.0;
  uint64_t allocations = 0;
};

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

void PrintRunCost(const RunCost& cost, uint64_t cycles, std::ostream& out) {
  const double n = std::max<double>(1.0, static_cast<double>(cycles));
  out << std::setprecision(3) << "  process cost per cycle: CPU " << cost.cpu_s * 1e3 / n
      << " ms (all threads)";
  if (AllocationCountingAvailable()) {
    out << std::setprecision(1) << ", allocations " << cost.allocations / n;
  }
  out << "\n";
}

}  // namespace

std::string StatusText(const LiveStatus& s, int width) {
  std::ostringstream line;
  if (!s.out.empty() || (s.cycles > 0 && s.max_speed_mps <= 0.0)) {
    line << (s.max_speed_mps <= 0.0 ? "STOP" : "DEGRADED");
    for (size_t i = 0; i < s.out.size(); ++i) line << (i ? ", " : " ") << s.out[i];
    line << " | ";
  }
  line << std::fixed << "cycle " << s.cycles;
  if (s.total_cycles > 0) {
    line << " of " << s.total_cycles;
    if (s.rate_hz > 0.0 && s.cycles < s.total_cycles) {
      line << ", " << TimeLeft((s.total_cycles - s.cycles) / s.rate_hz) << " left";
    }
  }
  line << std::setprecision(1) << "  " << s.rate_hz << " Hz  latency " << s.latency_ms
       << " ms  nearest ";
  if (std::isfinite(s.nearest_m)) {
    line << std::setprecision(2) << s.nearest_m << " m";
  } else {
    line << "none";
  }
  line << std::setprecision(2) << "  max speed " << s.max_speed_mps << " m/s  dropped "
       << s.dropped;
  return FitToWidth(line.str(), width);
}

std::string RunHeader(const RunSummary& s) {
  return "tofguard run: " + s.scene_name + " (" + s.config_source +
         (s.preset.empty() ? "" : ", preset " + s.preset) + "), " + std::to_string(s.threads) +
         " thread(s), " + (s.realtime ? "real-time" : "fast") + "\n";
}

nlohmann::json SummaryJson(const RunSummary& s) {
  nlohmann::json input_faults = nlohmann::json::object();
  for (int k = 1; k < nodes::kInputFaultCount; ++k) {
    input_faults[nodes::InputFaultName(static_cast<nodes::InputFault>(k))] =
        s.stats.input_faults[k];
  }
  nlohmann::json nodes = nlohmann::json::array();
  for (const engine::NodeTiming& n : s.stats.nodes) {
    nlohmann::json j = TimingJson(n.timing, 1e6);
    j["name"] = n.name;
    nodes.push_back(j);
  }
  const robot::DetectionScore& d = s.detection;
  nlohmann::json features = nlohmann::json::array();
  for (const RunSummary::FloorFeature& f : s.floor_features) {
    features.push_back({{"camera", f.camera},
                        {"option", f.feature.option},
                        {"needs", f.feature.needs},
                        {"available", f.feature.available}});
  }
  return {
      {"floor_features", features},
      {"config", s.config_source},
      {"preset", s.preset},
      {"floor_methods", s.floor_methods},
      {"floor_model", s.floor_model},
      {"scene", s.scene_name},
      {"threads", s.threads},
      {"realtime", s.realtime},
      {"cycles", s.stats.cycles},
      {"dropped", s.stats.dropped},
      {"acquire_failures", s.stats.acquire_failures},
      {"acquire_timeouts", s.stats.acquire_timeouts},
      {"step_failures", s.stats.step_failures},
      {"overlapped_frames", s.stats.overlapped_frames},
      {"input_faults", input_faults},
      {"degraded_scans", s.stats.degraded_scans},
      {"stop_scans", s.stats.stop_scans},
      {"reaction_time_s", s.stats.reaction_time_s},
      {"floor_fallbacks", s.stats.floor_fallbacks},
      {"max_in_flight_seen", s.stats.max_in_flight_seen},
      {"wall_s", s.stats.wall_s},
      {"rate_hz", s.stats.rate_hz},
      {"latency_ms", TimingJson(s.stats.latency, 1e3)},
      {"max_speed_mps", s.stats.max_speed_mps},
      {"reaction_speed_mps", s.stats.reaction_speed_mps},
      {"stop_scan_share",
       s.stats.cycles > 0 ? static_cast<double>(s.stats.stop_scans) / s.stats.cycles : 0.0},
      {"engine_latency_ms", TimingJson(s.stats.engine_latency, 1e3)},
      {"nodes_us", nodes},
      {"detection",
       {{"scans", d.scans},
        {"hazard_beams", d.hazard_beams},
        {"hit", d.hit},
        {"missed", d.missed},
        {"false_obstacle", d.false_obstacle},
        {"free_beams", d.free_beams},
        {"mean_error_m", d.mean_error_m()}}},
  };
}

void PrintSummary(const RunSummary& s, std::ostream& out) {
  const engine::RunStats& st = s.stats;
  out << std::fixed;
  if (!s.header_printed) out << RunHeader(s);
  out << "  floor test";
  for (const std::string& m : s.floor_methods) out << " " << m;
  if (!s.floor_model.empty()) out << "  (floor model: " << s.floor_model << ")";
  const std::vector<uint64_t>& fallbacks = s.stats.floor_fallbacks;
  if (std::any_of(fallbacks.begin(), fallbacks.end(), [](uint64_t n) { return n > 0; })) {
    out << "  RANSAC plane refused, simple distance used:";
    for (size_t i = 0; i < fallbacks.size(); ++i) out << (i == 0 ? " " : " / ") << fallbacks[i];
    out << " frames";
  }
  out << "\n";
  for (const RunSummary::FloorFeature& f : s.floor_features) {
    out << "  " << f.camera << ": " << f.feature.option << " "
        << (f.feature.available ? "in use" : "UNAVAILABLE, off: needs ")
        << (f.feature.available ? "" : f.feature.needs) << "\n";
  }
  out << std::setprecision(1) << "  cycles " << st.cycles << "  dropped " << st.dropped
      << "  acquire failures " << st.acquire_failures;
  if (st.acquire_timeouts > 0) out << " (" << st.acquire_timeouts << " past the deadline)";
  out << "  step failures " << st.step_failures << "  overlapped frames " << st.overlapped_frames
      << "  rate " << st.rate_hz << " Hz  (" << std::setprecision(2) << st.wall_s << " s)\n";
  out << "  inputs refused";
  bool any_fault = false;
  for (int k = 1; k < nodes::kInputFaultCount; ++k) {
    if (st.input_faults[k] == 0) continue;
    out << " " << nodes::InputFaultName(static_cast<nodes::InputFault>(k)) << " "
        << st.input_faults[k];
    any_fault = true;
  }
  if (!any_fault) out << " none";
  out << "  degraded scans " << st.degraded_scans << "  stop scans " << st.stop_scans << "\n";
  out << std::setprecision(2) << "  latency exposure->scan  p50 " << Ms(st.latency.p50_s)
      << " ms  p99 " << Ms(st.latency.p99_s) << " ms  max " << Ms(st.latency.max_s) << " ms\n";
  const double stop_percent = st.cycles > 0 ? 100.0 * st.stop_scans / st.cycles : 0.0;
  out << "  max safe speed " << std::setprecision(3) << st.max_speed_mps
      << " m/s (the lowest commanded; " << st.stop_scans << " of " << st.cycles
      << " scans stopped, " << std::setprecision(1) << stop_percent << " %)\n";
  out << "  reaction time " << Ms(st.reaction_time_s)
      << " ms = cycle period x confirmation cycles + worst recent latency p99: eq. 4.1 "
      << std::setprecision(3) << st.reaction_speed_mps << " m/s with every source in\n"
      << std::setprecision(2);
  out << "  engine latency          p50 " << Ms(st.engine_latency.p50_s) << " ms  p99 "
      << Ms(st.engine_latency.p99_s) << " ms\n";
  out << "  node times (us)            count      mean       p50       p99       max\n";
  for (const engine::NodeTiming& n : st.nodes) {
    out << "    " << std::left << std::setw(22) << n.name << std::right << std::setw(9)
        << n.timing.count << std::setprecision(1) << std::setw(10) << Us(n.timing.mean_s)
        << std::setw(10) << Us(n.timing.p50_s) << std::setw(10) << Us(n.timing.p99_s)
        << std::setw(10) << Us(n.timing.max_s) << "\n";
  }
  const robot::DetectionScore& d = s.detection;
  out << "  detection vs ground truth over " << d.scans << " scans: hazard beams " << d.hazard_beams
      << "  hit " << d.hit << "  missed " << d.missed << "  false obstacle " << d.false_obstacle
      << "  free beams " << d.free_beams << "  mean error " << std::setprecision(3)
      << d.mean_error_m() << " m\n";
}

int RunCommand(const robot::RunOptions& options) {
  // From the start: a signal during the start-up (the floor calibration takes a second) ends the
  // run before its first cycle, with the summary.
  StopOnSignal stop;
  const std::unique_ptr<robot::Replay> replay = OpenRunReplay(options);
  engine::RobotConfig config =
      replay ? replay->config
             : robot::LoadCommandConfig(options.config_path, options.preset, options.overrides);
  const bool on_ros2 = config.ros2.enabled && !replay;
  if (on_ros2 && !options.print_config) CheckRos2Run(options);
  if (options.print_config) {
    std::cout << "# effective configuration (" << config.source << ")\n"
              << robot::RobotConfigYaml(config);
    return 0;
  }
  if (!options.record_dir.empty()) robot::CheckMemoryLimit(config, options.record_backlog);
  const std::vector<std::string> unsafe = config.engine.DisabledFailSafes();
  for (const std::string& line : unsafe)
    std::cerr << "tofguard: warning: fail-safe off: " << line << "\n";
  if (const hw::TriggerChain chain(config.trigger, config.rate_hz,
                                   engine::IntegrationTimes(config));
      config.trigger.mode == hw::TriggerMode::kChained &&
      config.rate_hz > chain.MaxInterferenceFreeRate()) {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "tofguard: warning: %zu chained cameras overlap at rate_hz %g (interference-free "
                  "up to %.1f Hz); with engine.reject_overlap their frames are refused\n",
                  config.cameras.size(), config.rate_hz, chain.MaxInterferenceFreeRate());
    std::cerr << line;
  }
  // The sensors: a recording, ROS 2 topics (whose CameraInfo and scan geometry complete the
  // config), or the simulator.
  Ros2RunPtr ros2 = on_ros2 ? StartRos2(&config) : nullptr;
  const bool simulated = !replay && !ros2;
  std::shared_ptr<const hw::Scene> scene =
      simulated ? robot::LoadScene(options.scene_path) : nullptr;
  robot::SimulatedRobot robot =
      simulated ? robot::MakeSimulatedRobot(config, scene) : robot::SimulatedRobot();
  const engine::Sensors sensors =
      replay ? replay->sensors() : (ros2 ? Ros2Sensors(*ros2) : robot.sensors());
  // --scan-csv -: the CSV is standard output, so the summary goes to standard error.
  std::ostream& report = options.scan_csv_path == "-" ? std::cerr : std::cout;
  std::unique_ptr<robot::ScanCsvSink> csv;
  if (!options.scan_csv_path.empty()) {
    csv = std::make_unique<robot::ScanCsvSink>(options.scan_csv_path, config.laser);
  }
  std::ofstream json_out;
  if (!options.json_path.empty()) {
    json_out.open(options.json_path);
    if (!json_out) throw ConfigError(options.json_path + ": cannot open for writing");
  }

  std::string floor_note = config.floor_calibration.file;
  const std::optional<engine::FloorModels> floor_models =
      replay ? replay->floor_models
             : (scene ? robot::PrepareFloorModels(config, *scene, &floor_note)
                      : FileFloorModels(config));
  // The floor-model features the options ask for; one the models cannot serve is off, said now.
  std::vector<RunSummary::FloorFeature> features;
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    const nodes::FloorModel* model = floor_models ? &(*floor_models)[i] : nullptr;
    for (const engine::FloorModelFeature& f :
         engine::FloorModelFeatures(config.processing, config.processing.floor_method[i], model)) {
      features.push_back({config.cameras[i].name, f});
      if (!f.available) {
        std::cerr << "tofguard: warning: camera " << config.cameras[i].name << ": " << f.option
                  << " is off: it needs " << f.needs << "\n";
      }
    }
  }
  // Real sensors run in real time: their frames arrive on the wall clock.
  const bool realtime = options.realtime || ros2 != nullptr;
  engine::Engine engine(config, sensors, engine::RunSettings{options.threads, realtime},
                        floor_models ? &*floor_models : nullptr);
  robot::ScoreSink score;
  engine.AddSink(&score);
  if (csv) engine.AddSink(csv.get());
  const std::unique_ptr<robot::RecordingWriter> recorder = StartRunRecording(
      options, config, floor_models ? &*floor_models : nullptr, sensors.truth != nullptr);
  if (recorder) engine.AddSink(recorder.get());
  std::unique_ptr<engine::ScanSink> ros2_sink =
      ros2 ? MakeRos2Sink(*ros2, config, engine) : nullptr;
  if (ros2_sink) engine.AddSink(ros2_sink.get());
  const MonitorStreamPtr monitor_stream = StartMonitorStream(config, &engine);
  if (monitor_stream) {
    std::cerr << "tofguard: monitor stream on DDS domain " << config.ros2.domain_id << " at "
              << config.ros2.monitor_rate_hz << " Hz: tofguard monitor --connect --domain "
              << config.ros2.domain_id
              << (config.ros2.robot_name.empty() ? "" : " --robot " + config.ros2.robot_name)
              << "\n";
  }
  RunSummary summary;
  summary.config_source = config.source;
  summary.preset = config.preset;
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    summary.floor_methods.push_back(config.cameras[i].name + ":" +
                                    nodes::FloorMethodName(config.processing.floor_method[i]));
  }
  summary.floor_model = floor_note;
  summary.floor_features = features;
  summary.scene_name =
      replay ? "replay of " + replay->dir
             : (scene ? scene->name() : "ROS 2 domain " + std::to_string(config.ros2.domain_id));
  summary.threads = engine.threads();
  summary.realtime = realtime;
  // A real-time run takes its time: what runs is said at the start, not only in the summary.
  if (realtime) {
    report << RunHeader(summary) << std::flush;
    summary.header_printed = true;
  }
  RecordReplayReport record_replay;
  RunCost cost;
  record_replay.replay = replay.get();
  record_replay.recorder = recorder.get();
  {
    // Declared after the engine, so it lets go of it first.
    struct Detach {
      StopOnSignal& stop;
      ~Detach() { stop.Attach(nullptr); }
    } detach{stop};
    stop.Attach(&engine);
    const uint64_t cycles = RunCycles(options, replay.get());
    std::vector<std::string> sources;
    for (const CameraConfig& c : config.cameras) sources.push_back(c.name);
    sources.push_back(config.laser.name);
    StatusLine status(engine, sources, cycles, options.status_line && isatty(STDERR_FILENO));
    const uint64_t allocations_before = AllocationCount();
    const double cpu_before = ProcessCpuSeconds();
    engine.Run(cycles);
    cost.cpu_s = ProcessCpuSeconds() - cpu_before;
    cost.allocations = AllocationCount() - allocations_before;
    record_replay.stop_signal = stop.signal();
  }
  // A scan CSV that failed to write (a full disk) is reported after the summary, which the run
  // still owes: its cycles ran.
  std::string csv_error;
  if (csv) {
    try {
      csv->Close();
    } catch (const ConfigError& e) {
      csv_error = e.what();
    }
  }
  if (recorder) record_replay.recording = recorder->Close();

  summary.stats = engine.Stats();
  summary.detection = score.score();
  PrintSummary(summary, report);
  PrintRecordReplay(record_replay, report);
  PrintRunCost(cost, summary.stats.cycles, report);
  if (ros2) PrintRos2Sources(*ros2, report);
  if (json_out.is_open()) {
    nlohmann::json json = SummaryJson(summary);
    json["fail_safes_off"] = unsafe;
    if (csv) json["scan_csv_error"] = csv_error;
    AddRecordReplayJson(record_replay, &json);
    if (ros2) json["ros2_sources"] = Ros2SourcesJson(*ros2);
    const double cycles = std::max<double>(1.0, static_cast<double>(summary.stats.cycles));
    json["cpu_ms_per_cycle"] = cost.cpu_s * 1e3 / cycles;
    if (AllocationCountingAvailable()) json["allocations_per_cycle"] = cost.allocations / cycles;
    json_out << json.dump(2) << "\n";
    if (!json_out) throw ConfigError(options.json_path + ": write failed");
  }
  if (!csv_error.empty()) report << "  SCAN CSV INCOMPLETE: " << csv_error << "\n";
  // The run itself completed; a scan CSV or a recording that failed to write is incomplete.
  if (!csv_error.empty()) return 1;
  return record_replay.recording && !record_replay.recording->error.empty() ? 1 : 0;
}

int CalibrateFloorCommand(const CalibrateFloorOptions& options) {
  if (options.out_path.empty()) throw ConfigError("calibrate-floor: --out FILE is required");
  // A replay's robot is the recorded one (below), so the command's config is read only without.
  engine::RobotConfig config =
      options.replay_dir.empty()
          ? robot::LoadCommandConfig(options.config_path, options.preset, options.overrides)
          : engine::RobotConfig();
  robot::FloorCalibrationReport report;
  engine::FloorModels models;
  std::string source_name;
  Progress progress("calibrate-floor", "frames");
  if (!options.replay_dir.empty()) {
    if (!options.scene_path.empty() || options.with_objects) {
      throw ConfigError(
          "calibrate-floor --replay calibrates on the recording's frames; --scene "
          "and --with-objects do not apply");
    }
    // The recording's frames from --first on, through its recorded robot (--config / --preset
    // give the processing, as on any replay).
    const std::unique_ptr<robot::Replay> replay = robot::OpenReplay(
        options.replay_dir, options.overrides, {options.config_path, options.preset});
    config = replay->config;
    const int frames = options.frames > 0 ? options.frames : config.floor_calibration.frames;
    uint64_t first = 0;
    if (options.first_seq_given) {
      while (first < replay->cycles() && replay->index->seq(first) != options.first_seq) ++first;
      if (first == replay->cycles()) {
        throw ConfigError("--first " + std::to_string(options.first_seq) + ": " +
                          options.replay_dir + " has no whole cycle with that seq");
      }
    }
    if (first + frames > replay->cycles()) {
      throw ConfigError(options.replay_dir + ": " + std::to_string(replay->cycles() - first) +
                        " whole cycles from seq " + std::to_string(replay->index->seq(first)) +
                        ", fewer than the " + std::to_string(frames) + " frames to average");
    }
    std::vector<hw::TofCamera*> cameras;
    for (const auto& camera : replay->cameras) cameras.push_back(camera.get());
    models = robot::CalibrateFloor(config, cameras, frames, &report, first, nullptr,
                                   [&](int done, int total) { progress.Update(done, total); });
    source_name = "recording " + options.replay_dir + ", seq " +
                  std::to_string(replay->index->seq(first)) + ".." +
                  std::to_string(replay->index->seq(first + frames - 1));
  } else {
    // The scene's free floor (its floor without objects or drops), as a run calibrates before
    // it starts, unless asked for the scene as it is.
    std::shared_ptr<const hw::Scene> scene = robot::LoadScene(options.scene_path);
    if (!options.with_objects) {
      scene = std::make_shared<const hw::Scene>(robot::FreeFloorOf(*scene));
    }
    models = robot::CalibrateOnFloor(config, scene, options.frames, &report,
                                     [&](int done, int total) { progress.Update(done, total); });
    source_name = scene->name();
  }
  progress.Finish();
  // Free and flat floor in view? The same rule as the monitor's wizard.
  bool pass = true;
  std::ostringstream judged;
  for (size_t i = 0; i < models.size(); ++i) {
    robot::CameraCalibrationResult r;
    robot::JudgeFloorModel(models[i], config.cameras[i], robot::FloorVerdictLimits{}, &r);
    char line[256];
    std::snprintf(line, sizeof line,
                  "  %s: floor plane residual RMS %.1f mm, valid pixels %.1f %%, pitch %+.1f deg, "
                  "roll %+.1f deg, height %+.1f cm: %s\n",
                  config.cameras[i].name.c_str(), 1e3 * r.residual_rms_m, 100.0 * r.valid_share,
                  r.pitch_deg, r.roll_deg, 1e2 * r.height_m, r.verdict.c_str());
    judged << line;
    pass = pass && r.pass;
  }
  if (!pass && !options.accept_anyway) {
    std::cout << "tofguard calibrate-floor: " << source_name << " (" << config.source
              << "): REFUSED, the floor in view is not free and flat; nothing written to "
              << options.out_path << " (--accept-anyway writes it)\n"
              << robot::FormatFloorCalibrationReport(report) << judged.str();
    return 1;
  }
  robot::SaveFloorModels(models, options.out_path,
                         "made by tofguard calibrate-floor from " + config.source + " on " +
                             source_name + ", " + std::to_string(models[0].frames) + " frames");
  std::cout << "tofguard calibrate-floor: " << source_name << " (" << config.source << ") -> "
            << options.out_path << (pass ? "" : " (failed the floor check, accepted anyway)")
            << "\n"
            << robot::FormatFloorCalibrationReport(report) << judged.str();
  return 0;
}

}  // namespace tofguard::app
