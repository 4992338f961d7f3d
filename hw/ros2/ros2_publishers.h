// Writers of ROS 2 messages: tofguard's outputs (the virtual scan as sensor_msgs/LaserScan, the
// classified points as PointCloud2, nav2_msgs/SpeedLimit, diagnostic_msgs/DiagnosticArray) and,
// for a simulated robot on the bus, the sensor messages a real robot's drivers publish (Image,
// CameraInfo, LaserScan, Odometry). The messages point into the caller's buffers while they are
// written; nothing is kept. Not thread-safe: one thread per publisher.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/robot_model.h"
#include "core/types.h"
#include "hw/ros2/dds.h"
#include "hw/ros2/messages.h"
#include "hw/ros2/ros2_sensors.h"
#include "hw/ros2_options.h"

namespace tofguard::hw::ros2 {

// diagnostic_msgs/DiagnosticStatus levels.
enum class DiagnosticLevel : uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

struct DiagnosticEntry {
  DiagnosticLevel level = DiagnosticLevel::kOk;
  std::string name;     // "tofguard: camera left"
  std::string message;  // "ok", "stale", "refused: frozen", "missing"
  std::string hardware_id;
  std::vector<std::pair<std::string, std::string>> values;
};

class Ros2Outputs {
 public:
  Ros2Outputs(const Participant& participant, const Ros2Options& options);
  ~Ros2Outputs();

  // The virtual scan's ranges (range_m: never NaN, +inf only for nothing within range), in
  // `frame_id`, stamped `stamp_ns` on the sensor clock. A -inf beam (the laser's "too near to
  // measure") is sent as range_min_m: consumers drop ranges below range_min, and an obstacle
  // too near to measure must not read as free.
  void PublishScan(const VirtualScan& scan, int64_t stamp_ns, const std::string& frame_id,
                   float range_min_m, float range_max_m, float scan_time_s);
  // x, y, z float32, class and camera uint8, 16 bytes per point. No-op without a points topic.
  void PublishPoints(std::span<const CloudPoint> points, int64_t stamp_ns,
                     const std::string& frame_id);
  // Absolute m/s; at or below 0 (the fail-safe's stop) options.stop_speed_limit_mps is sent,
  // since Nav2 reads 0 as "no limit".
  void PublishSpeedLimit(double speed_mps, int64_t stamp_ns, const std::string& frame_id);
  void PublishDiagnostics(std::span<const DiagnosticEntry> entries, int64_t stamp_ns);

  // Matched subscribers of the scan topic.
  int scan_subscribers() const;
  bool has_points() const { return points_ != nullptr; }

 private:
  Ros2Options options_;
  Endpoint scan_;
  std::unique_ptr<MessageWriter> points_;
  Endpoint speed_limit_;
  Endpoint diagnostics_;
  PointsMessage cloud_;        // reused between clouds
  std::vector<float> ranges_;  // reused between scans
};

// The messages of a simulated robot's drivers: per camera its CameraInfo (from the configured
// intrinsics) and distance, amplitude and intensity as 32FC1 (distance radial, in metres), the
// laser's scan and the wheel odometry.
class Ros2SensorPublisher {
 public:
  Ros2SensorPublisher(const Participant& participant, const std::vector<CameraConfig>& cameras,
                      const Ros2Options& options);
  ~Ros2SensorPublisher();

  void PublishCamera(int camera, const TofFrame& frame, int64_t stamp_ns);
  void PublishLaser(const LaserScan& scan, const LaserConfig& laser, int64_t stamp_ns,
                    float scan_time_s);
  void PublishOdometry(const OdometrySample& odometry, const std::string& child_frame_id);
  // Waits until every writer has a subscriber, up to `timeout_s`; returns whether they all do.
  bool WaitForSubscribers(double timeout_s) const;

 private:
  struct Camera;
  std::vector<std::unique_ptr<Camera>> cameras_;
  Ros2Options options_;
  Endpoint laser_;
  std::unique_ptr<Endpoint> odometry_;
};

}  // namespace tofguard::hw::ros2
