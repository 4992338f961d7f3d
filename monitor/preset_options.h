// The controls' preset comparison, without the GUI: the processing options a preset gives this
// robot, which of its options an edit has changed from them, and resetting one
// option or all of them to the preset's value. What is applied still goes through the engine's
// validated swap (Engine::SetProcessingOptions).
#pragma once

#include <string>
#include <vector>

#include "core/options.h"
#include "engine/config.h"

namespace tofguard::monitor {

// The robot `robot` as it would run under preset `name` (a built-in name or a preset file) with
// no processing option of its own: every processing option is the preset's, or the default
// where the preset sets none. Camera settings (integration time) are the robot's own. Throws
// ConfigError for an unknown preset or a bad preset file.
engine::RobotConfig PresetRobot(const engine::RobotConfig& robot, const std::string& name);

// Every processing option (the controls edit them live), by its config key under processing
// ("floor.threshold", "floor.method[1]"), in declaration order.
const std::vector<std::string>& LiveOptionKeys();

// The keys of LiveOptionKeys() whose value in `edit` differs from `preset`'s.
std::vector<std::string> DifferingOptions(const engine::ProcessingOptions& edit,
                                          const engine::ProcessingOptions& preset);
bool Differs(const std::string& key, const engine::ProcessingOptions& edit,
             const engine::ProcessingOptions& preset);
// Sets option `key` of *edit to `preset`'s value. Throws std::invalid_argument for a key not in
// LiveOptionKeys().
void ResetOption(const std::string& key, const engine::ProcessingOptions& preset,
                 engine::ProcessingOptions* edit);
// One control of the processing tab: the option, the tree node it is under (the step), its
// label (the key within the step, a camera's name for a per-camera entry) and tooltip (help,
// key, range and unit).
struct OptionControl {
  OptionField field;
  std::string section;
  std::string label;
  std::string tooltip;
};
// Every processing option of *options, in declaration order; the fields point into *options.
std::vector<OptionControl> ProcessingControls(const engine::RobotConfig& robot,
                                              engine::ProcessingOptions* options);

// Every option to the preset's.
void ResetAll(const engine::ProcessingOptions& preset, engine::ProcessingOptions* edit);

}  // namespace tofguard::monitor
