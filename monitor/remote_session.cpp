#include "monitor/remote_session.h"

#include "core/yaml_reader.h"
#if TOFGUARD_ROS2
#include "robot/ros2_monitor_stream.h"
#endif

namespace tofguard::monitor {

#if TOFGUARD_ROS2

RemoteSession::RemoteSession(const ConnectOptions& options)
    : remote_(std::make_unique<robot::RemoteRobot>(options.domain_id, options.dds_config,
                                                   options.robot_name, options.timeout_s)),
      config_(std::make_unique<engine::RobotConfig>(remote_->config())),
      view_(MakeRobotView(*config_)),
      label_(remote_->prefix() + " on DDS domain " + std::to_string(options.domain_id)) {}

RemoteSession::~RemoteSession() = default;

DashboardInput RemoteSession::Input() {
  const robot::CycleSnapshot& snapshot = remote_->Latest();
  // The processing options may change on the robot; the mounts and sizes do not.
  config_->processing = remote_->config().processing;
  DashboardInput in;
  in.snapshot = &snapshot;
  in.config = config_.get();
  in.robot = &view_;
  in.latency = remote_->latency();
  in.engine_dropped = remote_->engine_dropped();
  in.now_wall_ns = SteadyNowNs();
  in.engine_options = remote_->config().processing;
  in.step_names = remote_->step_names();
  in.remote = label_;
  return in;
}

const engine::RobotConfig& RemoteSession::config() const { return *config_; }

#else

}  // namespace tofguard::monitor

namespace tofguard::robot {
class RemoteRobot {};  // no DDS in this build: the session never has one
}  // namespace tofguard::robot

namespace tofguard::monitor {

RemoteSession::RemoteSession(const ConnectOptions&) {
  throw ConfigError("--connect: this tofguard is built without ROS 2 (TOFGUARD_ROS2=OFF)");
}
RemoteSession::~RemoteSession() = default;
DashboardInput RemoteSession::Input() { return {}; }
const engine::RobotConfig& RemoteSession::config() const { return *config_; }

#endif

}  // namespace tofguard::monitor
