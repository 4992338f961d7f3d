// `tofguard import`: frames and scans of another camera or tool made into a recording
// (robot/recording_import.h; docs/recording-format.md, "Importing"), with a summary on stdout.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tofguard::app {

struct ImportCommandOptions {
  std::string out_dir;
  std::string config_path;
  std::string preset;
  std::vector<std::string> overrides;
  std::vector<std::string> cameras;       // NAME=FOLDER
  std::vector<std::string> camera_infos;  // NAME=FILE
  std::string laser_csv;
};

// Registers the verb on `cli`, filling *options (which must outlive parsing).
CLI::App* AddImportCommand(CLI::App* cli, ImportCommandOptions* options);
// Imports and prints the summary; returns the exit status. Throws ConfigError on bad input.
int ImportCommand(const ImportCommandOptions& options);

}  // namespace tofguard::app
