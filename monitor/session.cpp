#include "monitor/session.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "robot/config_file.h"
#include "robot/simulated_robot.h"

namespace tofguard::monitor {

namespace {

// The scenes offered in the monitor: the *.yaml files beside the run's scene (config/scenes for
// the embedded default, if the working directory has it), sorted, with the run's own first.
std::vector<std::string> SceneChoices(const std::string& scene_path) {
  std::vector<std::string> scenes;
  const std::filesystem::path dir = scene_path.empty()
                                        ? std::filesystem::path("config/scenes")
                                        : std::filesystem::path(scene_path).parent_path();
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".yaml" && entry.path() != scene_path) {
      scenes.push_back(entry.path().string());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  scenes.insert(scenes.begin(), scene_path);
  return scenes;
}

}  // namespace

namespace {

std::unique_ptr<robot::Replay> OpenSessionReplay(const robot::RunOptions& options) {
  if (options.replay_dir.empty()) return nullptr;
  if (!options.scene_path.empty()) {
    throw ConfigError("--replay shows the recording's frames; --scene does not apply");
  }
  return robot::OpenReplay(options.replay_dir, options.overrides,
                           {options.config_path, options.preset});
}

}  // namespace

Session::Session(const robot::RunOptions& options)
    : options_(options),
      replay_(OpenSessionReplay(options)),
      config_(replay_ ? replay_->config
                      : robot::LoadCommandConfig(options.config_path, options.preset,
                                                 options.overrides)),
      view_(MakeRobotView(config_)),
      scenes_(SceneChoices(options.scene_path)) {
  Build(options.scene_path, nullptr);
}

Session::Session(const robot::DriveOptions& drive, const robot::RunOptions& options)
    : options_(options) {
  if (drive.laser_only) {
    throw ConfigError("a laser-only drive has no cameras for the monitor to show");
  }
  robot::DriveOptions d = drive;
  d.threads = options.threads;
  sink_ = std::make_unique<robot::LatestSnapshotSink>(0);
  drive_ = std::make_unique<robot::DriveSession>(d);
  drive_->engine()->AddSink(sink_.get());
  config_ = drive_->config();
  view_ = MakeRobotView(config_);
  step_names_ = drive_->engine()->StepNames();
  scene_path_ = drive.course_path;
  auto map = std::make_shared<CourseMap>();
  const hw::Course& course = drive_->course();
  // The planner's path is not known yet: room for where it may swerve.
  map->area = robot::CourseAreaOf(course, {}, 1.2, 1200.0);
  map->image = robot::DrawCourse(*course.scene, drive_->drive_config().contact, map->area);
  map->waypoints = course.waypoints;
  map->footprint = config_.footprint;
  map->time_limit_s = course.time_limit_s;
  course_map_ = std::move(map);
}

Session::~Session() {
  drive_.reset();  // its engine, before the sink it delivers to
  engine_.reset();
}

CycleRunner RunsOf(engine::Engine* engine) {
  return [engine](uint64_t count) {
    engine->Run(count);
    return count;
  };
}

CycleRunner Session::Cycles() {
  if (!drive_) return RunsOf(engine_.get());
  // In real time one cycle per period of the wall clock; after a pause the clock starts anew.
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config_.rate_hz));
  return [drive = drive_.get(), realtime = options_.realtime, period,
          next = Clock::time_point{}](uint64_t count) mutable {
    for (uint64_t k = 0; k < count; ++k) {
      if (realtime) {
        const auto now = Clock::now();
        if (next < now - period) next = now;
        std::this_thread::sleep_until(next);
        next += period;
      }
      if (!drive->Step()) return k;
    }
    return count;
  };
}

void Session::Build(const std::string& scene_path, const engine::ProcessingOptions* options) {
  if (replay_) {
    // The recorded frames and floor models: a replay has no scene to switch.
    BuildReplay(0, options, replay_->floor_models ? &*replay_->floor_models : nullptr);
    return;
  }
  // Everything new first, so that a scene that fails to load leaves the session as it was.
  robot::SimulatedRobot robot = robot::MakeSimulatedRobot(config_, robot::LoadScene(scene_path));
  // Floor models as `run` prepares them (loaded from the configured file, else calibrated on the
  // scene's free floor), for every camera whatever their floor test, so that the operator can
  // switch a camera to "calibrated" (or apply a preset that uses it) while running.
  engine::RobotConfig calibrated = config_;
  calibrated.processing.floor_method.assign(config_.cameras.size(),
                                            nodes::FloorMethod::kCalibrated);
  std::string floor_note;
  const std::optional<engine::FloorModels> floor_models =
      robot::PrepareFloorModels(calibrated, *robot.scene, &floor_note);
  // Its snapshots go on numbering after the last sink's, so that the viewer sees them as new.
  auto sink = std::make_unique<robot::LatestSnapshotSink>(sink_ ? sink_->Latest().seq : 0);
  auto engine = std::make_unique<engine::Engine>(
      config_, robot.sensors(), engine::RunSettings{options_.threads, options_.realtime},
      floor_models ? &*floor_models : nullptr);
  engine->AddSink(sink.get());
  if (options != nullptr) engine->SetProcessingOptions(*options);
  engine_.reset();  // before the sensors and the sink it uses
  robot_ = std::move(robot);
  sink_ = std::move(sink);
  engine_ = std::move(engine);
  step_names_ = engine_->StepNames();
  scene_path_ = scene_path;
}

void Session::BuildReplay(uint64_t first_cycle, const engine::ProcessingOptions* options,
                          const engine::FloorModels* floor_models) {
  // The replay's sensors are the old engine's: it goes first.
  const uint64_t last_seq = sink_ ? sink_->Latest().seq : 0;
  engine_.reset();
  sink_ = std::make_unique<robot::LatestSnapshotSink>(last_seq);
  engine::RunSettings settings{options_.threads, options_.realtime};
  settings.first_cycle = first_cycle;
  engine_ = std::make_unique<engine::Engine>(config_, replay_->sensors(), settings, floor_models);
  engine_->AddSink(sink_.get());
  if (options != nullptr) engine_->SetProcessingOptions(*options);
  step_names_ = engine_->StepNames();
  scene_path_ = "replay of " + replay_->dir;
  first_cycle_ = first_cycle;
}

void Session::CheckSeek(uint64_t cycle) const {
  if (!replay_) throw ConfigError("only a replay can seek; this is a simulated scene");
  if (cycle >= replay_->cycles()) {
    throw ConfigError("seek: cycle " + std::to_string(cycle) + " is past the recording's " +
                      std::to_string(replay_->cycles()) + " cycles");
  }
}

void Session::Seek(uint64_t cycle) {
  CheckSeek(cycle);
  const engine::ProcessingOptions options = engine_->processing_options();
  // The models in use (a wizard commit among them) stay; the recording's if a camera has none.
  const std::optional<engine::FloorModels> models = engine_->floor_models();
  const engine::FloorModels* recorded = replay_->floor_models ? &*replay_->floor_models : nullptr;
  BuildReplay(cycle, &options, models ? &*models : recorded);
}

uint64_t Session::cycles_left() const { return replay_ ? replay_->cycles() - first_cycle_ : 0; }

void Session::SwitchScene(const std::string& scene_path) {
  if (replay_) throw ConfigError("a replay shows its recording; it has no scene to switch");
  if (drive_) throw ConfigError("a drive runs on its course; it has no scene to switch");
  const engine::ProcessingOptions options = engine_->processing_options();
  Build(scene_path, &options);
}

DashboardInput Session::Input(const robot::CycleSnapshot& snapshot) const {
  DashboardInput in;
  in.snapshot = &snapshot;
  in.config = &config_;
  in.robot = &view_;
  in.latency = sink_->latency();
  const engine::Engine& engine = drive_ ? *drive_->engine() : *engine_;
  in.engine_dropped = engine.live().dropped.load();
  in.now_wall_ns = SteadyNowNs();
  in.engine_options = engine.processing_options();
  in.step_names = step_names_;
  in.scenes = scenes_;
  in.scene = scene_path_;
  in.replay = replay_ ? replay_->index.get() : nullptr;
  if (drive_) {
    in.drive = std::make_shared<const robot::DriveResult>(drive_->Progress());
    in.course_map = course_map_;
  }
  return in;
}

EngineRunner::EngineRunner(CycleRunner run, uint64_t max_cycles, uint64_t chunk, bool start_paused)
    : run_(std::move(run)),
      max_cycles_(max_cycles),
      chunk_(std::max<uint64_t>(1, chunk)),
      paused_(start_paused),
      thread_([this] { Loop(); }) {}

EngineRunner::~EngineRunner() { Stop(); }

void EngineRunner::Restart(CycleRunner run) { Restart(std::move(run), max_cycles_); }

void EngineRunner::Restart(CycleRunner run, uint64_t max_cycles) {
  Stop();
  std::lock_guard<std::mutex> lock(mutex_);
  run_ = std::move(run);
  max_cycles_ = max_cycles;
  stop_ = false;
  steps_ = 0;
  finished_.store(false);
  cycles_run_.store(0);
  thread_ = std::thread([this] { Loop(); });
}

void EngineRunner::SetPaused(bool paused) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    paused_ = paused;
    steps_ = 0;
  }
  wake_.notify_one();
}

bool EngineRunner::paused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return paused_;
}

void EngineRunner::Step() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (paused_) ++steps_;
  }
  wake_.notify_one();
}

void EngineRunner::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void EngineRunner::Loop() {
  while (true) {
    uint64_t count = chunk_;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !paused_ || steps_ > 0; });
      if (stop_) return;
      if (paused_) {
        --steps_;
        count = 1;
      }
    }
    const uint64_t done = cycles_run_.load();
    if (max_cycles_ > 0) count = std::min(count, max_cycles_ - done);
    const uint64_t ran = run_(count);
    cycles_run_.store(done + ran);
    if (ran < count || (max_cycles_ > 0 && done + ran >= max_cycles_)) {
      finished_.store(true);
      return;
    }
  }
}

void CarryOut(const DashboardActions& actions, Session* session, EngineRunner* runner,
              ControlsState* controls) {
  auto tell = [controls](const std::string& message, bool error) {
    controls->message = message;
    controls->message_is_error = error;
  };
  if (actions.toggle_pause) runner->SetPaused(!runner->paused());
  if (actions.step) runner->Step();
  if (actions.apply) {
    const std::string problem = session->engine().SetProcessingOptions(*actions.apply);
    if (problem.empty()) {
      tell("applied: in force from the next cycle", false);
    } else {
      tell("not applied: " + problem, true);
    }
  }
  if (actions.save_options) {
    engine::RobotConfig config = session->config();
    config.processing = controls->edit;
    std::ofstream out(controls->options_path);
    out << "# tofguard robot config saved by the monitor\n" << robot::RobotConfigYaml(config);
    out.close();
    if (out) {
      tell("saved to " + controls->options_path, false);
    } else {
      tell(controls->options_path + ": cannot write", true);
    }
  }
  if (actions.scene) {
    runner->Stop();
    try {
      session->SwitchScene(*actions.scene);
      tell("scene " +
               (actions.scene->empty() ? std::string("default (embedded)") : *actions.scene) +
               ": sensors and engine restarted, options kept",
           false);
    } catch (const ConfigError& e) {
      tell(e.what(), true);
    }
    runner->Restart(session->Cycles());
  }
  if (actions.seek) {
    try {
      session->CheckSeek(*actions.seek);  // a refused seek leaves the runner alone
      runner->Stop();
      session->Seek(*actions.seek);
      runner->Restart(session->Cycles(), session->cycles_left());
      if (runner->paused()) runner->Step();  // show the cycle sought
      tell("cycle " + std::to_string(*actions.seek) + " (seq " +
               std::to_string(session->replay()->index->seq(*actions.seek)) +
               "): the engine goes on from here, its filters restarted",
           false);
    } catch (const ConfigError& e) {
      tell(e.what(), true);
    }
  }
  if (actions.commit_floor && controls->wizard) {
    const std::string problem =
        controls->wizard->Commit(&session->engine(), controls->floor_model_path);
    if (problem.empty()) {
      tell("floor models in use from the next cycle, saved to " + controls->floor_model_path,
           false);
    } else {
      tell("floor models: " + problem, true);
    }
  }
  if (actions.load_options) {
    try {
      controls->edit = robot::LoadRobotConfig(controls->options_path).processing;
      tell("loaded from " + controls->options_path + "; Apply to use", false);
    } catch (const ConfigError& e) {
      tell(e.what(), true);
    }
  }
}

}  // namespace tofguard::monitor
