// The robot config's `ros2:` section: how tofguard meets a ROS 2 robot over DDS (hw/ros2/).
// Topic names are ROS 2 names ("/scan", "tofguard/scan": both "rt/scan"-style DDS topics with no
// namespace); frame ids are checked against every message, since the mounts come from this
// config and not from TF. Part of hw/ so that the config reads and validates it in every build.
#pragma once

#include <string>
#include <vector>

#include "core/options.h"

namespace tofguard::hw {

// A topic's QoS, in ROS 2's terms.
struct Ros2Qos {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
  int depth = 5;  // keep-last history

  void Describe(OptionVisitor& v);
};

struct Ros2Topic {
  std::string topic;
  Ros2Qos qos;

  void Describe(OptionVisitor& v);
};

// One ToF camera's topics, in the order of `cameras`. Amplitude and intensity are optional ("":
// not subscribed): without amplitude every finite pixel is reliable (no dL test); without
// intensity the amplitude stands in for it (no ambient light in eq. 4.2).
struct Ros2CameraTopics {
  std::string depth = "";        // sensor_msgs/Image, 32FC1 metres or 16UC1 millimetres
  std::string amplitude = "";    // sensor_msgs/Image, 32FC1, 16UC1 or mono16
  std::string intensity = "";    // sensor_msgs/Image, 32FC1, 16UC1 or mono16
  std::string camera_info = "";  // sensor_msgs/CameraInfo: size, K and D
  std::string frame_id = "";
  Ros2Qos qos;              // of the three images
  Ros2Qos camera_info_qos;  // of the CameraInfo (a driver may latch it: transient_local)
  // This camera's input older than this at a cycle is stale and its sector blocked; 0 =
  // engine.max_age_s.
  double timeout_s = 0.0;

  void Describe(OptionVisitor& v);
  // The topics a camera named `name` has when the config lists none: /NAME/depth/image_raw,
  // /NAME/amplitude/image_raw, /NAME/intensity/image_raw, /NAME/depth/camera_info, frame
  // NAME_optical_frame.
  static Ros2CameraTopics Default(const std::string& name);
};

struct Ros2Options {
  // Sensors from ROS 2 topics instead of the simulator, outputs published (`run`).
  bool enabled = false;
  int domain_id = 0;
  // A Cyclone DDS XML configuration (e.g. config/dds/cyclonedds_loopback.xml); "": Cyclone's
  // own (CYCLONEDDS_URI, else its defaults).
  std::string dds_config = "";
  // At start, each camera's CameraInfo and one laser scan are awaited this long: they give the
  // pixel geometry and the virtual scan's beams.
  double connect_timeout_s = 10.0;

  std::vector<Ros2CameraTopics> cameras;  // empty: Ros2CameraTopics::Default of each name
  Ros2Topic laser{"/scan", {}};           // sensor_msgs/LaserScan
  std::string laser_frame_id = "laser";
  double laser_timeout_s = 0.0;     // as a camera's timeout_s: then every beam is blocked
  Ros2Topic odometry{"/odom", {}};  // nav_msgs/Odometry ("": not subscribed)
  std::string odometry_frame_id = "odom";
  double odometry_timeout_s = 0.0;  // older odometry is not used (diagnostics: stale)

  // Outputs.
  Ros2Topic scan{"/tofguard/scan", {}};      // sensor_msgs/LaserScan, the virtual scan
  Ros2Topic points{"/tofguard/points", {}};  // sensor_msgs/PointCloud2 ("": not published)
  Ros2Topic speed_limit{"/speed_limit",
                        {Ros2Qos::Reliability::kReliable, Ros2Qos::Durability::kTransientLocal,
                         1}};  // nav2_msgs/SpeedLimit
  Ros2Topic diagnostics{"/diagnostics", {Ros2Qos::Reliability::kReliable, {}, 10}};
  double diagnostics_period_s = 1.0;
  // The limit published when the fail-safe stops the robot: Nav2 reads a speed_limit of 0 as
  // "no limit", so a stop is sent as this small positive speed.
  double stop_speed_limit_mps = 0.001;

  // The remote monitor's stream (robot/ros2_monitor_stream.h): what the operator's monitor shows,
  // published this many times a second under MonitorTopicPrefix(robot_name), best effort, by a
  // thread of its own; 0 = not published. Independent of `enabled`: a simulated robot can be
  // watched too.
  std::string robot_name = "";
  double monitor_rate_hz = 0.0;
  // Larger camera images go out with every n-th pixel of each row and column, the smallest n
  // that leaves at most this many, so that the engine's copy and the bandwidth stay small: 240 x
  // 180 is about what a dashboard's camera panel shows; a 224 x 172 head goes out whole, a 640 x
  // 480 one as 214 x 160. 0 = every pixel.
  int monitor_max_pixels = 240 * 180;

  void Describe(OptionVisitor& v);
  // The camera topics for camera i of `names` (the configured ones, else the defaults).
  Ros2CameraTopics CameraTopics(size_t camera, const std::string& name) const;
};

// The DDS topic of a ROS 2 topic name: "rt/" + the name without its leading "/"; "" for a name
// ROS 2 would refuse (empty, "//", a character other than letters, digits, "_" and "/", a
// trailing "/", a token starting with a digit).
std::string DdsTopicName(const std::string& ros_name);

// The ROS 2 namespace of the monitor stream of robot `robot_name`: /tofguard/monitor, or
// /NAME/tofguard/monitor.
std::string MonitorTopicPrefix(const std::string& robot_name);

}  // namespace tofguard::hw
