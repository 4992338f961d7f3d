// A robot over DDS as the dashboard's input (`tofguard monitor --connect`): the robot's own
// config and cycles from its monitor stream (robot/ros2_monitor_stream.h). Read-only: the run
// controls act on an engine in this process, and there is none. A build without ROS 2 refuses.
#pragma once

#include <memory>
#include <string>

#include "monitor/dashboard.h"
#include "monitor/robot_view.h"

namespace tofguard::robot {
class RemoteRobot;
}

namespace tofguard::monitor {

struct ConnectOptions {
  int domain_id = 0;
  std::string dds_config;   // "" = CYCLONEDDS_URI, else Cyclone's defaults
  std::string robot_name;   // ros2.robot_name of the robot, "" = none
  double timeout_s = 10.0;  // for the robot's config
};

class RemoteSession {
 public:
  // Waits for the robot's config. Throws ConfigError (no robot, or no ROS 2 in this build).
  explicit RemoteSession(const ConnectOptions& options);
  ~RemoteSession();
  // Takes what arrived: the input of this frame (its snapshot valid until the next call).
  DashboardInput Input();
  const engine::RobotConfig& config() const;
  const robot::RemoteRobot& remote() const { return *remote_; }
  // Where the data comes from, for the window's title and the status line.
  const std::string& label() const { return label_; }

 private:
  std::unique_ptr<robot::RemoteRobot> remote_;
  std::unique_ptr<engine::RobotConfig> config_;  // as the view was made from
  RobotView view_;
  std::string label_;
};

}  // namespace tofguard::monitor
