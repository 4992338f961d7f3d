#include "monitor/preset_options.h"

#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "robot/config_file.h"

namespace tofguard::monitor {

namespace {

// The fields of `options`, by key under processing, in their declaration order.
std::vector<OptionField> Fields(const engine::ProcessingOptions& options) {
  // Only read, or written through the fields of an `edit` that is not const.
  return ListOptions(const_cast<engine::ProcessingOptions&>(options));
}

size_t IndexOf(const std::vector<OptionField>& fields, const std::string& key) {
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].key == key) return i;
  }
  throw std::invalid_argument("not a processing option: " + key);
}

}  // namespace

engine::RobotConfig PresetRobot(const engine::RobotConfig& robot, const std::string& name) {
  // The robot written out in full, its processing section dropped, the preset put under it.
  YAML::Node document = YAML::Load(robot::RobotConfigYaml(robot));
  document.remove("processing");
  document["preset"] = name;
  YAML::Emitter out;
  out << document;
  return robot::ParseRobotConfig(out.c_str(), "<" + robot.source + " under preset " + name + ">");
}

const std::vector<std::string>& LiveOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const OptionField& f : Fields(engine::ProcessingOptions{})) k.push_back(f.key);
    return k;
  }();
  return keys;
}

std::vector<std::string> DifferingOptions(const engine::ProcessingOptions& edit,
                                          const engine::ProcessingOptions& preset) {
  const std::vector<OptionField> a = Fields(edit);
  const std::vector<OptionField> b = Fields(preset);
  std::vector<std::string> keys;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].Equals(b[i])) keys.push_back(a[i].key);
  }
  return keys;
}

bool Differs(const std::string& key, const engine::ProcessingOptions& edit,
             const engine::ProcessingOptions& preset) {
  const std::vector<OptionField> a = Fields(edit);
  const size_t i = IndexOf(a, key);
  return !a[i].Equals(Fields(preset)[i]);
}

void ResetOption(const std::string& key, const engine::ProcessingOptions& preset,
                 engine::ProcessingOptions* edit) {
  const std::vector<OptionField> a = Fields(*edit);
  const size_t i = IndexOf(a, key);
  a[i].CopyFrom(Fields(preset)[i]);
}

std::vector<OptionControl> ProcessingControls(const engine::RobotConfig& robot,
                                              engine::ProcessingOptions* options) {
  std::vector<OptionControl> controls;
  for (OptionField& f : ListOptions(*options)) {
    OptionControl c;
    const size_t dot = f.key.find('.');
    c.section = f.key.substr(0, dot);
    c.label = f.key.substr(dot + 1);
    if (const size_t bracket = c.label.find('['); bracket != std::string::npos) {
      const size_t camera = std::stoul(c.label.substr(bracket + 1));
      if (camera < robot.cameras.size()) {
        c.label = c.label.substr(0, bracket) + " " + robot.cameras[camera].name;
      }
    }
    c.tooltip = std::string(f.help) + "\n" + f.key;
    if (f.kind == OptionField::Kind::kNumber || f.kind == OptionField::Kind::kInteger) {
      std::ostringstream range;
      range << ": [" << f.min << ", " << f.max << "]";
      if (f.unit.name[0] != '\0') range << " " << f.unit.name;
      c.tooltip += range.str();
    } else if (f.kind == OptionField::Kind::kChoice) {
      c.tooltip += ":";
      for (const char* name : f.names) c.tooltip += std::string(" ") + name;
    }
    c.field = std::move(f);
    controls.push_back(std::move(c));
  }
  return controls;
}

void ResetAll(const engine::ProcessingOptions& preset, engine::ProcessingOptions* edit) {
  *edit = preset;
}

}  // namespace tofguard::monitor
