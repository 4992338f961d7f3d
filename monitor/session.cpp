#include "monitor/session.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "robot/config_file.h"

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

void Session::Build(const std::string& scene_path, const engine::ProcessingOptions* options) {
  if (replay_) {
    // The recorded frames and floor models, once: a replay has no scene to switch.
    sink_ = std::make_unique<robot::LatestSnapshotSink>(0);
    const std::optional<engine::FloorModels>& models = replay_->floor_models;
    engine_ = std::make_unique<engine::Engine>(
        config_, replay_->sensors(), engine::RunSettings{options_.threads, options_.realtime},
        models ? &*models : nullptr);
    engine_->AddSink(sink_.get());
    step_names_ = engine_->StepNames();
    scene_path_ = "replay of " + replay_->dir;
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

void Session::SwitchScene(const std::string& scene_path) {
  if (replay_) throw ConfigError("a replay shows its recording; it has no scene to switch");
  const engine::ProcessingOptions options = engine_->processing_options();
  Build(scene_path, &options);
}

DashboardInput Session::Input(const robot::CycleSnapshot& snapshot) const {
  DashboardInput in;
  in.snapshot = &snapshot;
  in.config = &config_;
  in.robot = &view_;
  in.latency = sink_->latency();
  in.engine_dropped = engine_->live().dropped.load();
  in.now_wall_ns = SteadyNowNs();
  in.engine_options = engine_->processing_options();
  in.step_names = step_names_;
  in.scenes = scenes_;
  in.scene = scene_path_;
  return in;
}

EngineRunner::EngineRunner(engine::Engine* engine, uint64_t max_cycles, uint64_t chunk,
                           bool start_paused)
    : engine_(engine),
      max_cycles_(max_cycles),
      chunk_(std::max<uint64_t>(1, chunk)),
      paused_(start_paused),
      thread_([this] { Loop(); }) {}

EngineRunner::~EngineRunner() { Stop(); }

void EngineRunner::Restart(engine::Engine* engine) {
  Stop();
  std::lock_guard<std::mutex> lock(mutex_);
  engine_ = engine;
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
    engine_->Run(count);
    cycles_run_.store(done + count);
    if (max_cycles_ > 0 && done + count >= max_cycles_) {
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
    runner->Restart(&session->engine());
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
