// The monitor's subcommands, added to the tofguard command line by one call:
//   tofguard snapshot --out FILE.png [robot options] [--cycles N] [--size WxH]
//   tofguard monitor [robot options] [--cycles N] [--frames N] [--size WxH] [--screenshot FILE]
//   tofguard monitor --connect [--domain N] [--robot NAME] [--dds-config FILE] [--frames N] ...
// Both run the same engine on the simulated robot in this process (on a scene, a recording or
// a closed-loop drive of a course, --drive) and draw the same dashboard, the first off-screen
// into a PNG, the second in a window; with --connect the monitor shows a headless robot's
// monitor stream (ros2.monitor_rate_hz) instead.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "monitor/remote_session.h"
#include "robot/simulated_robot.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace tofguard::app {

// --drive COURSE: the closed-loop drive (robot/drive_session.h) instead of a static scene.
struct DriveViewOptions {
  std::string course_path;        // "" = no drive
  std::string memory;             // "on", "off", "" = the preset's
  double speed_mps = 0.0;         // 0 = the course's
  std::string drive_config_path;  // "" = embedded config/drive.yaml
};

struct SnapshotOptions {
  robot::RunOptions run;  // config, overrides, scene, threads; always fast (not real-time)
  uint64_t cycles = 10;   // run this many cycles, then draw the last
  std::string out_path;
  cv::Size size{1280, 720};
  std::string monitor_config_path;  // "" = the defaults of MonitorOptions
  std::string pin;                  // "CAMERA,U,V": a pixel to read out, CAMERA a name or index
  // With run.replay_dir: draw the cycle recorded with this seq (default: the last of --cycles).
  bool seq_given = false;
  uint64_t seq = 0;
  DriveViewOptions drive;
  std::string tab = "run";        // the controls' tab shown: run, processing, floor
  std::string view = "top-down";  // the robot panel's view: top-down or 3d
};

struct MonitorCommandOptions {
  robot::RunOptions run;  // config, overrides, scene, threads; always real-time
  uint64_t cycles = 0;    // 0 = until the window closes
  uint64_t frames = 0;    // 0 = until the window closes
  bool paused = false;    // start paused (step, seek and resume from the controls)
  cv::Size size{1280, 720};
  std::string screenshot_path;
  std::string monitor_config_path;
  DriveViewOptions drive;
  // --connect: a robot's monitor stream over DDS instead of an engine in this process.
  bool connect = false;
  monitor::ConnectOptions remote;
};

// Renders the snapshot PNG; returns the exit status. Throws ConfigError for bad input and
// std::runtime_error when no off-screen OpenGL context can be made.
int SnapshotCommand(const SnapshotOptions& options);
// Opens the window; returns the exit status. Throws like SnapshotCommand.
int MonitorCommand(const MonitorCommandOptions& options);

// Registers `snapshot` and `monitor` on `app`; after parsing, parsed() says whether one was
// chosen and Run() runs it (exceptions as SnapshotCommand).
class Commands {
 public:
  explicit Commands(CLI::App* app);
  bool parsed() const;
  int Run();

 private:
  CLI::App* snapshot_cmd_ = nullptr;
  CLI::Option* seq_option_ = nullptr;
  CLI::App* monitor_cmd_ = nullptr;
  SnapshotOptions snapshot_;
  MonitorCommandOptions monitor_;
  std::string snapshot_size_ = "1280x720";
  std::string monitor_size_ = "1280x720";
};

// A window or snapshot size, "WIDTHxHEIGHT" with both in [64, 8192] (app/size_option.h).
// Throws ConfigError naming `option`.
cv::Size ParseWindowSize(const std::string& text, const std::string& option);

}  // namespace tofguard::app
