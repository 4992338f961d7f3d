#include "app/import_command.h"

#include <cstdio>
#include <utility>

#include <CLI/CLI.hpp>

#include "app/command_line.h"
#include "core/yaml_reader.h"
#include "robot/recording_import.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

// "NAME=VALUE" of `option`, split at the first '='.
std::pair<std::string, std::string> NameValue(const std::string& text, const char* option,
                                              const char* value) {
  const size_t at = text.find('=');
  if (at == std::string::npos || at == 0) {
    throw ConfigError(std::string(option) + " " + text + ": expected NAME=" + value +
                      ", NAME a camera of the robot config");
  }
  return {text.substr(0, at), text.substr(at + 1)};
}

void PrintSource(const robot::ImportedSource& s, const char* kind, double tolerance_s) {
  std::printf(
      "  %s %s: %llu %s, %llu used, %llu outside the cycles, %llu superseded by a nearer "
      "one; delivered nothing in %llu cycle(s); stamps off the trigger chain's by %.1f ms "
      "at most, %llu beyond the %.0f ms tolerance",
      kind, s.name.c_str(), static_cast<unsigned long long>(s.rows),
      kind[0] == 'l' ? "scans" : "frames", static_cast<unsigned long long>(s.used),
      static_cast<unsigned long long>(s.outside), static_cast<unsigned long long>(s.superseded),
      static_cast<unsigned long long>(s.empty_cycles), s.max_offset_ns * 1e-6,
      static_cast<unsigned long long>(s.beyond_tolerance), tolerance_s * 1e3);
  if (kind[0] == 'c' && !s.amplitude) std::printf("; no amplitude (every reading reliable)");
  if (!s.camera_info.empty()) std::printf("; intrinsics of %s", s.camera_info.c_str());
  std::printf("\n");
}

}  // namespace

CLI::App* AddImportCommand(CLI::App* cli, ImportCommandOptions* options) {
  CLI::App* cmd = cli->add_subcommand(
      "import",
      "Make frames and scans of another camera or tool into a recording that every --replay "
      "takes (docs/recording-format.md, Importing)");
  cmd->add_option("--out", options->out_dir, "The new recording directory DIR")
      ->type_name("DIR")
      ->required();
  cmd->add_option("--config", options->config_path,
                  "Robot config YAML: the cameras' mounts, the laser, rate and processing "
                  "(default: embedded)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--preset", options->preset,
                  "Processing preset: A, B, C, drive, slope, safe or a preset file")
      ->type_name("NAME");
  app::AddSetOption(cmd, &options->overrides);
  cmd->add_option("--camera", options->cameras,
                  "NAME=FOLDER: camera NAME's frames, FOLDER/stamps.csv and its images (one for "
                  "every camera of the robot)")
      ->type_name("NAME=FOLDER")
      ->required();
  cmd->add_option("--camera-info", options->camera_infos,
                  "NAME=FILE: a ROS CameraInfo YAML replacing camera NAME's size, K and D")
      ->type_name("NAME=FILE");
  cmd->add_option("--laser", options->laser_csv,
                  "Laser CSV (stamp_ns,ranges); its scans define the cycles (default: no laser, "
                  "the frames define them)")
      ->type_name("FILE");
  return cmd;
}

int ImportCommand(const ImportCommandOptions& options) {
  const engine::RobotConfig config =
      robot::LoadCommandConfig(options.config_path, options.preset, options.overrides);
  robot::ImportOptions import;
  import.out_dir = options.out_dir;
  import.laser_csv = options.laser_csv;
  for (const std::string& c : options.cameras) {
    import.cameras.push_back(NameValue(c, "--camera", "FOLDER"));
  }
  for (const std::string& c : options.camera_infos) {
    import.camera_infos.push_back(NameValue(c, "--camera-info", "FILE"));
  }
  const robot::ImportSummary s = robot::ImportRecording(config, import);
  std::printf(
      "tofguard import: %s: %llu cycles written (seq %llu..%llu at %.4g Hz), time base "
      "%lld ns (%s)\n",
      s.dir.c_str(), static_cast<unsigned long long>(s.cycles),
      static_cast<unsigned long long>(s.first_seq), static_cast<unsigned long long>(s.last_seq),
      s.rate_hz, static_cast<long long>(s.time_base_ns),
      options.laser_csv.empty() ? "from the first frame; no laser" : "from the first laser scan");
  if (!options.laser_csv.empty()) PrintSource(s.laser, "laser", s.stamp_tolerance_s);
  for (const robot::ImportedSource& c : s.cameras) PrintSource(c, "camera", s.stamp_tolerance_s);
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    if (nodes::NeedsFloorModel(config.processing.floor_method[i]) &&
        config.floor_calibration.file.empty()) {
      std::printf(
          "  note: camera %s's floor method needs a floor model, which the recording "
          "has not: make one with calibrate-floor --replay %s --set floor.method=simple "
          "--out MODELS and replay with --set floor_calibration.file=MODELS\n",
          config.cameras[i].name.c_str(), s.dir.c_str());
    }
  }
  std::printf("replay it: tofguard run --replay %s\n", s.dir.c_str());
  return 0;
}

}  // namespace tofguard::app
