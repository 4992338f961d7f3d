// The robot configuration file: the strict YAML reader (unknown keys, wrong types and impossible
// values are errors naming the file, line and key), the writer, the presets and the memory check.
// The embedded default is config/robots/default.yaml.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/config.h"
#include "robot/config_file.h"

namespace tofguard::robot {

// Parses a robot configuration; `source` names it in errors. A `preset:` key (or an override of
// it) names a preset whose options are the base under the file's own. `overrides` are KEY=VALUE
// settings applied on top of the file before it is read, with KEY a dotted path from the top level
// ("rate_hz", "cameras[0].integration_us", "processing.floor.threshold"); a path that starts
// with a processing step ("floor.threshold") means that step under processing. An override is
// checked like the file: unknown keys, wrong types and impossible values are refused.
// Throws ConfigError.
engine::RobotConfig ParseRobotConfig(const std::string& yaml_text, const std::string& source,
                                     const std::vector<std::string>& overrides = {});
// Loads `path`, or the embedded default when `path` is empty. Throws ConfigError.
engine::RobotConfig LoadRobotConfig(const std::string& path,
                                    const std::vector<std::string>& overrides = {});

// What a configuration needs in memory, estimated before anything is allocated from the sizes
// it names: per camera pixel a fixed share (the simulator, the floor models and the calibration,
// the pixel geometry) and a share per cycle slot (engine.max_in_flight + engine.pending_depth:
// the frame, the result images, the scratch), plus the recorder's backlog of copied frames.
// The per-pixel figures are measured peaks (slope at 640x480 and 1280x960) rounded up.
struct MemoryEstimate {
  static constexpr uint64_t kFixedBytesPerPixel = 256;
  static constexpr uint64_t kSlotBytesPerPixel = 48;
  static constexpr uint64_t kBacklogBytesPerPixel = 24;
  uint64_t bytes = 0;
  std::string what;  // "2 x 64x48 pixels, 4 slots", for the error
};
MemoryEstimate EstimateMemory(const engine::RobotConfig& config, int record_backlog = 0);
// Throws ConfigError naming the keys when the estimate exceeds engine.memory_limit_mb.
void CheckMemoryLimit(const engine::RobotConfig& config, int record_backlog = 0);

// The configuration as YAML in the file format, every option written out: what
// `tofguard run --print-config` prints, and what ParseRobotConfig reads back to the same options.
std::string RobotConfigYaml(const engine::RobotConfig& config);

// The presets built into the binary (config/presets/*.yaml), by name: "A", "B", "C", "drive".
std::vector<std::string> PresetNames();
// The text of preset `name_or_path`: a built-in name, else a file. Throws ConfigError naming
// the known presets when neither.
std::string PresetText(const std::string& name_or_path, std::string* source);

// The embedded default scene's text and name.
const char* DefaultSceneYaml();
}  // namespace tofguard::robot
