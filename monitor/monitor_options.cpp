#include "monitor/monitor_options.h"

#include "core/yaml_reader.h"
#include "robot/option_yaml.h"

namespace tofguard::monitor {

void MonitorOptions::Describe(OptionVisitor& v) {
  v.Number("depth_min_m", depth_min_m, 0.0, 100.0, unit::kMetres, "depth of turbo's first colour");
  v.Number("depth_max_m", depth_max_m, 0.01, 100.0, unit::kMetres, "depth of turbo's last colour");
  v.Rule(depth_max_m > depth_min_m, "depth_max_m", "must be greater than depth_min_m");
  v.Number("class_opacity", class_opacity, 0.0, 1.0, unit::kNone,
           "classification over depth; 1 = the classes alone");
  v.Number("top_down_range_m", top_down_range_m, 0.5, 50.0, unit::kMetres,
           "ahead of the robot's origin in the top-down view");
  v.Enum("depth_colormap", depth_colormap, kDepthColormapNames,
         "the depth image's colours: turbo, viridis or grey");
  v.Enum("first_image", first_image, kFirstImageNames,
         "a camera panel's first image: depth or amplitude (grey)");
  v.Number("amplitude_min", amplitude_min, 1e-3, 1e6, unit::kNone,
           "amplitude shown black (raw units; log scale)");
  v.Number("amplitude_max", amplitude_max, 1e-3, 1e9, unit::kNone,
           "amplitude shown white (raw units; log scale)");
  v.Rule(amplitude_max > amplitude_min, "amplitude_max", "must be greater than amplitude_min");
}

std::string MonitorOptions::Validate() const { return ValidateOptions(*this, ""); }

MonitorOptions ParseMonitorOptions(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = ParseYaml(yaml_text, source);
  MonitorOptions o;
  if (!root || root.IsNull()) return o;
  robot::ReadOptions(YamlMap(root, source, ""), &o);
  return o;
}

MonitorOptions LoadMonitorOptions(const std::string& path) {
  if (path.empty()) return MonitorOptions();
  return ParseMonitorOptions(ReadTextFile(path), path);
}

}  // namespace tofguard::monitor
