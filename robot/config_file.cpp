#include "robot/config_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/yaml_reader.h"
#include "robot/embedded_config.h"
#include "robot/option_yaml.h"

namespace tofguard::robot {

namespace {

// The cameras a document lists, within 1 .. kMaxCameras (the reader refuses other counts): the
// per-camera options are sized to it before they are read.
size_t CameraCountOf(const YAML::Node& document) {
  size_t n = engine::kDefaultCameraCount;
  if (document.IsMap()) {
    const YAML::Node cameras = document["cameras"];  // const: a missing key stays missing
    if (cameras.IsDefined() && cameras.IsSequence()) n = cameras.size();
  }
  return std::clamp<size_t>(n, 1, kMaxCameras);
}

// Sets, under `dst`, every key of `base` that `dst` does not set; mappings merge key by key.
void MergeUnder(YAML::Node dst, const YAML::Node& base) {
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    if (!dst[key].IsDefined() || dst[key].IsNull()) {
      dst[key] = YAML::Clone(kv.second);
    } else if (dst[key].IsMap() && kv.second.IsMap()) {
      MergeUnder(dst[key], kv.second);
    }
  }
}

// How many presets may stand on each other through `base`: deeper is a loop.
constexpr int kMaxPresetDepth = 8;

// The text of preset `name`, which `referrer`'s `key` names (a config's `preset`, a preset's
// `base`): an unknown name or a file that cannot be read is reported at that key's line, unless
// the name came from the command line (--preset, --set preset=), which has none.
std::string NamedPresetText(const std::string& name, const YamlMap& referrer,
                            const std::string& key, bool from_command_line, std::string* source) {
  try {
    return PresetText(name, source);
  } catch (const ConfigError& e) {
    if (from_command_line) throw;
    referrer.Fail(key, e.what());
  }
}

// Puts the preset of `text` (read from `source`) under the robot document: every option the
// preset sets applies wherever the document does not set it, and then its `base` preset's
// wherever neither does. The preset is checked on its own first, so that its mistakes are
// reported against its own file and line.
void ApplyPreset(const std::string& text, const std::string& source, YAML::Node document,
                 int depth = 0) {
  const YAML::Node preset = ParseYaml(text, source);
  if (preset.size() == 0) throw ConfigError("preset file " + source + " is empty");
  std::string base;
  std::string base_source;
  std::string base_text;
  {
    YamlMap p(preset, source, "");
    p.RejectUnknown({"description", "base", "integration_us", "processing", "floor_calibration"});
    p.String("description", "");
    base = p.String("base", "");
    if (!base.empty()) base_text = NamedPresetText(base, p, "base", false, &base_source);
    CameraConfig camera;
    for (const OptionField& f : ListOptions(camera)) {
      if (f.key == "integration_us") p.Double(f.key, 0.0, f.min, f.max);
    }
    engine::ProcessingOptions processing;
    processing.floor_method.resize(CameraCountOf(document));
    ReadOptions(p.Map("processing"), &processing);
    YamlMap fc = p.Map("floor_calibration");
    fc.RejectUnknown({"frames"});
    engine::FloorCalibrationConfig calibration;
    ReadOptions(fc, &calibration);
    p.Finish();
  }
  if (!preset.IsMap()) return;
  for (const char* key : {"processing", "floor_calibration"}) {
    if (!preset[key].IsDefined() || !preset[key].IsMap()) continue;
    if (!document[key].IsDefined() || document[key].IsNull()) {
      document[key] = YAML::Clone(preset[key]);
    } else if (document[key].IsMap()) {
      MergeUnder(document[key], preset[key]);
    }
  }
  // The preset's integration time is every camera's that does not set its own.
  if (preset["integration_us"].IsDefined() && document["cameras"].IsSequence()) {
    for (YAML::Node camera : document["cameras"]) {
      if (camera.IsMap() && !camera["integration_us"].IsDefined()) {
        camera["integration_us"] = YAML::Clone(preset["integration_us"]);
      }
    }
  }
  if (!base.empty()) {
    if (depth + 1 >= kMaxPresetDepth) {
      throw ConfigError(source + ": base preset '" + base + "': more than " +
                        std::to_string(kMaxPresetDepth) + " presets deep (a loop?)");
    }
    ApplyPreset(base_text, base_source, document, depth + 1);
  }
}

}  // namespace

namespace {

// Sets one KEY=VALUE override in the document tree.
void ApplyOverride(YAML::Node root, const std::string& setting) {
  // No option's value is longer; the error would otherwise echo the whole of it.
  constexpr size_t kMaxSetting = 4096;
  if (setting.size() > kMaxSetting) {
    throw ConfigError("--set '" + setting.substr(0, 40) +
                      "...': " + std::to_string(setting.size()) + " characters, more than the " +
                      std::to_string(kMaxSetting) + " a KEY=VALUE may have");
  }
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + setting + "': expected KEY=VALUE, e.g. floor.threshold=0.05");
  }
  std::string path = setting.substr(0, eq);
  const std::string value = setting.substr(eq + 1);
  if (const size_t dot = path.find('.'); dot != std::string::npos) {
    const std::string step = path.substr(0, dot);
    engine::ProcessingOptions processing;
    for (const OptionField& f : ListOptions(processing)) {
      if (f.key.rfind(step + ".", 0) == 0) {
        path = "processing." + path;
        break;
      }
    }
  }
  YAML::Node node = root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    int index = -1;
    if (const size_t bracket = part.find('['); bracket != std::string::npos) {
      // Digits only, then ']' closing the part; an index past any list is refused as such below,
      // never wrapped into range.
      const char* first = part.data() + bracket + 1;
      const char* last = part.data() + part.size();
      const auto [end, ec] = std::from_chars(first, last, index);
      if (ec != std::errc() || end == first || end + 1 != last || *end != ']' || index < 0) {
        throw ConfigError("--set '" + setting + "': bad index in '" + part + "'");
      }
      part = part.substr(0, bracket);
    }
    if (part.empty()) throw ConfigError("--set '" + setting + "': empty key in '" + path + "'");
    if (!node.IsMap()) throw ConfigError("--set '" + setting + "': '" + part + "' is not a key");
    YAML::Node child = node[part];
    if (index >= 0) {
      if (!child.IsSequence() || index >= static_cast<int>(child.size())) {
        throw ConfigError("--set '" + setting + "': " + part + "[" + std::to_string(index) +
                          "] does not exist");
      }
      child.reset(child[index]);  // reset() rebinds; operator= would overwrite the tree
    }
    if (dot == std::string::npos) {
      if (index >= 0) throw ConfigError("--set '" + setting + "': cannot replace a list entry");
      // The value is YAML too, so a list can be given: floor.method=[simple,calibrated].
      YAML::Node parsed;
      try {
        parsed = YAML::Load(value);
      } catch (const YAML::Exception&) {
        parsed = YAML::Node(value);
      }
      node[part] = parsed.IsNull() ? YAML::Node(value) : parsed;
      return;
    }
    if (!child.IsDefined() || child.IsNull()) {
      node[part] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[part]);
    }
    node.reset(child);
    start = dot + 1;
  }
}

}  // namespace

engine::RobotConfig ParseRobotConfig(const std::string& yaml_text, const std::string& source,
                                     const std::vector<std::string>& overrides) {
  YAML::Node document = ParseYaml(yaml_text, source);
  for (const std::string& setting : overrides) ApplyOverride(document, setting);
  engine::RobotConfig c;
  c.source = source;
  if (document.IsMap() && document["preset"].IsDefined() && !document["preset"].IsNull()) {
    YamlMap top(document, source, "");
    c.preset = top.String("preset", "");
    if (!c.preset.empty()) {
      std::string preset_source;
      const bool from_command_line =
          std::any_of(overrides.begin(), overrides.end(),
                      [](const std::string& setting) { return setting.starts_with("preset="); });
      const std::string text =
          NamedPresetText(c.preset, top, "preset", from_command_line, &preset_source);
      ApplyPreset(text, preset_source, document);
    }
  }
  if (document.IsMap()) document.remove("preset");
  YamlMap root(document, overrides.empty() ? source : source + " with --set", "");
  c.processing.floor_method.assign(CameraCountOf(document), nodes::FloorMethod::kSimple);
  ReadOptions(root, &c);
  for (size_t i = 0; i < c.cameras.size(); ++i) {
    c.cameras[i].sensor_id = static_cast<int>(i);
    if (c.cameras[i].name.empty()) c.cameras[i].name = std::string(1, static_cast<char>('A' + i));
  }
  if (const std::string problem = c.Validate(); !problem.empty()) {
    throw ConfigError(c.source + ": " + problem);  // a default name taken by another camera
  }
  CheckMemoryLimit(c);
  return c;
}

MemoryEstimate EstimateMemory(const engine::RobotConfig& config, int record_backlog) {
  uint64_t pixels = 0;
  std::string sizes;
  for (const CameraConfig& cam : config.cameras) {
    pixels += static_cast<uint64_t>(cam.intrinsics.width) * cam.intrinsics.height;
    sizes += (sizes.empty() ? "" : " + ") + std::to_string(cam.intrinsics.width) + "x" +
             std::to_string(cam.intrinsics.height);
  }
  const uint64_t slots = static_cast<uint64_t>(config.engine.max_in_flight) +
                         static_cast<uint64_t>(config.engine.pending_depth);
  MemoryEstimate e;
  e.bytes =
      pixels *
      (MemoryEstimate::kFixedBytesPerPixel + slots * MemoryEstimate::kSlotBytesPerPixel +
       static_cast<uint64_t>(std::max(record_backlog, 0)) * MemoryEstimate::kBacklogBytesPerPixel);
  e.what = "cameras " + sizes + " with " + std::to_string(slots) +
           " cycle slots (engine.max_in_flight + engine.pending_depth)";
  if (record_backlog > 0) e.what += " and a recording backlog of " + std::to_string(record_backlog);
  return e;
}

void CheckMemoryLimit(const engine::RobotConfig& config, int record_backlog) {
  const MemoryEstimate e = EstimateMemory(config, record_backlog);
  const uint64_t limit = static_cast<uint64_t>(config.engine.memory_limit_mb) << 20;
  if (e.bytes > limit) {
    throw ConfigError(config.source + ": " + e.what + " need about " +
                      std::to_string((e.bytes + (1 << 20) - 1) >> 20) +
                      " MB, more than engine.memory_limit_mb " +
                      std::to_string(config.engine.memory_limit_mb) +
                      "; lower the sizes or the slots, or raise the limit");
  }
}

engine::RobotConfig LoadRobotConfig(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  if (path.empty()) {
    return ParseRobotConfig(kDefaultRobotYaml, "<embedded default robot>", overrides);
  }
  return ParseRobotConfig(ReadTextFile(path), path, overrides);
}

std::string RobotConfigYaml(const engine::RobotConfig& c) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  WriteOptions(c, true, &out);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const EmbeddedFile& preset : kEmbeddedPresets) names.push_back(preset.name);
  return names;
}

std::string PresetText(const std::string& name_or_path, std::string* source) {
  for (const EmbeddedFile& preset : kEmbeddedPresets) {
    if (name_or_path == preset.name) {
      *source = std::string("<preset ") + preset.name + ">";
      return preset.text;
    }
  }
  if (name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".yaml")) {
    *source = name_or_path;
    return ReadTextFile(name_or_path);
  }
  std::string known;
  for (const std::string& n : PresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("preset '" + name_or_path + "' is not known (built in: " + known +
                    "; or give a preset file's path)");
}

const char* DefaultSceneYaml() { return kDefaultSceneYaml; }

}  // namespace tofguard::robot
