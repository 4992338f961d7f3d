#include "monitor/monitor_options.h"

#include "core/yaml_reader.h"

namespace tofguard::monitor {

std::string MonitorOptions::Validate() const {
  if (!(depth_max_m > depth_min_m)) return "depth_max_m must be greater than depth_min_m";
  if (!(class_opacity >= 0.0 && class_opacity <= 1.0)) return "class_opacity must be in [0, 1]";
  if (!(top_down_range_m >= 0.5 && top_down_range_m <= 50.0)) {
    return "top_down_range_m must be in [0.5, 50]";
  }
  return "";
}

MonitorOptions ParseMonitorOptions(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = ParseYaml(yaml_text, source);
  MonitorOptions o;
  if (!root || root.IsNull()) return o;
  YamlMap m(root, source, "");
  o.depth_min_m = m.Double("depth_min_m", o.depth_min_m, 0.0, 100.0);
  o.depth_max_m = m.Double("depth_max_m", o.depth_max_m, 0.01, 100.0);
  o.class_opacity = m.Double("class_opacity", o.class_opacity, 0.0, 1.0);
  o.top_down_range_m = m.Double("top_down_range_m", o.top_down_range_m, 0.5, 50.0);
  m.Finish();
  if (const std::string problem = o.Validate(); !problem.empty()) {
    throw ConfigError(source + ": " + problem);
  }
  return o;
}

MonitorOptions LoadMonitorOptions(const std::string& path) {
  if (path.empty()) return MonitorOptions();
  return ParseMonitorOptions(ReadTextFile(path), path);
}

}  // namespace tofguard::monitor
