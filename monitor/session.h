// The engine as the monitor runs it: the simulated robot, a recording or a closed-loop drive,
// and the engine in this process with a LatestSnapshotSink attached (Session), driven one cycle
// at a time by a thread of its own (EngineRunner) so that the GUI can pause, step and stop it,
// and never the other way round.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/engine.h"
#include "monitor/dashboard.h"
#include "monitor/robot_view.h"
#include "robot/drive_session.h"
#include "robot/latest_snapshot_sink.h"
#include "robot/recording_reader.h"
#include "robot/simulated_robot.h"

namespace tofguard::monitor {

// Runs up to `count` cycles and returns how many ran: fewer when there are no more.
using CycleRunner = std::function<uint64_t(uint64_t count)>;

// An engine's cycles, as many as asked.
CycleRunner RunsOf(engine::Engine* engine);

class Session {
 public:
  // Loads the config and scene of `options` (config_path, overrides, scene_path, threads,
  // realtime) and builds the robot and the engine; with options.replay_dir, the recording's
  // robot and frames instead of a scene (--config / --preset give the processing). Throws
  // ConfigError.
  explicit Session(const robot::RunOptions& options);
  // A closed-loop drive of the simulated robot on `drive`'s course (options gives the threads
  // and whether to run in real time, one cycle per period); a laser-only drive has no cameras
  // to show (ConfigError).
  Session(const robot::DriveOptions& drive, const robot::RunOptions& options);
  ~Session();

  // What steps this session: the engine, or the drive around it (paced to the cycle rate when
  // running in real time). Valid until the next SwitchScene() or Seek().
  CycleRunner Cycles();

  engine::Engine& engine() { return drive_ ? *drive_->engine() : *engine_; }
  robot::LatestSnapshotSink& sink() { return *sink_; }
  const engine::RobotConfig& config() const { return config_; }
  const RobotView& robot_view() const { return view_; }

  // A dashboard input for `snapshot` (which must outlive it), with the engine's live figures.
  DashboardInput Input(const robot::CycleSnapshot& snapshot) const;

  // Restarts the simulated sensors in scene `scene_path` ("" = the embedded default) with a new
  // engine and sink, keeping the engine's processing options (floor models are prepared anew,
  // on the new scene's free floor). The engine must not be running (stop its EngineRunner
  // first); engine() and sink() change, and references from before are invalid. Throws
  // ConfigError for a bad scene, leaving the session as it was.
  // A replay or a drive has no scene to switch: ConfigError.
  void SwitchScene(const std::string& scene_path);
  const robot::Replay* replay() const { return replay_.get(); }
  // A replay only: a new engine and sink whose first cycle is the recording's cycle `cycle`
  // (0-based, < replay()->cycles()), keeping the processing options and the floor models in
  // use. Like a new run from there, filters with memory start empty. The engine must not be
  // running; engine() and sink() change. Throws ConfigError past the end or for a scene.
  void Seek(uint64_t cycle);
  // Throws the ConfigError Seek(cycle) would, without changing anything.
  void CheckSeek(uint64_t cycle) const;
  // A replay's cycles from the engine's first to the recording's end; 0 for a scene (no end).
  uint64_t cycles_left() const;
  const std::string& scene_path() const { return scene_path_; }
  const robot::DriveSession* drive() const { return drive_.get(); }

 private:
  void Build(const std::string& scene_path, const engine::ProcessingOptions* options);
  void BuildReplay(uint64_t first_cycle, const engine::ProcessingOptions* options,
                   const engine::FloorModels* floor_models);

  robot::RunOptions options_;
  std::unique_ptr<robot::Replay> replay_;  // with --replay
  engine::RobotConfig config_;
  RobotView view_;
  std::vector<std::string> scenes_;
  std::string scene_path_;
  robot::SimulatedRobot robot_;
  std::unique_ptr<robot::LatestSnapshotSink> sink_;
  std::unique_ptr<engine::Engine> engine_;      // stops before the sensors and sink go
  std::unique_ptr<robot::DriveSession> drive_;  // with its engine, before the sink goes
  std::shared_ptr<const CourseMap> course_map_;
  std::vector<std::string> step_names_;
  uint64_t first_cycle_ = 0;  // a replay's engine's first cycle
};

// Runs an engine on its own thread in short Run() calls of `chunk` cycles (in real time each
// waits for its cycles' data on the wall clock, so they follow at the trigger chain's rate;
// between calls the clock restarts, costing about one engine latency). Pausing and stopping
// take effect after the call in progress, a step is one cycle. Thread-safe.
class EngineRunner {
 public:
  // max_cycles = 0: until stopped (or `run` has no more). chunk >= 1.
  EngineRunner(CycleRunner run, uint64_t max_cycles, uint64_t chunk = 1, bool start_paused = false);
  EngineRunner(engine::Engine* engine, uint64_t max_cycles, uint64_t chunk = 1,
               bool start_paused = false)
      : EngineRunner(RunsOf(engine), max_cycles, chunk, start_paused) {}
  ~EngineRunner();
  EngineRunner(const EngineRunner&) = delete;
  EngineRunner& operator=(const EngineRunner&) = delete;

  void SetPaused(bool paused);
  bool paused() const;
  // One more cycle while paused.
  void Step();
  // Lets the cycle in progress finish and joins the thread.
  void Stop();
  // After Stop(): runs `run` from its next cycle, as if new (cycles_run() from 0), paused if
  // it was.
  void Restart(CycleRunner run);
  // The same with a new cycle limit (0 = until stopped): a replay sought to another cycle.
  void Restart(CycleRunner run, uint64_t max_cycles);
  void Restart(engine::Engine* engine) { Restart(RunsOf(engine)); }
  void Restart(engine::Engine* engine, uint64_t max_cycles) { Restart(RunsOf(engine), max_cycles); }
  bool finished() const { return finished_.load(); }
  uint64_t cycles_run() const { return cycles_run_.load(); }

 private:
  void Loop();

  CycleRunner run_;
  uint64_t max_cycles_;
  uint64_t chunk_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool paused_ = false;
  bool stop_ = false;
  uint64_t steps_ = 0;
  std::atomic<bool> finished_{false};
  std::atomic<uint64_t> cycles_run_{0};
  std::thread thread_;
};

// Carries out what the operator asked for in the dashboard; the outcome, good or bad, goes to
// controls->message. Save writes the whole robot config with the edited processing options
// (loadable by `tofguard run --config`); load reads the processing options of such a file
// into the editor, for Apply. Commit hands the floor-calibration wizard's models to the engine
// and writes them to controls->floor_model_path.
void CarryOut(const DashboardActions& actions, Session* session, EngineRunner* runner,
              ControlsState* controls);

}  // namespace tofguard::monitor
