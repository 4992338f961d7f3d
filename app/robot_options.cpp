#include "app/robot_options.h"

#include <CLI/CLI.hpp>

namespace tofguard::app {

void AddRobotOptions(CLI::App* command, robot::RunOptions* options) {
  command->add_option("--config", options->config_path, "Robot config YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  command
      ->add_option(
          "--preset", options->preset,
          "Processing preset: A, B, C, drive (thesis chapter 5), slope, safe (beyond it; the "
          "default; config/presets/) or a preset file; the config's own options and --set override "
          "it")
      ->type_name("NAME");
  command
      ->add_option("--set", options->overrides,
                   "Override one config option, KEY=VALUE (repeatable), e.g. "
                   "--set floor.threshold=0.05 --set cameras[0].integration_us=1500")
      ->type_name("KEY=VALUE");
  command
      ->add_option("--scene", options->scene_path, "Scene YAML (default: embedded default scene)")
      ->check(CLI::ExistingFile);
}

}  // namespace tofguard::app
