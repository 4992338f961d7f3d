#include "hw/ros2_options.h"

#include <cctype>

namespace tofguard::hw {

namespace {

bool ValidName(const std::string& name, bool optional) {
  return (optional && name.empty()) || !DdsTopicName(name).empty();
}

}  // namespace

std::string DdsTopicName(const std::string& ros_name) {
  std::string name = ros_name;
  if (!name.empty() && name.front() == '/') name.erase(0, 1);
  if (name.empty() || name.back() == '/') return "";
  bool token_start = true;
  for (char c : name) {
    if (c == '/') {
      if (token_start) return "";  // "//"
      token_start = true;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return "";
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) return "";
    token_start = false;
  }
  return "rt/" + name;
}

void Ros2Qos::Describe(OptionVisitor& v) {
  static const char* const kReliability[] = {"best_effort", "reliable"};
  static const char* const kDurability[] = {"volatile", "transient_local"};
  v.Enum("reliability", reliability, kReliability,
         "best_effort (ROS 2 sensor data) or reliable; a reliable reader needs a reliable writer");
  v.Enum("durability", durability, kDurability, "transient_local: late joiners get the last");
  v.Int("depth", depth, 1, 100, "", "keep-last history");
}

void Ros2Topic::Describe(OptionVisitor& v) {
  v.Text("topic", topic, "ROS 2 topic name");
  v.Section("qos", qos, true);
}

void Ros2CameraTopics::Describe(OptionVisitor& v) {
  v.Text("depth", depth, "sensor_msgs/Image distance: 32FC1 metres or 16UC1 millimetres");
  v.Rule(ValidName(depth, false), "depth", "must be a ROS 2 topic name");
  v.Text("amplitude", amplitude, "sensor_msgs/Image amplitude; \"\" = none (no dL test)");
  v.Rule(ValidName(amplitude, true), "amplitude", "must be a ROS 2 topic name or \"\"");
  v.Text("intensity", intensity, "sensor_msgs/Image intensity; \"\" = the amplitude stands in");
  v.Rule(ValidName(intensity, true), "intensity", "must be a ROS 2 topic name or \"\"");
  v.Text("camera_info", camera_info, "sensor_msgs/CameraInfo: size, K, D");
  v.Rule(ValidName(camera_info, false), "camera_info", "must be a ROS 2 topic name");
  v.Text("frame_id", frame_id, "every message's header.frame_id must be this");
  v.Rule(!frame_id.empty(), "frame_id", "must not be empty");
  v.Section("qos", qos, true);
  v.Section("camera_info_qos", camera_info_qos, true);
  v.Number("timeout_s", timeout_s, 0.0, 10.0, unit::kSeconds,
           "input older than this blocks the camera's sector; 0 = engine.max_age_s");
}

Ros2CameraTopics Ros2CameraTopics::Default(const std::string& name) {
  Ros2CameraTopics t;
  t.depth = "/" + name + "/depth/image_raw";
  t.amplitude = "/" + name + "/amplitude/image_raw";
  t.intensity = "/" + name + "/intensity/image_raw";
  t.camera_info = "/" + name + "/depth/camera_info";
  t.frame_id = name + "_optical_frame";
  return t;
}

void Ros2Options::Describe(OptionVisitor& v) {
  v.Flag("enabled", enabled, "run on ROS 2 topics instead of the simulator, and publish");
  v.Int("domain_id", domain_id, 0, 232, "", "DDS domain (ROS_DOMAIN_ID)");
  v.Text("dds_config", dds_config, "Cyclone DDS XML file; \"\" = CYCLONEDDS_URI or defaults");
  v.Number("connect_timeout_s", connect_timeout_s, 0.1, 600.0, unit::kSeconds,
           "wait at start for each CameraInfo and a first laser scan");
  v.List("cameras", cameras, 0, 4,
         "topics per camera, in the order of cameras; none: /NAME/depth/image_raw, ...");
  v.Section("laser", laser, true);
  v.Rule(ValidName(laser.topic, false), "laser", "topic must be a ROS 2 topic name");
  v.Text("laser_frame_id", laser_frame_id, "the laser's frame: its scans' and tofguard's scan");
  v.Rule(!laser_frame_id.empty(), "laser_frame_id", "must not be empty");
  v.Number("laser_timeout_s", laser_timeout_s, 0.0, 10.0, unit::kSeconds,
           "a scan older than this blocks every beam; 0 = engine.max_age_s");
  v.Section("odometry", odometry, true);
  v.Rule(ValidName(odometry.topic, true), "odometry", "topic must be a ROS 2 topic name or \"\"");
  v.Text("odometry_frame_id", odometry_frame_id, "the odometry's header.frame_id");
  v.Number("odometry_timeout_s", odometry_timeout_s, 0.0, 10.0, unit::kSeconds,
           "odometry older than this is not used; 0 = engine.max_age_s");
  v.Section("scan", scan, true);
  v.Rule(ValidName(scan.topic, false), "scan", "topic must be a ROS 2 topic name");
  v.Section("points", points, true);
  v.Rule(ValidName(points.topic, true), "points", "topic must be a ROS 2 topic name or \"\"");
  v.Section("speed_limit", speed_limit, true);
  v.Rule(ValidName(speed_limit.topic, false), "speed_limit", "topic must be a ROS 2 topic name");
  v.Section("diagnostics", diagnostics, true);
  v.Rule(ValidName(diagnostics.topic, false), "diagnostics", "topic must be a ROS 2 topic name");
  v.Number("diagnostics_period_s", diagnostics_period_s, 0.1, 60.0, unit::kSeconds,
           "DiagnosticArray period");
  v.Number("stop_speed_limit_mps", stop_speed_limit_mps, 1e-6, 0.05, unit::kNone,
           "SpeedLimit sent on a stop, m/s (Nav2 reads 0 as no limit)");
  v.Text("robot_name", robot_name, "namespace of the monitor stream's topics; \"\" = none");
  v.Rule(robot_name.empty() || !DdsTopicName(robot_name).empty(), "robot_name",
         "must be a ROS 2 name (letters, digits, _) or \"\"");
  v.Number("monitor_rate_hz", monitor_rate_hz, 0.0, 60.0, unit::kHertz,
           "publish what the monitor shows for tofguard monitor --connect; 0 = off");
  v.Int("monitor_max_pixels", monitor_max_pixels, 0, 100'000'000, "px",
        "the stream sends every n-th pixel of larger images, n the smallest that leaves at most "
        "this many; 0 = all");
}

std::string MonitorTopicPrefix(const std::string& robot_name) {
  return robot_name.empty() ? "/tofguard/monitor" : "/" + robot_name + "/tofguard/monitor";
}

Ros2CameraTopics Ros2Options::CameraTopics(size_t camera, const std::string& name) const {
  return camera < cameras.size() ? cameras[camera] : Ros2CameraTopics::Default(name);
}

}  // namespace tofguard::hw
