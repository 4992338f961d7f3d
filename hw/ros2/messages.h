// Plain C++ forms of the ROS 2 messages the remote monitor stream is made of (sensor_msgs/Image,
// sensor_msgs/LaserScan, std_msgs/String, diagnostic_msgs/DiagnosticArray), and a writer and a
// reader of one topic of one of them. The idlc types stay inside hw/ros2's sources; these copy
// in and out of them.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "hw/ros2/dds.h"
#include "hw/ros2_options.h"

namespace tofguard::hw::ros2 {

// sensor_msgs/Image: 32FC1 (CV_32F) or mono8 (CV_8U), one channel.
struct ImageMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  cv::Mat image;
};

// sensor_msgs/LaserScan.
struct ScanMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  float angle_min_rad = 0.0f;
  float angle_increment_rad = 0.0f;
  float range_min_m = 0.0f;
  float range_max_m = 0.0f;
  float scan_time_s = 0.0f;
  std::vector<float> ranges_m;
  std::vector<float> intensities;
};

// One point of a classified cloud: metres in the message's frame.
struct CloudPoint {
  float x = 0.0f, y = 0.0f, z = 0.0f;
  uint8_t pixel_class = 0;  // PixelClass: kObstacle or kNegative (a drop's edge)
  uint8_t camera = 0;       // index in the config's cameras
};

// sensor_msgs/PointCloud2 of CloudPoints: x, y, z float32, class and camera uint8, 16 bytes a
// point, one row.
struct PointsMessage {
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::vector<CloudPoint> points;
};

// diagnostic_msgs/DiagnosticArray with one status.
struct StatusMessage {
  int64_t stamp_ns = 0;
  uint8_t level = 0;  // DiagnosticStatus: 0 OK, 1 WARN, 2 ERROR, 3 STALE
  std::string name;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

enum class MessageType { kImage, kScan, kString, kStatus, kPoints };

class MessageWriter {
 public:
  // Throws std::runtime_error naming the topic.
  MessageWriter(const Participant& participant, MessageType type, const std::string& ros_topic,
                const Ros2Qos& qos);
  ~MessageWriter();
  // Each throws std::runtime_error naming the topic when DDS refuses the write, and
  // std::logic_error for a message of another type than the writer's.
  void Write(const ImageMessage& m);
  void Write(const ScanMessage& m);
  void Write(const std::string& data);
  void Write(const StatusMessage& m);
  void Write(const PointsMessage& m);
  const Endpoint& endpoint() const { return *endpoint_; }

 private:
  MessageType type_;
  std::unique_ptr<Endpoint> endpoint_;
  std::vector<uint8_t> bytes_;  // a cloud's, reused
};

class MessageReader {
 public:
  MessageReader(const Participant& participant, MessageType type, const std::string& ros_topic,
                const Ros2Qos& qos);
  ~MessageReader();
  // Take every sample that arrived, oldest first; a message that cannot be read (an image of
  // another encoding or data shorter than its size) is counted in refused() and skipped.
  // Return how many were handed on.
  int Take(const std::function<void(ImageMessage&&)>& f);
  int Take(const std::function<void(ScanMessage&&)>& f);
  int Take(const std::function<void(std::string&&)>& f);
  int Take(const std::function<void(StatusMessage&&)>& f);
  // Clouds of any other layout than PointsMessage's are refused.
  int Take(const std::function<void(PointsMessage&&)>& f);
  uint64_t refused() const { return refused_; }
  const Endpoint& endpoint() const { return *endpoint_; }

 private:
  MessageType type_;
  std::unique_ptr<Endpoint> endpoint_;
  uint64_t refused_ = 0;
};

}  // namespace tofguard::hw::ros2
