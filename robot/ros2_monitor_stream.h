// The remote monitor's stream: a headless robot publishes what the operator's monitor shows, and
// `tofguard monitor --connect` on another process or machine shows the same dashboard from it.
// Standard ROS 2 messages under the prefix P = hw::MonitorTopicPrefix(ros2.robot_name), so that
// RViz or Foxglove show them too:
//   P/robot_config      std_msgs/String: the robot config (RobotConfigYaml), reliable and
//                       transient_local, so a monitor that connects late gets it; sent again
//                       when the engine's processing options change
//   P/CAM/depth         sensor_msgs/Image 32FC1, m: the camera's distance as read
//   P/CAM/amplitude     32FC1, and P/CAM/intensity: the raw sensor values
//   P/CAM/smoothed      32FC1, m: the smoothed distance the classification used
//   P/CAM/uncertainty   32FC1, m: the range uncertainty dL (eq. 4.2)
//   P/CAM/classes       mono8: the PixelClass of every pixel
//   P/CAM/beams         sensor_msgs/LaserScan: the camera's nearest obstacle per laser beam
//   P/scan              LaserScan: the virtual scan (-inf kept), intensity 1 on degraded beams
//   P/laser             LaserScan: the laser as scanned
//   P/tof               LaserScan: the nearest ToF obstacle per beam, intensity its camera (-1)
//   P/truth             LaserScan: the simulator's hazards (a simulated robot only)
//   P/points            sensor_msgs/PointCloud2: the obstacle and drop points, laser frame, as
//                       /tofguard/points
//   P/status            diagnostic_msgs/DiagnosticArray: one status per cycle, level OK, WARN
//                       (degraded) or ERROR (stop), the cycle's figures as key=value; written
//                       last
// Every message of a cycle is stamped with the cycle's start (CycleTiming::start_ns, sensor
// clock), which joins them again on the monitor's side. Best effort: a cycle that loses a
// message is skipped, never shown with another cycle's images.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/stats.h"
#include "engine/config.h"
#include "engine/engine.h"
#include "hw/ros2/dds.h"
#include "hw/ros2/messages.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::robot {

class StatusFields;  // a status message's key=value pairs (the .cpp)

// Publishes each snapshot it is handed. Not thread-safe: one viewer thread.
class MonitorPublisher final : public SnapshotViewer {
 public:
  // `sink` (the latency histogram) and `live` (the dropped cycles) may be null. `step_names` as
  // Engine::StepNames().
  MonitorPublisher(const hw::ros2::Participant& participant, const engine::RobotConfig& config,
                   const LatestSnapshotSink* sink, const engine::LiveStatus* live,
                   std::vector<std::string> step_names);
  ~MonitorPublisher() override;
  void View(const CycleSnapshot& snapshot) override;
  uint64_t published() const { return published_; }

 private:
  struct Camera;
  engine::RobotConfig config_;
  const LatestSnapshotSink* sink_;
  const engine::LiveStatus* live_;
  std::vector<std::string> step_names_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  std::string prefix_;  // hw::MonitorTopicPrefix of the robot
  hw::ros2::MessageWriter config_writer_;
  hw::ros2::MessageWriter scan_, laser_, tof_, truth_, status_, points_;
  // Per camera, for the points: the full image's geometry, and that of the pixels the snapshot
  // holds (CycleSnapshot::image_step) with its step.
  std::vector<PixelGeometry> full_geometry_, geometry_;
  std::vector<int> geometry_step_;
  hw::ros2::PointsMessage points_message_;
  std::string config_yaml_;  // as last sent
  // Whether `options` differ from config_'s: copied into seen_options_ and compared field by
  // field (options_fields_ and seen_fields_ point into config_.processing and seen_options_).
  bool OptionsChanged(const engine::ProcessingOptions& options);
  engine::ProcessingOptions seen_options_;
  std::vector<OptionField> options_fields_, seen_fields_;
  std::vector<std::string> step_keys_;  // "step." + the step's name
  // Reused from publish to publish, so that a publish allocates little besides DDS's own.
  hw::ros2::ScanMessage scan_message_, laser_message_, tof_message_, truth_message_;
  std::string beam_codes_;
  hw::ros2::StatusMessage status_message_;
  uint64_t published_ = 0;
};

// How often the stream's sink copies a cycle out of the engine when `hz` are published a second:
// a little more often than one is sent, never for nothing.
std::chrono::nanoseconds MonitorCopyInterval(double hz);

// The robot's side: a participant on config.ros2's domain, a snapshot sink on the engine copying
// at most ros2.monitor_rate_hz cycles a second, and a thread publishing them. The engine never
// waits for it (the sink's triple buffer); construct before Run() and destroy after it.
class MonitorStream {
 public:
  // Throws ConfigError when the DDS participant cannot be made.
  MonitorStream(const engine::RobotConfig& config, engine::Engine* engine);
  ~MonitorStream();
  uint64_t published() const;

 private:
  std::unique_ptr<hw::ros2::Participant> participant_;
  std::unique_ptr<LatestSnapshotSink> sink_;
  std::unique_ptr<MonitorPublisher> publisher_;
  std::unique_ptr<SnapshotViewerThread> thread_;
};

// For the bench's attached runs: a viewer that publishes each snapshot as MonitorStream does, on
// config.ros2's domain, with a RemoteRobot of its own subscribed (and never taking) so that
// every message is delivered to one matched reader, as when an operator is connected.
SnapshotViewerFactory MonitorStreamViewer();

// The operator's side: the robot's config, and its cycles joined from the stream.
class RemoteRobot {
 public:
  // Joins `domain_id` (dds_config as ros2.dds_config) and waits up to `timeout_s` for the robot
  // config of robot `robot_name`. Throws ConfigError: no such robot on the domain, or its config
  // does not parse.
  RemoteRobot(int domain_id, const std::string& dds_config, const std::string& robot_name,
              double timeout_s);
  ~RemoteRobot();

  const engine::RobotConfig& config() const { return config_; }
  const std::string& prefix() const { return prefix_; }
  // Takes what arrived and returns the newest cycle all of whose messages came (valid false
  // before the first). The reference stays valid and unchanged until the next call; seq grows by
  // one per cycle shown.
  const CycleSnapshot& Latest();
  // The cycle Latest() returned last, without taking anything.
  const CycleSnapshot& shown() const { return snapshot_; }
  TimingSummary latency() const { return latency_; }
  uint64_t engine_dropped() const { return engine_dropped_; }
  const std::vector<std::string>& step_names() const { return step_names_; }
  uint64_t cycles_shown() const { return snapshot_.seq; }
  // Cycles whose status came but some other message did not (lost, best effort).
  uint64_t cycles_incomplete() const { return incomplete_; }
  // Cycles refused because a message does not fit the robot (a size, a camera index), and
  // configs after the first that do not parse or name other cameras.
  uint64_t cycles_refused() const { return refused_; }
  // Steady clock of the last message of any kind, 0 = none yet.
  int64_t last_message_wall_ns() const { return last_message_wall_ns_; }

 private:
  struct Camera;
  void TakeConfig();
  enum class Assembly { kIncomplete, kRefused, kShown };
  Assembly Assemble(const hw::ros2::StatusMessage& status);
  bool WellFormed(int64_t stamp, const StatusFields& f, int cameras, bool truth) const;

  std::string prefix_;
  std::unique_ptr<hw::ros2::Participant> participant_;
  hw::ros2::MessageReader config_reader_;
  engine::RobotConfig config_;
  std::string config_yaml_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  std::unique_ptr<hw::ros2::MessageReader> scan_, laser_, tof_, truth_, status_;
  // Per topic, the messages of the last few cycles by stamp.
  std::map<int64_t, hw::ros2::ScanMessage> scans_, lasers_, tofs_, truths_;
  std::map<int64_t, hw::ros2::StatusMessage> statuses_;
  CycleSnapshot snapshot_;
  TimingSummary latency_;
  uint64_t engine_dropped_ = 0;
  std::vector<std::string> step_names_;
  uint64_t incomplete_ = 0;
  uint64_t refused_ = 0;
  int64_t last_message_wall_ns_ = 0;
};

}  // namespace tofguard::robot
