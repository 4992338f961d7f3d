#include "app/monitor_commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app/command_line.h"
#include "app/robot_options.h"
#include "app/size_option.h"
#include "app/version.h"
#include "core/yaml_reader.h"
#include "monitor/offscreen_dashboard.h"
#include "monitor/png_file.h"
#include "monitor/session.h"
#include "monitor/window.h"
#if TOFGUARD_ROS2
#include "robot/ros2_monitor_stream.h"
#endif

namespace tofguard::app {

using namespace tofguard::monitor;

cv::Size ParseWindowSize(const std::string& text, const std::string& option) {
  const auto [w, h] = ParseSize(text, option, 64, 8192);
  return {w, h};
}

namespace {

// "CAMERA,U,V" with CAMERA a camera's name or index, (u, v) inside its image.
PixelRef ParsePin(const std::string& text, const engine::RobotConfig& config) {
  const size_t comma = text.find(',');
  int u = -1;
  int v = -1;
  char extra = 0;
  if (comma == std::string::npos ||
      std::sscanf(text.c_str() + comma + 1, "%d,%d%c", &u, &v, &extra) != 2) {
    throw ConfigError("--pin: '" + text + "' is not CAMERA,U,V (e.g. left,32,20)");
  }
  const std::string name = text.substr(0, comma);
  for (int c = 0; c < static_cast<int>(config.cameras.size()); ++c) {
    if (name != config.cameras[c].name && name != std::to_string(c)) continue;
    const CameraIntrinsics& in = config.cameras[c].intrinsics;
    if (u < 0 || v < 0 || u >= in.width || v >= in.height) {
      throw ConfigError("--pin: pixel " + std::to_string(u) + "," + std::to_string(v) +
                        " is outside the " + std::to_string(in.width) + "x" +
                        std::to_string(in.height) + " image of camera " + name);
    }
    return PixelRef{c, cv::Point(u, v)};
  }
  throw ConfigError("--pin: no camera '" + name + "'");
}

// The session of the options: a drive with --drive, else the scene or the recording.
std::unique_ptr<Session> MakeSession(const robot::RunOptions& run, const DriveViewOptions& drive) {
  if (drive.course_path.empty()) {
    if (!drive.memory.empty() || drive.speed_mps > 0.0 || !drive.drive_config_path.empty()) {
      throw ConfigError(
          "--memory, --speed and --drive-config apply to a drive: add --drive COURSE");
    }
    return std::make_unique<Session>(run);
  }
  if (!run.scene_path.empty()) throw ConfigError("--drive runs on its course: drop --scene");
  if (!run.replay_dir.empty()) throw ConfigError("--drive and --replay: choose one");
  robot::DriveOptions d;
  d.course_path = drive.course_path;
  d.config_path = run.config_path;
  d.overrides = run.overrides;
  d.preset = run.preset;
  d.drive_config_path = drive.drive_config_path;
  d.speed_mps = drive.speed_mps;
  if (!drive.memory.empty()) d.memory = drive.memory == "on";
  return std::make_unique<Session>(d, run);
}

}  // namespace

int SnapshotCommand(const SnapshotOptions& options) {
  if (std::filesystem::path(options.out_path).extension() != ".png") {
    throw ConfigError("--out: '" + options.out_path + "' must name a .png file");
  }
  const MonitorOptions display = LoadMonitorOptions(options.monitor_config_path);
  robot::RunOptions run = options.run;
  run.realtime = false;
  const std::unique_ptr<Session> made = MakeSession(run, options.drive);
  Session& session = *made;
  std::optional<PixelRef> pin;
  if (!options.pin.empty()) pin = ParsePin(options.pin, session.config());
  OffscreenDashboard renderer(options.size, display);
  uint64_t cycles = options.cycles;
  if (const robot::Replay* replay = session.replay()) {
    // Up to the recorded cycle of --seq, else --cycles of the recording (at most all of it).
    cycles = std::min<uint64_t>(cycles, replay->cycles());
    if (options.seq_given) {
      uint64_t k = 0;
      while (k < replay->cycles() && replay->index->seq(k) != options.seq) ++k;
      if (k == replay->cycles()) {
        throw ConfigError("--seq " + std::to_string(options.seq) + ": " + replay->dir +
                          " has no whole cycle with that seq");
      }
      cycles = k + 1;
    }
  } else if (options.seq_given) {
    throw ConfigError("snapshot: --seq needs --replay");
  }
  // One cycle at a time, so that the rolling plots have every cycle (a drive may end sooner).
  const CycleRunner run_cycle = session.Cycles();
  for (uint64_t k = 0; k < cycles && run_cycle(1) == 1; ++k) {
    renderer.state().history.Record(session.sink().Latest(), session.config().rate_hz);
  }
  const robot::CycleSnapshot& snapshot = session.sink().Latest();
  renderer.state().view.pinned = pin;
  renderer.state().view.select_robot_tab =
      options.view == "3d" ? RobotPanelTab::k3d : RobotPanelTab::kTopDown;
  renderer.state().controls.select_tab = options.tab == "processing" ? ControlsTab::kProcessing
                                         : options.tab == "floor" ? ControlsTab::kFloorCalibration
                                                                  : ControlsTab::kRun;
  const cv::Mat image = renderer.Render(session.Input(snapshot));
  std::string source =
      options.run.scene_path.empty() ? "the default scene" : options.run.scene_path;
  if (session.replay() != nullptr) {
    source = "the replay of " + session.replay()->dir + " (seq " +
             std::to_string(session.replay()->index->seq(snapshot.cycle)) + ")";
  } else if (session.drive() != nullptr) {
    source = "the drive on " + options.drive.course_path;
  }
  // What made the picture, inside it (PNG text chunks), as the status bar shows it.
  const engine::RobotConfig& config = session.config();
  std::string floor;
  for (size_t c = 0; c < config.cameras.size(); ++c) {
    floor += (c ? ", " : "") + config.cameras[c].name + " " +
             nodes::FloorMethodName(snapshot.options.floor_method[c]);
  }
  WritePng(options.out_path, image,
           {{"Software", VersionLine()},
            {"tofguard.source", source},
            {"tofguard.cycle", std::to_string(snapshot.cycle)},
            {"tofguard.config", config.source},
            {"tofguard.preset", config.preset},
            {"tofguard.floor", floor}});
  std::cout << "tofguard snapshot: " << options.out_path << " (" << image.cols << "x" << image.rows
            << "), cycle " << snapshot.cycle << " of " << source << "\n";
  return 0;
}

namespace {

// A robot's monitor stream over DDS: its own config and processing, nothing run here.
int ConnectCommand(const MonitorCommandOptions& options, const MonitorOptions& display) {
  const robot::RunOptions& run = options.run;
  const char* local = !run.config_path.empty()             ? "--config"
                      : !run.preset.empty()                ? "--preset"
                      : !run.overrides.empty()             ? "--set"
                      : !run.scene_path.empty()            ? "--scene"
                      : !run.replay_dir.empty()            ? "--replay"
                      : !options.drive.course_path.empty() ? "--drive"
                      : options.paused                     ? "--paused"
                      : options.cycles > 0                 ? "--cycles"
                      : run.threads > 0                    ? "--threads"
                                                           : nullptr;
  if (local != nullptr) {
    throw ConfigError(std::string("--connect shows the robot as it runs, with its own config: ") +
                      local + " does not apply");
  }
  std::cerr << "tofguard monitor: connecting to "
            << hw::MonitorTopicPrefix(options.remote.robot_name) << " on DDS domain "
            << options.remote.domain_id << "\n";
  RemoteSession session(options.remote);
  WindowSource source;
  source.input = [&session] { return session.Input(); };
  source.carry_out = [](const DashboardActions&, ControlsState*) {};
  source.stop = [] {};
  WindowOptions window;
  window.size = options.size;
  window.frames = options.frames;
  window.screenshot_path = options.screenshot_path;
  const int status = RunWindow(source, display, window, "tofguard monitor: " + session.label());
#if TOFGUARD_ROS2
  const robot::RemoteRobot& remote = session.remote();
  std::cout << "tofguard monitor: showed " << remote.cycles_shown() << " cycles of "
            << session.label() << " (last: cycle " << remote.shown().cycle << "), "
            << remote.cycles_incomplete() << " incomplete, " << remote.cycles_refused()
            << " refused\n";
#endif
  return status;
}

}  // namespace

int MonitorCommand(const MonitorCommandOptions& options) {
  const MonitorOptions display = LoadMonitorOptions(options.monitor_config_path);
  if (options.connect) return ConnectCommand(options, display);
  if (options.remote.domain_id != 0 || !options.remote.robot_name.empty() ||
      !options.remote.dds_config.empty()) {
    throw ConfigError("--domain, --robot and --dds-config apply to --connect");
  }
  robot::RunOptions run = options.run;
  run.realtime = true;
  const std::unique_ptr<Session> made = MakeSession(run, options.drive);
  Session& session = *made;
  // A quarter of a second per Run(): pausing and closing wait at most that long.
  const auto chunk = static_cast<uint64_t>(std::ceil(session.config().rate_hz * 0.25));
  // A replay ends with its recording (or after --cycles, if fewer).
  uint64_t cycles = options.cycles;
  if (session.replay() != nullptr) {
    cycles = cycles == 0 ? session.cycles_left() : std::min(cycles, session.cycles_left());
  }
  EngineRunner runner(session.Cycles(), cycles, chunk, options.paused);
  // Paused from the start: show the first cycle rather than an empty screen.
  if (options.paused) runner.Step();
  WindowOptions window;
  window.size = options.size;
  window.frames = options.frames;
  window.screenshot_path = options.screenshot_path;
  return RunWindow(&session, &runner, display, window);
}

namespace {

// What both commands take: the robot, the worker threads, the image size, the display options.
void AddCommonOptions(CLI::App* command, robot::RunOptions* run, DriveViewOptions* drive,
                      std::string* size, std::string* monitor_config_path, const char* size_help) {
  app::AddRobotOptions(command, run);
  command
      ->add_option("--drive", drive->course_path,
                   "Show a closed-loop drive on this course (config/courses/; as tofguard drive) "
                   "instead of a scene")
      ->check(CLI::ExistingFile);
  command->add_option("--memory", drive->memory, "With --drive: obstacle memory on or off")
      ->check(CLI::IsMember({"on", "off"}));
  command->add_option("--speed", drive->speed_mps, "With --drive: top speed, m/s")
      ->check(CLI::Range(0.01, 2.0));
  command
      ->add_option("--drive-config", drive->drive_config_path,
                   "With --drive: planner, motion, odometry and contact settings")
      ->check(CLI::ExistingFile);
  command->add_option("--threads", run->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));
  command->add_option("--size", *size, size_help)->type_name("WxH")->capture_default_str();
  command
      ->add_option("--monitor-config", *monitor_config_path,
                   "Display options YAML (colour ranges; default: as config/monitor/default.yaml)")
      ->check(CLI::ExistingFile);
}

}  // namespace

Commands::Commands(CLI::App* app) {
  snapshot_cmd_ = app->add_subcommand(
      "snapshot", "Run the simulated robot, then draw the monitor's panels off-screen into a PNG");
  AddCommonOptions(snapshot_cmd_, &snapshot_.run, &snapshot_.drive, &snapshot_size_,
                   &snapshot_.monitor_config_path, "Image size WIDTHxHEIGHT");
  snapshot_cmd_->add_option("--out", snapshot_.out_path, "The PNG to write")
      ->type_name("FILE")
      ->required()
      ->check(OutputFile());
  snapshot_cmd_
      ->add_option("--replay", snapshot_.run.replay_dir,
                   "Draw the recording in DIR (its robot and frames) instead of a scene")
      ->check(CLI::ExistingDirectory);
  seq_option_ = snapshot_cmd_->add_option("--seq", snapshot_.seq,
                                          "With --replay: draw the cycle recorded with this seq");
  snapshot_cmd_->add_option("--cycles", snapshot_.cycles, "Cycles to run before drawing the last")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1000000}))
      ->capture_default_str();
  snapshot_cmd_
      ->add_option("--tab", snapshot_.tab, "The controls' tab to show: run, processing or floor")
      ->check(CLI::IsMember({"run", "processing", "floor"}))
      ->capture_default_str();
  snapshot_cmd_->add_option("--view", snapshot_.view, "The robot panel's view: top-down or 3d")
      ->check(CLI::IsMember({"top-down", "3d"}))
      ->capture_default_str();
  snapshot_cmd_
      ->add_option("--pin", snapshot_.pin,
                   "Read out one pixel, CAMERA,U,V (camera name or index), e.g. left,32,20")
      ->type_name("CAMERA,U,V");

  monitor_cmd_ = app->add_subcommand(
      "monitor", "Open the operator monitor on the simulated robot or a recording, in real time");
  AddCommonOptions(monitor_cmd_, &monitor_.run, &monitor_.drive, &monitor_size_,
                   &monitor_.monitor_config_path, "Window size WIDTHxHEIGHT");
  monitor_cmd_
      ->add_option("--replay", monitor_.run.replay_dir,
                   "Show the recording in DIR (its robot and frames; play, pause, step, seek) "
                   "instead of a scene")
      ->check(CLI::ExistingDirectory);
  monitor_cmd_->add_flag(
      "--paused", monitor_.paused,
      "Start paused on the first cycle (resume, step or seek from the controls)");
  monitor_cmd_->add_option("--cycles", monitor_.cycles, "Stop the engine after N cycles")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100000000}));
  monitor_cmd_->add_option("--frames", monitor_.frames, "Close the window after N frames")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100000000}));
  monitor_cmd_
      ->add_option("--screenshot", monitor_.screenshot_path,
                   "Write the last frame to this PNG when the window closes")
      ->type_name("FILE")
      ->check(OutputFile());
  monitor_cmd_->add_flag("--connect", monitor_.connect,
                         "Show a headless robot over DDS (its run has ros2.monitor_rate_hz > 0) "
                         "instead of running one here");
  monitor_cmd_->add_option("--domain", monitor_.remote.domain_id, "With --connect: DDS domain")
      ->check(CLI::Range(0, 232));
  monitor_cmd_
      ->add_option("--robot", monitor_.remote.robot_name,
                   "With --connect: the robot's ros2.robot_name")
      ->type_name("NAME");
  monitor_cmd_
      ->add_option("--dds-config", monitor_.remote.dds_config,
                   "With --connect: Cyclone DDS XML (default: CYCLONEDDS_URI)")
      ->check(CLI::ExistingFile);
  monitor_cmd_
      ->add_option("--connect-timeout", monitor_.remote.timeout_s,
                   "With --connect: seconds to wait for the robot")
      ->check(CLI::Range(0.1, 600.0));
}

bool Commands::parsed() const { return snapshot_cmd_->parsed() || monitor_cmd_->parsed(); }

int Commands::Run() {
  try {
    if (snapshot_cmd_->parsed()) {
      snapshot_.seq_given = seq_option_->count() > 0;
      snapshot_.size = ParseWindowSize(snapshot_size_, "--size");
      return SnapshotCommand(snapshot_);
    }
    monitor_.size = ParseWindowSize(monitor_size_, "--size");
    return MonitorCommand(monitor_);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // No display or no OpenGL: the machine's, not the program's, so no "internal error".
    std::fprintf(stderr, "tofguard: %s\n", e.what());
    return 1;
  }
}

}  // namespace tofguard::app
