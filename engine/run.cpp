#include "engine/run.h"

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

#include "core/yaml_reader.h"
#include "engine/floor_calibration_job.h"
#include "engine/floor_model_file.h"
#include "engine/periodic.h"
#include "engine/recording_run.h"
#include "engine/scan_csv_sink.h"
#include "engine/stop_signal.h"
#include "hw/ground_truth.h"
#include "hw/sim_camera.h"
#include "hw/sim_laser.h"

namespace tofguard::engine {

Sensors SimulatedRobot::sensors() const {
  Sensors s;
  for (int i = 0; i < kCameraCount; ++i) s.cameras[i] = cameras[i].get();
  s.laser = laser.get();
  s.truth = truth.get();
  return s;
}

std::shared_ptr<const hw::Scene> LoadScene(const std::string& scene_path) {
  if (scene_path.empty()) {
    return std::make_shared<const hw::Scene>(
        hw::ParseScene(DefaultSceneYaml(), "<embedded default scene>"));
  }
  return std::make_shared<const hw::Scene>(hw::LoadSceneFile(scene_path));
}

SimulatedRobot MakeSimulatedRobot(const RobotConfig& config,
                                  std::shared_ptr<const hw::Scene> scene) {
  if (const std::string problem = config.simulation.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": simulation: " + problem);
  }
  SimulatedRobot robot;
  robot.scene = scene;
  for (int i = 0; i < kCameraCount; ++i) {
    robot.cameras[i] =
        std::make_unique<hw::SimTofCamera>(config.cameras[i], scene, config.simulation);
  }
  robot.laser = std::make_unique<hw::SimLaser>(config.laser, scene);
  robot.truth = std::make_unique<hw::SceneTruth>(
      scene, std::vector<CameraConfig>(config.cameras.begin(), config.cameras.end()), config.laser);
  return robot;
}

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

// One live line on a terminal, refreshed twice a second until stopped.
class StatusLine {
 public:
  StatusLine(const Engine& engine, bool enabled) : engine_(engine) {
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
    const LiveStatus& live = engine_.live();
    const uint64_t cycles = live.cycles.load();
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    const double rate = dt > 0 ? (cycles - last_cycles_) / dt : 0.0;
    last_cycles_ = cycles;
    last_ = now;
    const float nearest = live.nearest_m.load();
    char nearest_text[32] = "none";
    if (std::isfinite(nearest))
      std::snprintf(nearest_text, sizeof(nearest_text), "%.2f m", nearest);
    std::fprintf(stderr,
                 "\r\033[Kcycle %llu  %.1f Hz  latency %.1f ms  nearest %s  max speed %.2f m/s  "
                 "dropped %llu",
                 static_cast<unsigned long long>(cycles), rate, live.last_latency_ns.load() * 1e-6,
                 nearest_text, live.max_speed_mps.load(),
                 static_cast<unsigned long long>(live.dropped.load()));
    std::fflush(stderr);
  }

  const Engine& engine_;
  uint64_t last_cycles_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::optional<Periodic> ticker_;  // last: ticks only once the members above exist
};

}  // namespace

nlohmann::json SummaryJson(const RunSummary& s) {
  nlohmann::json input_faults = nlohmann::json::object();
  for (int k = 1; k < nodes::kInputFaultCount; ++k) {
    input_faults[nodes::InputFaultName(static_cast<nodes::InputFault>(k))] =
        s.stats.input_faults[k];
  }
  nlohmann::json nodes = nlohmann::json::array();
  for (const NodeTiming& n : s.stats.nodes) {
    nlohmann::json j = TimingJson(n.timing, 1e6);
    j["name"] = n.name;
    nodes.push_back(j);
  }
  const DetectionScore& d = s.detection;
  return {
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
  const RunStats& st = s.stats;
  out << std::fixed;
  out << "tofguard run: " << s.scene_name << " (" << s.config_source
      << (s.preset.empty() ? "" : ", preset " + s.preset) << "), " << s.threads << " thread(s), "
      << (s.realtime ? "real-time" : "fast") << "\n";
  out << "  floor test";
  for (const std::string& m : s.floor_methods) out << " " << m;
  if (!s.floor_model.empty()) out << "  (floor model: " << s.floor_model << ")";
  if (s.stats.floor_fallbacks[0] + s.stats.floor_fallbacks[1] > 0) {
    out << "  RANSAC plane refused, simple distance used: " << s.stats.floor_fallbacks[0] << " / "
        << s.stats.floor_fallbacks[1] << " frames";
  }
  out << "\n";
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
      << " ms = cycle period + worst recent latency p99: eq. 4.1 " << std::setprecision(3)
      << st.reaction_speed_mps << " m/s with every source in\n"
      << std::setprecision(2);
  out << "  engine latency          p50 " << Ms(st.engine_latency.p50_s) << " ms  p99 "
      << Ms(st.engine_latency.p99_s) << " ms\n";
  out << "  node times (us)            count      mean       p50       p99       max\n";
  for (const NodeTiming& n : st.nodes) {
    out << "    " << std::left << std::setw(22) << n.name << std::right << std::setw(9)
        << n.timing.count << std::setprecision(1) << std::setw(10) << Us(n.timing.mean_s)
        << std::setw(10) << Us(n.timing.p50_s) << std::setw(10) << Us(n.timing.p99_s)
        << std::setw(10) << Us(n.timing.max_s) << "\n";
  }
  const DetectionScore& d = s.detection;
  out << "  detection vs ground truth over " << d.scans << " scans: hazard beams " << d.hazard_beams
      << "  hit " << d.hit << "  missed " << d.missed << "  false obstacle " << d.false_obstacle
      << "  free beams " << d.free_beams << "  mean error " << std::setprecision(3)
      << d.mean_error_m() << " m\n";
}

RobotConfig LoadCommandConfig(const std::string& config_path, const std::string& preset,
                              const std::vector<std::string>& overrides) {
  std::vector<std::string> settings;
  if (!preset.empty()) settings.push_back("preset=" + preset);
  settings.insert(settings.end(), overrides.begin(), overrides.end());
  return LoadRobotConfig(config_path, settings);
}

namespace {

hw::Scene FreeFloorOf(const hw::Scene& scene) {
  hw::SceneSpec spec;
  spec.name = "free floor of " + scene.name();
  spec.floor = scene.spec().floor;
  if (spec.floor.calibration_reflectivity >= 0.0) {
    // Calibrated on another covering than the one the run drives on (thesis Table 4.7).
    std::ostringstream covering;
    covering << ", another covering (reflectivity " << spec.floor.calibration_reflectivity << ")";
    spec.name += covering.str();
    spec.floor.reflectivity = spec.floor.calibration_reflectivity;
  }
  spec.floor.calibration_reflectivity = -1.0;
  return hw::Scene(spec);
}

// The same free floor under the calibration's darker card (floor_calibration.card_reflectivity).
hw::Scene CardOf(const hw::Scene& free_floor, double card_reflectivity) {
  hw::SceneSpec spec = free_floor.spec();
  std::ostringstream name;
  name << free_floor.name() << " under a card (reflectivity " << card_reflectivity << ")";
  spec.name = name.str();
  spec.floor.reflectivity = card_reflectivity;
  return hw::Scene(spec);
}

}  // namespace

FloorModels CalibrateOnFloor(const RobotConfig& config,
                             const std::shared_ptr<const hw::Scene>& free_floor, int frames,
                             FloorCalibrationReport* report) {
  SimulatedRobot robot = MakeSimulatedRobot(config, free_floor);
  if (config.floor_calibration.card_reflectivity <= 0.0) {
    return CalibrateFloor(config, {robot.cameras[0].get(), robot.cameras[1].get()}, frames, report);
  }
  SimulatedRobot card =
      MakeSimulatedRobot(config, std::make_shared<const hw::Scene>(CardOf(
                                     *free_floor, config.floor_calibration.card_reflectivity)));
  const std::array<hw::TofCamera*, kCameraCount> card_cameras = {card.cameras[0].get(),
                                                                 card.cameras[1].get()};
  return CalibrateFloor(config, {robot.cameras[0].get(), robot.cameras[1].get()}, frames, report,
                        1ull << 40, &card_cameras);
}

std::optional<FloorModels> PrepareFloorModels(const RobotConfig& config, const hw::Scene& scene,
                                              std::string* note) {
  if (!config.floor_calibration.file.empty()) {
    *note = config.floor_calibration.file;
    return LoadFloorModels(config.floor_calibration.file, config);
  }
  bool needed = false;
  for (nodes::FloorMethod m : config.processing.floor_method) {
    needed = needed || nodes::NeedsFloorModel(m);
  }
  if (!needed) {
    note->clear();
    return std::nullopt;
  }
  const auto free_floor = std::make_shared<const hw::Scene>(FreeFloorOf(scene));
  FloorCalibrationReport report;
  FloorModels models = CalibrateOnFloor(config, free_floor, 0, &report);
  *note = "calibrated on the " + free_floor->name() + ", " +
          std::to_string(config.floor_calibration.frames) + " frames";
  return models;
}

int RunCommand(const RunOptions& options) {
  // From the start: a signal during the start-up (the floor calibration takes a second) ends the
  // run before its first cycle, with the summary.
  StopOnSignal stop;
  const std::unique_ptr<Replay> replay = OpenRunReplay(options);
  const RobotConfig config =
      replay ? replay->config
             : LoadCommandConfig(options.config_path, options.preset, options.overrides);
  if (options.print_config) {
    std::cout << "# effective configuration (" << config.source << ")\n" << RobotConfigYaml(config);
    return 0;
  }
  if (!options.record_dir.empty()) CheckMemoryLimit(config, options.record_backlog);
  const std::vector<std::string> unsafe = config.engine.DisabledFailSafes();
  for (const std::string& line : unsafe)
    std::cerr << "tofguard: warning: fail-safe off: " << line << "\n";
  std::shared_ptr<const hw::Scene> scene = replay ? nullptr : LoadScene(options.scene_path);
  SimulatedRobot robot = replay ? SimulatedRobot() : MakeSimulatedRobot(config, scene);
  const Sensors sensors = replay ? replay->sensors() : robot.sensors();
  std::unique_ptr<ScanCsvSink> csv;
  if (!options.scan_csv_path.empty()) {
    csv = std::make_unique<ScanCsvSink>(options.scan_csv_path, config.laser);
  }
  std::ofstream json_out;
  if (!options.json_path.empty()) {
    json_out.open(options.json_path);
    if (!json_out) throw ConfigError(options.json_path + ": cannot open for writing");
  }

  std::string floor_note = config.floor_calibration.file;
  const std::optional<FloorModels> floor_models =
      replay ? replay->floor_models : PrepareFloorModels(config, *scene, &floor_note);
  Engine engine(config, sensors, RunSettings{options.threads, options.realtime},
                floor_models ? &*floor_models : nullptr);
  ScoreSink score;
  engine.AddSink(&score);
  if (csv) engine.AddSink(csv.get());
  const std::unique_ptr<RecordingWriter> recorder = StartRunRecording(
      options, config, floor_models ? &*floor_models : nullptr, sensors.truth != nullptr);
  if (recorder) engine.AddSink(recorder.get());
  RecordReplayReport record_replay;
  record_replay.replay = replay.get();
  record_replay.recorder = recorder.get();
  {
    // Declared after the engine, so it lets go of it first.
    struct Detach {
      StopOnSignal& stop;
      ~Detach() { stop.Attach(nullptr); }
    } detach{stop};
    stop.Attach(&engine);
    StatusLine status(engine, options.status_line && isatty(STDERR_FILENO));
    engine.Run(RunCycles(options, replay.get()));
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

  RunSummary summary;
  summary.config_source = config.source;
  summary.preset = config.preset;
  for (int i = 0; i < kCameraCount; ++i) {
    summary.floor_methods[i] =
        config.cameras[i].name + ":" + nodes::FloorMethodName(config.processing.floor_method[i]);
  }
  summary.floor_model = floor_note;
  summary.scene_name = replay ? "replay of " + replay->dir : scene->name();
  summary.threads = engine.threads();
  summary.realtime = options.realtime;
  summary.stats = engine.Stats();
  summary.detection = score.score();
  PrintSummary(summary, std::cout);
  PrintRecordReplay(record_replay, std::cout);
  if (json_out.is_open()) {
    nlohmann::json json = SummaryJson(summary);
    json["fail_safes_off"] = unsafe;
    if (csv) json["scan_csv_error"] = csv_error;
    AddRecordReplayJson(record_replay, &json);
    json_out << json.dump(2) << "\n";
    if (!json_out) throw ConfigError(options.json_path + ": write failed");
  }
  if (!csv_error.empty()) std::cout << "  SCAN CSV INCOMPLETE: " << csv_error << "\n";
  // The run itself completed; a scan CSV or a recording that failed to write is incomplete.
  if (!csv_error.empty()) return 1;
  return record_replay.recording && !record_replay.recording->error.empty() ? 1 : 0;
}

int CalibrateFloorCommand(const CalibrateFloorOptions& options) {
  if (options.out_path.empty()) throw ConfigError("calibrate-floor: --out FILE is required");
  const RobotConfig config =
      LoadCommandConfig(options.config_path, options.preset, options.overrides);
  std::shared_ptr<const hw::Scene> scene;
  if (options.scene_path.empty()) {
    scene = std::make_shared<const hw::Scene>(FreeFloorOf(*LoadScene("")));
  } else {
    scene = LoadScene(options.scene_path);
  }
  FloorCalibrationReport report;
  const FloorModels models = CalibrateOnFloor(config, scene, options.frames, &report);
  SaveFloorModels(models, options.out_path,
                  "made by tofguard calibrate-floor from " + config.source + " on scene " +
                      scene->name() + ", " + std::to_string(models[0].frames) + " frames");
  std::cout << "tofguard calibrate-floor: " << scene->name() << " (" << config.source << ") -> "
            << options.out_path << "\n"
            << FormatFloorCalibrationReport(report);
  return 0;
}

}  // namespace tofguard::engine
