// tofguard command line. Bad arguments or configuration exit with status 2 and one message
// naming the file, the key and the problem.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include "app/bench.h"
#include "app/command_line.h"
#include "app/drive.h"
#include "app/evaluate.h"
#include "app/import_command.h"
#include "app/robot_options.h"
#include "app/ros2_commands.h"
#include "app/run_command.h"
#include "app/size_option.h"
#include "app/soak.h"
#include "app/version.h"
#include "core/yaml_reader.h"
#include "robot/simulated_robot.h"
#if TOFGUARD_ROS2
#include "robot/ros2_monitor_stream.h"
#endif
#if TOFGUARD_MONITOR
#include "app/monitor_commands.h"
#include "monitor/bench_viewer.h"
#endif

namespace tofguard::app {
namespace {

constexpr int kUsageError = 2;

// The first argument that is no option names the command; one that names none is refused with
// the list, rather than CLI11's "A subcommand is required". Returns false after printing.
bool CheckCommandName(const CLI::App& cli, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.starts_with("-")) continue;  // the root takes flags only (--help, --version)
    std::string names;
    for (const CLI::App* command : cli.get_subcommands({})) {
      if (command->check_name(arg)) return true;
      names += (names.empty() ? "" : ", ") + command->get_name();
    }
    std::fprintf(stderr, "tofguard: unknown command '%s'; commands: %s\n", arg.c_str(),
                 names.c_str());
    return false;
  }
  return true;
}

std::vector<std::pair<int, int>> ParseSizes(const std::vector<std::string>& sizes) {
  std::vector<std::pair<int, int>> out;
  for (const std::string& s : sizes) out.push_back(ParseSize(s, "--size", 2, 4096));
  return out;
}

}  // namespace
}  // namespace tofguard::app

using namespace tofguard;
using namespace tofguard::app;

int main(int argc, char** argv) {
  CLI::App cli{
      "tofguard: 3D collision avoidance from two tilted time-of-flight cameras and a 2D laser.\n"
      "Merges obstacles, drops and the laser scan into one virtual laser scan per cycle.",
      "tofguard"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", app::VersionLine(),
                       "Print the version, the commit and the build type");

  robot::RunOptions run;
  CLI::App* run_cmd = cli.add_subcommand(
      "run",
      "Run the engine headless on the simulated robot (or, with ros2.enabled, on ROS 2 topics) "
      "and print a summary");
  const std::string preset_help =
      "Processing preset: A, B, C, drive (thesis chapter 5), slope, safe (beyond it; the default; "
      "config/presets/) or a preset file; "
      "the config's own options and --set override it";
  app::AddRobotOptions(run_cmd, &run);
  run_cmd->add_flag("--print-config", run.print_config,
                    "Print the effective configuration (file, defaults and --set) and exit");
  CLI::Option* cycles_option =
      run_cmd->add_option("--cycles", run.cycles, "Number of cycles to run (replay: all)")
          ->check(CLI::Range(uint64_t{1}, uint64_t{100000000}))
          ->capture_default_str();
  run_cmd->add_flag("--realtime", run.realtime,
                    "Pace cycles at the configured rate on the wall clock (default: as fast as "
                    "the engine goes, on the simulated clock)");
  run_cmd->add_option("--threads", run.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));
  app::AddJsonOption(run_cmd, &run.json_path, "the summary");
  run_cmd
      ->add_option("--scan-csv", run.scan_csv_path,
                   "Write one row per cycle: cycle, stamp_ns, the merged range per beam (-: "
                   "standard output, the summary then on standard error)")
      ->type_name("FILE")
      ->check(app::OutputFile(true));
  bool no_status = false;
  run_cmd->add_flag("--no-status", no_status, "No live status line on a terminal");
  run_cmd
      ->add_option("--record", run.record_dir,
                   "Record the run into the new directory DIR (docs/recording-format.md)")
      ->type_name("DIR");
  run_cmd
      ->add_option("--record-backlog", run.record_backlog,
                   "Cycles queued for the recording's writer thread")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  run_cmd
      ->add_option("--record-when-full", run.record_when_full,
                   "When the backlog is full: block (wait for the disk) or drop (count the "
                   "cycle); default block, drop with --realtime")
      ->check(CLI::IsMember({"block", "drop"}));
  run_cmd
      ->add_option("--replay", run.replay_dir,
                   "Run on the recording in DIR instead of the simulator, with its robot config")
      ->check(CLI::ExistingDirectory);

  app::BenchOptions bench;
  std::vector<std::string> sizes = {"64x48", "224x172", "640x480"};
  CLI::App* bench_cmd = cli.add_subcommand(
      "bench", "Measure engine throughput, latency and allocations with 1 and 2 threads");
  bench_cmd->add_option("--config", bench.config_path, "Robot config YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  bench_cmd->add_option("--scene", bench.scene_path, "Scene YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  // A repeated option has the singular name everywhere (--preset A B, or --preset A --preset B);
  // the plural (--presets, --sizes, --scenes, --approach-scenes) is the old spelling, an alias
  // kept for scripts, which the help does not show (HelpFormatter).
  bench_cmd
      ->add_option("--preset,--presets", bench.presets,
                   "Presets to measure, e.g. --preset A B C drive (default: the config's)")
      ->type_name("NAME");
  bench_cmd->add_option("--size,--sizes", sizes, "Sensor sizes WIDTHxHEIGHT")
      ->type_name("WxH")
      ->capture_default_str();
  bench_cmd->add_option("--threads", bench.threads, "Thread counts to measure")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  bench_cmd->add_option("--seconds", bench.seconds, "Length of one timed run")
      ->check(CLI::Range(0.05, 600.0))
      ->capture_default_str();
  bench_cmd->add_option("--repeats", bench.repeats, "Timed runs per point; the median is shown")
      ->check(CLI::Range(1, 101))
      ->capture_default_str();
  app::AddJsonOption(bench_cmd, &bench.json_path, "the results");
  bench_cmd
      ->add_option("--cameras", bench.cameras,
                   "Cameras per robot: copies of the first fanned across +-30 deg of yaw "
                   "(default: the config's)")
      ->check(CLI::Range(1, 4));
  app::AddSetOption(bench_cmd, &bench.overrides);
  bool bench_targets = false;
  bench_cmd->add_flag("--targets", bench_targets,
                      "Measure the performance targets (every preset, three 224x172 cameras, "
                      "the reference kernel) and print the README's table, met or not");
#if TOFGUARD_MONITOR
  bench_cmd->add_flag("--monitor", bench.monitor,
                      "Also measure with the monitor's snapshot sink and a 60 Hz viewer attached, "
                      "each repeat a headless and an attached run in alternating order");
  bench.viewer = tofguard::monitor::MakeMonitorViewer;
#endif
#if TOFGUARD_ROS2
  double bench_stream_hz = 0.0;
  bench_cmd
      ->add_option("--monitor-stream", bench_stream_hz,
                   "Also measure with the remote monitor's stream attached, publishing HZ times "
                   "a second on ros2.domain_id to a subscriber in this process (as --monitor)")
      ->check(CLI::Range(0.1, 60.0));
#endif

  app::CalibrateFloorOptions calibrate;
  CLI::App* calibrate_cmd = cli.add_subcommand(
      "calibrate-floor",
      "Average N frames of free floor per pixel into a floor model (thesis 4.5.5.2) and write it");
  calibrate_cmd->add_option("--out", calibrate.out_path, "Floor model file to write")
      ->type_name("FILE")
      ->check(app::OutputFile())
      ->required();
  calibrate_cmd->add_option("--config", calibrate.config_path, "Robot config YAML")
      ->check(CLI::ExistingFile);
  calibrate_cmd->add_option("--preset", calibrate.preset, preset_help)->type_name("NAME");
  app::AddSetOption(calibrate_cmd, &calibrate.overrides);
  calibrate_cmd
      ->add_option("--scene", calibrate.scene_path,
                   "Scene whose free floor (without its objects and drops) the cameras look at "
                   "(default: the embedded default scene)")
      ->check(CLI::ExistingFile);
  calibrate_cmd->add_flag("--with-objects", calibrate.with_objects,
                          "Calibrate on the scene as it is, objects included");
  calibrate_cmd
      ->add_option("--replay", calibrate.replay_dir,
                   "Calibrate on the frames of the recording in DIR (its robot; free floor in "
                   "view) instead of a simulated scene")
      ->check(CLI::ExistingDirectory);
  CLI::Option* first_option = calibrate_cmd->add_option(
      "--first", calibrate.first_seq, "With --replay: the seq of the first frame to average");
  calibrate_cmd->add_flag("--accept-anyway", calibrate.accept_anyway,
                          "Write the models even when the floor in view is not free and flat");
  calibrate_cmd
      ->add_option("--frames", calibrate.frames,
                   "Frames to average (default: floor_calibration.frames, 15)")
      ->check(CLI::Range(1, 1000));

#if TOFGUARD_MONITOR
  tofguard::app::Commands monitor_commands(&cli);  // snapshot, monitor
#endif

  app::EvaluateOptions evaluate;
  CLI::App* evaluate_cmd = cli.add_subcommand(
      "evaluate",
      "Run every scene under every preset and judge each against the thesis (docs/evaluation.md)");
  evaluate_cmd->add_option("--config", evaluate.config_path, "Robot config YAML")
      ->check(CLI::ExistingFile);
  app::AddSetOption(evaluate_cmd, &evaluate.overrides);
  evaluate_cmd
      ->add_option("--scene-dir", evaluate.scene_dir,
                   "Where scene names are looked up (default: config/scenes of the working "
                   "directory, else of the source tree or install the executable is in)")
      ->type_name("DIR");
  evaluate_cmd
      ->add_option("--scene,--scenes", evaluate.scenes,
                   "Scene names (in --scene-dir) or files (default: all in --scene-dir)")
      ->type_name("NAME");
  evaluate_cmd
      ->add_option("--preset,--presets", evaluate.presets,
                   "Presets (default: A B C drive slope and the robot's own; with "
                   "--replay: none besides the recorded options)")
      ->type_name("NAME");
  evaluate_cmd
      ->add_option("--replay", evaluate.replays,
                   "Evaluate these recordings (their robot; against truth.csv when present) "
                   "instead of the scenes")
      ->check(CLI::ExistingDirectory);
  evaluate_cmd->add_option("--cycles", evaluate.cycles, "Cycles per scene and preset")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1000000}))
      ->capture_default_str();
  evaluate_cmd->add_option("--threads", evaluate.threads, "Engine worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app::AddJsonOption(evaluate_cmd, &evaluate.json_path, "everything");
  evaluate_cmd->add_flag(
      "--approach", evaluate.approach,
      "Also drive at the nearest object (or onto the ramp) of each --approach-scene");
  evaluate_cmd->add_flag("!--no-matrix", evaluate.matrix, "Skip the scene x preset table");
  evaluate_cmd->add_flag("!--no-height-check", evaluate.height_check,
                         "Skip the boxes 1 cm below and above each preset's min object height");
  evaluate_cmd
      ->add_option("--approach-scene,--approach-scenes", evaluate.approach_scenes,
                   "Scenes to drive at")
      ->type_name("NAME")
      ->capture_default_str();
  evaluate_cmd->add_option("--approach-speed", evaluate.approach_speed_mps, "Speed, m/s")
      ->check(CLI::Range(0.01, 2.0))
      ->capture_default_str();
  evaluate_cmd
      ->add_option("--approach-from", evaluate.approach_start_m,
                   "Object front ahead of the robot front at the start, m")
      ->capture_default_str();
  evaluate_cmd->add_option("--approach-to", evaluate.approach_end_m, "... and at the end, m")
      ->capture_default_str();
  evaluate_cmd->add_option("--approach-passes", evaluate.approach_passes, "Drives per object")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();

  app::ImportCommandOptions import;
  CLI::App* import_cmd = app::AddImportCommand(&cli, &import);

  app::DriveCommandOptions drive;
  CLI::App* drive_cmd = app::AddDriveCommand(&cli, &drive);

  app::SimOptions sim;
  CLI::App* sim_cmd = cli.add_subcommand(
      "sim",
      "The simulated robot on ROS 2: --publish its camera images, CameraInfo, laser scan and "
      "odometry on the config's ros2 topics, in real time");
  sim_cmd->add_flag("--publish", sim.publish, "Publish the sensors on the ros2 topics");
  sim_cmd->add_option("--config", sim.config_path, "Robot config YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  sim_cmd->add_option("--preset", sim.preset, preset_help)->type_name("NAME");
  app::AddSetOption(sim_cmd, &sim.overrides);
  sim_cmd->add_option("--scene", sim.scene_path, "Scene YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  sim_cmd->add_option("--cycles", sim.cycles, "Cycles to publish (default: until Ctrl-C)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100000000}));
  sim_cmd
      ->add_option("--wait", sim.wait_s,
                   "Seconds to wait for a subscriber on every topic before the first cycle")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();

  app::SoakOptions soak;
  CLI::App* soak_cmd = cli.add_subcommand(
      "soak",
      "Chaos soak: the real-time engine on the simulated robot while seeded faults break one "
      "sensor at a time; checks time to safe, recovery, lost cycles and memory");
  soak_cmd->add_option("--seconds", soak.seconds, "Length of the run on the wall clock")
      ->check(CLI::Range(1.0, 86400.0))
      ->capture_default_str();
  soak_cmd->add_option("--seed", soak.seed, "Seed of the fault schedule")->capture_default_str();
  app::AddJsonOption(soak_cmd, &soak.json_path, "the results");
  soak_cmd
      ->add_option("--record", soak.record_dir,
                   "Record the run into DIR and check that every cycle is on disk or counted")
      ->type_name("DIR");
  soak_cmd->add_option("--config", soak.config_path, "Robot config YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  soak_cmd->add_option("--preset", soak.preset, preset_help)->type_name("NAME");
  app::AddSetOption(soak_cmd, &soak.overrides);
  soak_cmd->add_option("--threads", soak.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));

  app::FinishCommandLine(&cli);  // the help's look and the numbers' messages, every command
  // No command: the usage, as an error (nothing was done).
  if (argc < 2) {
    std::fputs(cli.help().c_str(), stderr);
    return kUsageError;
  }
  if (!CheckCommandName(cli, argc, argv)) return kUsageError;
  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string command = "tofguard";
    for (const CLI::App* sub : cli.get_subcommands()) command += " " + sub->get_name();
    std::fprintf(stderr, "tofguard: %s\nRun '%s --help' for usage.\n", e.what(), command.c_str());
    return kUsageError;
  }

  // oneTBB's worker pool is limited to the cores by default; an engine asked for more threads
  // (--threads) gets them. Process-wide, so it is set here, never inside the libraries, and only
  // when needed: a larger pool costs the engine a few per cent even when idle.
  int most_threads = std::max({run.threads, soak.threads, evaluate.threads, drive.drive.threads});
  for (int n : bench.threads) most_threads = std::max(most_threads, n);
  std::optional<tbb::global_control> parallelism;
  if (most_threads > tbb::info::default_concurrency()) {
    parallelism.emplace(tbb::global_control::max_allowed_parallelism, most_threads);
  }
  try {
    if (run_cmd->parsed()) {
      run.status_line = !no_status;
      run.cycles_given = cycles_option->count() > 0;
      return app::RunCommand(run);
    }
    if (soak_cmd->parsed()) return app::SoakCommand(soak);
    if (sim_cmd->parsed()) return app::SimCommand(sim);
    if (evaluate_cmd->parsed()) return app::EvaluateCommand(evaluate);
    if (import_cmd->parsed()) return app::ImportCommand(import);
    if (drive_cmd->parsed()) return app::DriveCommand(drive);
    if (calibrate_cmd->parsed()) {
      calibrate.first_seq_given = first_option->count() > 0;
      if (calibrate.first_seq_given && calibrate.replay_dir.empty()) {
        throw ConfigError("calibrate-floor: --first needs --replay");
      }
      return app::CalibrateFloorCommand(calibrate);
    }
    if (bench_cmd->parsed()) {
      bench.sizes = app::ParseSizes(sizes);
#if TOFGUARD_ROS2
      if (bench_stream_hz > 0.0) {
        if (bench.monitor) throw ConfigError("bench: --monitor or --monitor-stream, not both");
        bench.monitor = true;
        bench.viewer_hz = bench_stream_hz;
        bench.viewer = robot::MonitorStreamViewer();
        bench.viewer_name = "monitor stream";
        bench.sink_interval = robot::MonitorCopyInterval(bench_stream_hz);
        bench.sink_decimates = true;
      }
#endif
      if (bench_targets) return app::BenchTargetsCommand(bench, std::cout);
      return app::BenchCommand(bench);
    }
#if TOFGUARD_MONITOR
    if (monitor_commands.parsed()) return monitor_commands.Run();
#endif
  } catch (const tofguard::ConfigError& e) {
    std::fprintf(stderr, "tofguard: %s\n", e.what());
    return kUsageError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tofguard: internal error: %s\n", e.what());
    return 1;
  }
  return kUsageError;
}
