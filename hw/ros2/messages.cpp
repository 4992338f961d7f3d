#include "hw/ros2/messages.h"

#include <bit>
#include <cstring>
#include <stdexcept>

#include "hw/ros2/message_util.h"
#include "hw/ros2/take.h"

namespace tofguard::hw::ros2 {

namespace {

const dds_topic_descriptor_t* Descriptor(MessageType type) {
  switch (type) {
    case MessageType::kImage:
      return &sensor_msgs_msg_dds__Image__desc;
    case MessageType::kScan:
      return &sensor_msgs_msg_dds__LaserScan__desc;
    case MessageType::kString:
      return &std_msgs_msg_dds__String__desc;
    case MessageType::kStatus:
      return &diagnostic_msgs_msg_dds__DiagnosticArray__desc;
    case MessageType::kPoints:
      return &sensor_msgs_msg_dds__PointCloud2__desc;
  }
  throw std::logic_error("unknown message type");
}

void Expect(MessageType have, MessageType want, const Endpoint& e) {
  if (have != want) throw std::logic_error(e.topic() + ": a message of another type");
}

std::string Text(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

int64_t HeaderNs(const std_msgs_msg_dds__Header_& h) {
  return StampNs(h.stamp_.sec_, h.stamp_.nanosec_);
}

}  // namespace

MessageWriter::MessageWriter(const Participant& participant, MessageType type,
                             const std::string& ros_topic, const Ros2Qos& qos)
    : type_(type),
      endpoint_(std::make_unique<Endpoint>(participant, Descriptor(type), ros_topic, qos,
                                           Endpoint::Kind::kWriter)) {}

MessageWriter::~MessageWriter() = default;

void MessageWriter::Write(const ImageMessage& m) {
  Expect(type_, MessageType::kImage, *endpoint_);
  const int depth = m.image.depth();
  if (m.image.channels() != 1 || (depth != CV_32F && depth != CV_8U) || !m.image.isContinuous()) {
    throw std::logic_error(endpoint_->topic() + ": only continuous 32FC1 and mono8 images");
  }
  static const std::string k32FC1 = "32FC1";
  static const std::string kMono8 = "mono8";
  sensor_msgs_msg_dds__Image_ msg{};
  SetHeader(&msg.header_, m.stamp_ns, m.frame_id);
  msg.height_ = static_cast<uint32_t>(m.image.rows);
  msg.width_ = static_cast<uint32_t>(m.image.cols);
  msg.encoding_ = Borrow(depth == CV_32F ? k32FC1 : kMono8);
  msg.is_bigendian_ = std::endian::native == std::endian::big;
  msg.step_ = static_cast<uint32_t>(m.image.cols * m.image.elemSize());
  BorrowSeq(&msg.data_, m.image.data, m.image.total() * m.image.elemSize());
  ros2::Write(*endpoint_, &msg);
}

void MessageWriter::Write(const ScanMessage& m) {
  Expect(type_, MessageType::kScan, *endpoint_);
  sensor_msgs_msg_dds__LaserScan_ msg{};
  SetHeader(&msg.header_, m.stamp_ns, m.frame_id);
  const size_t n = m.ranges_m.size();
  msg.angle_min_ = m.angle_min_rad;
  msg.angle_increment_ = m.angle_increment_rad;
  msg.angle_max_ = m.angle_min_rad + m.angle_increment_rad * static_cast<float>(n > 0 ? n - 1 : 0);
  msg.scan_time_ = m.scan_time_s;
  msg.range_min_ = m.range_min_m;
  msg.range_max_ = m.range_max_m;
  BorrowSeq(&msg.ranges_, m.ranges_m.data(), n);
  BorrowSeq(&msg.intensities_, m.intensities.data(), m.intensities.size());
  ros2::Write(*endpoint_, &msg);
}

void MessageWriter::Write(const std::string& data) {
  Expect(type_, MessageType::kString, *endpoint_);
  std_msgs_msg_dds__String_ msg{};
  msg.data_ = Borrow(data);
  ros2::Write(*endpoint_, &msg);
}

void MessageWriter::Write(const StatusMessage& m) {
  Expect(type_, MessageType::kStatus, *endpoint_);
  std::vector<diagnostic_msgs_msg_dds__KeyValue_> values;
  values.reserve(m.values.size());
  for (const auto& [key, value] : m.values) values.push_back({Borrow(key), Borrow(value)});
  static const std::string kNone;
  diagnostic_msgs_msg_dds__DiagnosticStatus_ status{};
  status.level_ = m.level;
  status.name_ = Borrow(m.name);
  status.message_ = Borrow(m.message);
  status.hardware_id_ = Borrow(kNone);
  BorrowSeq(&status.values_, values.data(), values.size());
  diagnostic_msgs_msg_dds__DiagnosticArray_ msg{};
  SetHeader(&msg.header_, m.stamp_ns, kNone);
  BorrowSeq(&msg.status_, &status, 1);
  ros2::Write(*endpoint_, &msg);
}

void MessageWriter::Write(const PointsMessage& m) {
  Expect(type_, MessageType::kPoints, *endpoint_);
  constexpr uint8_t kFloat32 = 7;  // sensor_msgs/PointField datatypes
  constexpr uint8_t kUint8 = 2;
  constexpr uint32_t kPointStep = 16;
  static const std::string kNames[5] = {"x", "y", "z", "class", "camera"};
  sensor_msgs_msg_dds__PointField_ fields[5]{};
  const uint32_t offsets[5] = {0, 4, 8, 12, 13};
  const uint8_t types[5] = {kFloat32, kFloat32, kFloat32, kUint8, kUint8};
  for (int i = 0; i < 5; ++i) {
    fields[i].name_ = Borrow(kNames[i]);
    fields[i].offset_ = offsets[i];
    fields[i].datatype_ = types[i];
    fields[i].count_ = 1;
  }
  bytes_.assign(m.points.size() * kPointStep, 0);
  for (size_t i = 0; i < m.points.size(); ++i) {
    uint8_t* p = bytes_.data() + i * kPointStep;
    std::memcpy(p + 0, &m.points[i].x, 4);
    std::memcpy(p + 4, &m.points[i].y, 4);
    std::memcpy(p + 8, &m.points[i].z, 4);
    p[12] = m.points[i].pixel_class;
    p[13] = m.points[i].camera;
  }
  sensor_msgs_msg_dds__PointCloud2_ msg{};
  SetHeader(&msg.header_, m.stamp_ns, m.frame_id);
  msg.height_ = 1;
  msg.width_ = static_cast<uint32_t>(m.points.size());
  BorrowSeq(&msg.fields_, fields, 5);
  msg.is_bigendian_ = std::endian::native == std::endian::big;
  msg.point_step_ = kPointStep;
  msg.row_step_ = kPointStep * msg.width_;
  BorrowSeq(&msg.data_, bytes_.data(), bytes_.size());
  msg.is_dense_ = true;
  ros2::Write(*endpoint_, &msg);
}

MessageReader::MessageReader(const Participant& participant, MessageType type,
                             const std::string& ros_topic, const Ros2Qos& qos)
    : type_(type),
      endpoint_(std::make_unique<Endpoint>(participant, Descriptor(type), ros_topic, qos,
                                           Endpoint::Kind::kReader)) {}

MessageReader::~MessageReader() = default;

int MessageReader::Take(const std::function<void(ImageMessage&&)>& f) {
  Expect(type_, MessageType::kImage, *endpoint_);
  int handed = 0;
  TakeEach<sensor_msgs_msg_dds__Image_>(
      endpoint_->handle(), [&](const sensor_msgs_msg_dds__Image_& msg) {
        const std::string encoding = Text(msg.encoding_);
        const int type = encoding == "32FC1" ? CV_32FC1 : (encoding == "mono8" ? CV_8UC1 : -1);
        const size_t elem = type == CV_32FC1 ? 4 : 1;
        const bool native = (msg.is_bigendian_ != 0) == (std::endian::native == std::endian::big);
        if (type < 0 || (elem > 1 && !native) || msg.width_ == 0 || msg.height_ == 0 ||
            msg.width_ > 16384 || msg.height_ > 16384 || msg.step_ < msg.width_ * elem ||
            msg.data_._length < static_cast<uint64_t>(msg.step_) * msg.height_) {
          ++refused_;
          return;
        }
        ImageMessage m;
        m.stamp_ns = HeaderNs(msg.header_);
        m.frame_id = Text(msg.header_.frame_id_);
        m.image.create(static_cast<int>(msg.height_), static_cast<int>(msg.width_), type);
        for (uint32_t row = 0; row < msg.height_; ++row) {
          std::memcpy(m.image.ptr(static_cast<int>(row)), msg.data_._buffer + row * msg.step_,
                      msg.width_ * elem);
        }
        f(std::move(m));
        ++handed;
      });
  return handed;
}

int MessageReader::Take(const std::function<void(ScanMessage&&)>& f) {
  Expect(type_, MessageType::kScan, *endpoint_);
  int handed = 0;
  TakeEach<sensor_msgs_msg_dds__LaserScan_>(
      endpoint_->handle(), [&](const sensor_msgs_msg_dds__LaserScan_& msg) {
        ScanMessage m;
        m.stamp_ns = HeaderNs(msg.header_);
        m.frame_id = Text(msg.header_.frame_id_);
        m.angle_min_rad = msg.angle_min_;
        m.angle_increment_rad = msg.angle_increment_;
        m.range_min_m = msg.range_min_;
        m.range_max_m = msg.range_max_;
        m.scan_time_s = msg.scan_time_;
        m.ranges_m.assign(msg.ranges_._buffer, msg.ranges_._buffer + msg.ranges_._length);
        m.intensities.assign(msg.intensities_._buffer,
                             msg.intensities_._buffer + msg.intensities_._length);
        f(std::move(m));
        ++handed;
      });
  return handed;
}

int MessageReader::Take(const std::function<void(std::string&&)>& f) {
  Expect(type_, MessageType::kString, *endpoint_);
  int handed = 0;
  TakeEach<std_msgs_msg_dds__String_>(endpoint_->handle(),
                                      [&](const std_msgs_msg_dds__String_& msg) {
                                        f(Text(msg.data_));
                                        ++handed;
                                      });
  return handed;
}

int MessageReader::Take(const std::function<void(StatusMessage&&)>& f) {
  Expect(type_, MessageType::kStatus, *endpoint_);
  int handed = 0;
  TakeEach<diagnostic_msgs_msg_dds__DiagnosticArray_>(
      endpoint_->handle(), [&](const diagnostic_msgs_msg_dds__DiagnosticArray_& msg) {
        if (msg.status_._length != 1) {
          ++refused_;
          return;
        }
        const diagnostic_msgs_msg_dds__DiagnosticStatus_& s = msg.status_._buffer[0];
        StatusMessage m;
        m.stamp_ns = HeaderNs(msg.header_);
        m.level = s.level_;
        m.name = Text(s.name_);
        m.message = Text(s.message_);
        for (uint32_t i = 0; i < s.values_._length; ++i) {
          m.values.emplace_back(Text(s.values_._buffer[i].key_), Text(s.values_._buffer[i].value_));
        }
        f(std::move(m));
        ++handed;
      });
  return handed;
}

int MessageReader::Take(const std::function<void(PointsMessage&&)>& f) {
  Expect(type_, MessageType::kPoints, *endpoint_);
  int handed = 0;
  TakeEach<sensor_msgs_msg_dds__PointCloud2_>(
      endpoint_->handle(), [&](const sensor_msgs_msg_dds__PointCloud2_& msg) {
        const bool native = (msg.is_bigendian_ != 0) == (std::endian::native == std::endian::big);
        const uint64_t bytes = static_cast<uint64_t>(msg.width_) * msg.height_ * 16;
        if (!native || msg.point_step_ != 16 || msg.fields_._length != 5 ||
            msg.data_._length < bytes) {
          ++refused_;
          return;
        }
        PointsMessage m;
        m.stamp_ns = HeaderNs(msg.header_);
        m.frame_id = Text(msg.header_.frame_id_);
        m.points.resize(static_cast<size_t>(bytes / 16));
        for (size_t k = 0; k < m.points.size(); ++k) {
          const uint8_t* p = msg.data_._buffer + k * 16;
          std::memcpy(&m.points[k].x, p + 0, 4);
          std::memcpy(&m.points[k].y, p + 4, 4);
          std::memcpy(&m.points[k].z, p + 8, 4);
          m.points[k].pixel_class = p[12];
          m.points[k].camera = p[13];
        }
        f(std::move(m));
        ++handed;
      });
  return handed;
}

}  // namespace tofguard::hw::ros2
