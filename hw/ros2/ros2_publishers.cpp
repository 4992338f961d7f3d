#include "hw/ros2/ros2_publishers.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "hw/ros2/message_util.h"

namespace tofguard::hw::ros2 {

Ros2Outputs::Ros2Outputs(const Participant& participant, const Ros2Options& options)
    : options_(options),
      scan_(participant, &sensor_msgs_msg_dds__LaserScan__desc, options.scan.topic,
            options.scan.qos, Endpoint::Kind::kWriter),
      speed_limit_(participant, &nav2_msgs_msg_dds__SpeedLimit__desc, options.speed_limit.topic,
                   options.speed_limit.qos, Endpoint::Kind::kWriter),
      diagnostics_(participant, &diagnostic_msgs_msg_dds__DiagnosticArray__desc,
                   options.diagnostics.topic, options.diagnostics.qos, Endpoint::Kind::kWriter) {
  if (!options.points.topic.empty()) {
    points_ = std::make_unique<MessageWriter>(participant, MessageType::kPoints,
                                              options.points.topic, options.points.qos);
  }
}

Ros2Outputs::~Ros2Outputs() = default;

int Ros2Outputs::scan_subscribers() const { return scan_.matched(); }

void Ros2Outputs::PublishScan(const VirtualScan& scan, int64_t stamp_ns,
                              const std::string& frame_id, float range_min_m, float range_max_m,
                              float scan_time_s) {
  sensor_msgs_msg_dds__LaserScan_ m{};
  SetHeader(&m.header_, stamp_ns, frame_id);
  const size_t n = scan.range_m.size();
  m.angle_min_ = scan.angle_min_rad;
  m.angle_increment_ = scan.angle_increment_rad;
  m.angle_max_ =
      scan.angle_min_rad + scan.angle_increment_rad * static_cast<float>(n > 0 ? n - 1 : 0);
  m.time_increment_ = 0.0f;
  m.scan_time_ = scan_time_s;
  m.range_min_ = range_min_m;
  m.range_max_ = range_max_m;
  ranges_.assign(scan.range_m.begin(), scan.range_m.end());
  for (float& r : ranges_) {
    if (r == -std::numeric_limits<float>::infinity()) r = range_min_m;
  }
  BorrowSeq(&m.ranges_, ranges_.data(), n);
  BorrowSeq(&m.intensities_, static_cast<const float*>(nullptr), 0);
  Write(scan_, &m);
}

void Ros2Outputs::PublishPoints(std::span<const CloudPoint> points, int64_t stamp_ns,
                                const std::string& frame_id) {
  if (!points_) return;
  cloud_.stamp_ns = stamp_ns;
  cloud_.frame_id = frame_id;
  cloud_.points.assign(points.begin(), points.end());
  points_->Write(cloud_);
}

void Ros2Outputs::PublishSpeedLimit(double speed_mps, int64_t stamp_ns,
                                    const std::string& frame_id) {
  nav2_msgs_msg_dds__SpeedLimit_ m{};
  SetHeader(&m.header_, stamp_ns, frame_id);
  m.percentage_ = false;
  m.speed_limit_ = speed_mps > 0.0 ? speed_mps : options_.stop_speed_limit_mps;
  Write(speed_limit_, &m);
}

void Ros2Outputs::PublishDiagnostics(std::span<const DiagnosticEntry> entries, int64_t stamp_ns) {
  std::vector<diagnostic_msgs_msg_dds__DiagnosticStatus_> status(entries.size());
  std::vector<std::vector<diagnostic_msgs_msg_dds__KeyValue_>> values(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    const DiagnosticEntry& e = entries[i];
    status[i].level_ = static_cast<uint8_t>(e.level);
    status[i].name_ = Borrow(e.name);
    status[i].message_ = Borrow(e.message);
    status[i].hardware_id_ = Borrow(e.hardware_id);
    for (const auto& [key, value] : e.values) {
      values[i].push_back({Borrow(key), Borrow(value)});
    }
    BorrowSeq(&status[i].values_, values[i].data(), values[i].size());
  }
  static const std::string kNoFrame;
  diagnostic_msgs_msg_dds__DiagnosticArray_ m{};
  SetHeader(&m.header_, stamp_ns, kNoFrame);
  BorrowSeq(&m.status_, status.data(), status.size());
  Write(diagnostics_, &m);
}

// --- a simulated robot's drivers ------------------------------------------------------------

struct Ros2SensorPublisher::Camera {
  Camera(const Participant& p, const CameraConfig& c, const Ros2CameraTopics& t)
      : config(c),
        topics(t),
        depth(p, &sensor_msgs_msg_dds__Image__desc, t.depth, t.qos, Endpoint::Kind::kWriter),
        info(p, &sensor_msgs_msg_dds__CameraInfo__desc, t.camera_info, t.qos,
             Endpoint::Kind::kWriter) {
    if (!t.amplitude.empty()) {
      amplitude = std::make_unique<Endpoint>(p, &sensor_msgs_msg_dds__Image__desc, t.amplitude,
                                             t.qos, Endpoint::Kind::kWriter);
    }
    if (!t.intensity.empty()) {
      intensity = std::make_unique<Endpoint>(p, &sensor_msgs_msg_dds__Image__desc, t.intensity,
                                             t.qos, Endpoint::Kind::kWriter);
    }
  }
  CameraConfig config;
  Ros2CameraTopics topics;
  Endpoint depth;
  Endpoint info;
  std::unique_ptr<Endpoint> amplitude;
  std::unique_ptr<Endpoint> intensity;
};

Ros2SensorPublisher::Ros2SensorPublisher(const Participant& participant,
                                         const std::vector<CameraConfig>& cameras,
                                         const Ros2Options& options)
    : options_(options),
      laser_(participant, &sensor_msgs_msg_dds__LaserScan__desc, options.laser.topic,
             options.laser.qos, Endpoint::Kind::kWriter) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    cameras_.push_back(std::make_unique<Camera>(participant, cameras[i],
                                                options.CameraTopics(i, cameras[i].name)));
  }
  if (!options.odometry.topic.empty()) {
    odometry_ = std::make_unique<Endpoint>(participant, &nav_msgs_msg_dds__Odometry__desc,
                                           options.odometry.topic, options.odometry.qos,
                                           Endpoint::Kind::kWriter);
  }
}

Ros2SensorPublisher::~Ros2SensorPublisher() = default;

bool Ros2SensorPublisher::WaitForSubscribers(double timeout_s) const {
  std::vector<const Endpoint*> all{&laser_};
  for (const auto& c : cameras_) {
    all.push_back(&c->depth);
    all.push_back(&c->info);
    if (c->amplitude) all.push_back(c->amplitude.get());
    if (c->intensity) all.push_back(c->intensity.get());
  }
  for (const Endpoint* e : all) {
    if (!e->WaitForMatch(timeout_s)) return false;
  }
  return true;
}

void Ros2SensorPublisher::PublishCamera(int camera, const TofFrame& frame, int64_t stamp_ns) {
  Camera& c = *cameras_.at(static_cast<size_t>(camera));
  const CameraIntrinsics& in = c.config.intrinsics;
  sensor_msgs_msg_dds__CameraInfo_ info{};
  SetHeader(&info.header_, stamp_ns, c.topics.frame_id);
  info.height_ = static_cast<uint32_t>(in.height);
  info.width_ = static_cast<uint32_t>(in.width);
  static const std::string kPlumbBob = "plumb_bob";
  info.distortion_model_ = Borrow(kPlumbBob);
  BorrowSeq(&info.d_, in.distortion.data(), in.distortion.size());
  const double k[9] = {in.fx(), 0.0, in.cx(), 0.0, in.fy(), in.cy(), 0.0, 0.0, 1.0};
  std::memcpy(info.k_, k, sizeof k);
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::memcpy(info.r_, r, sizeof r);
  const double p[12] = {in.fx(), 0.0, in.cx(), 0.0, 0.0, in.fy(), in.cy(), 0.0, 0.0, 0.0, 1.0, 0.0};
  std::memcpy(info.p_, p, sizeof p);
  Write(c.info, &info);

  static const std::string k32FC1 = "32FC1";
  auto image = [&](const Endpoint* writer, const cv::Mat_<float>& pixels) {
    if (writer == nullptr) return;
    CV_Assert(pixels.isContinuous() && pixels.rows == in.height && pixels.cols == in.width);
    sensor_msgs_msg_dds__Image_ m{};
    SetHeader(&m.header_, stamp_ns, c.topics.frame_id);
    m.height_ = static_cast<uint32_t>(in.height);
    m.width_ = static_cast<uint32_t>(in.width);
    m.encoding_ = Borrow(k32FC1);
    m.is_bigendian_ = std::endian::native == std::endian::big;
    m.step_ = static_cast<uint32_t>(4 * in.width);
    BorrowSeq(&m.data_, pixels.data, pixels.total() * sizeof(float));
    Write(*writer, &m);
  };
  image(&c.depth, frame.distance_m);
  image(c.amplitude.get(), frame.amplitude);
  image(c.intensity.get(), frame.intensity);
}

void Ros2SensorPublisher::PublishLaser(const LaserScan& scan, const LaserConfig& laser,
                                       int64_t stamp_ns, float scan_time_s) {
  sensor_msgs_msg_dds__LaserScan_ m{};
  SetHeader(&m.header_, stamp_ns, options_.laser_frame_id);
  const size_t n = scan.ranges_m.size();
  m.angle_min_ = static_cast<float>(laser.first_angle_rad);
  m.angle_increment_ = static_cast<float>(laser.angle_step_rad);
  m.angle_max_ =
      static_cast<float>(laser.first_angle_rad + laser.angle_step_rad * (n > 0 ? n - 1 : 0));
  m.scan_time_ = scan_time_s;
  m.range_min_ = 0.0f;
  m.range_max_ = static_cast<float>(laser.max_range_m);
  BorrowSeq(&m.ranges_, scan.ranges_m.data(), n);
  BorrowSeq(&m.intensities_, static_cast<const float*>(nullptr), 0);
  Write(laser_, &m);
}

void Ros2SensorPublisher::PublishOdometry(const OdometrySample& o,
                                          const std::string& child_frame_id) {
  if (!odometry_) return;
  nav_msgs_msg_dds__Odometry_ m{};
  SetHeader(&m.header_, o.stamp_ns, options_.odometry_frame_id);
  m.child_frame_id_ = Borrow(child_frame_id);
  m.pose_.pose_.position_.x_ = o.x_m;
  m.pose_.pose_.position_.y_ = o.y_m;
  m.pose_.pose_.orientation_.z_ = std::sin(0.5 * o.yaw_rad);
  m.pose_.pose_.orientation_.w_ = std::cos(0.5 * o.yaw_rad);
  m.twist_.twist_.linear_.x_ = o.vx_mps;
  m.twist_.twist_.angular_.z_ = o.wz_radps;
  Write(*odometry_, &m);
}

}  // namespace tofguard::hw::ros2
