#include "hw/ros2/ros2_sensors.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <thread>

#include "hw/camera_info.h"
#include "hw/ros2/take.h"
#include "ros2_messages.h"

namespace tofguard::hw::ros2 {

namespace {

using Image = sensor_msgs_msg_dds__Image_;
using CameraInfo = sensor_msgs_msg_dds__CameraInfo_;
using Scan = sensor_msgs_msg_dds__LaserScan_;
using Odometry = nav_msgs_msg_dds__Odometry_;

int64_t HeaderNs(const std_msgs_msg_dds__Header_& h) {
  return StampNs(h.stamp_.sec_, h.stamp_.nanosec_);
}

bool FrameIs(const std_msgs_msg_dds__Header_& h, const std::string& frame_id) {
  return h.frame_id_ != nullptr && frame_id == h.frame_id_;
}

// Whether a message stamped `stamp` may replace a source's kept input (stamped kept_ns when
// has_kept): not from the future, and newer unless the kept one is stale. Counts why not.
bool MayReplace(int64_t stamp, bool has_kept, int64_t kept_ns, const StampPolicy& stamps,
                SourceCounters* counters) {
  if (stamps.Future(stamp)) {
    counters->Refuse(Refusal::kFuture);
    return false;
  }
  if (has_kept && stamp <= kept_ns && !stamps.Expired(kept_ns)) {
    counters->superseded.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

// A source's own timeout, where it has one, decides when its kept input is stale.
StampPolicy WithTimeout(StampPolicy stamps, double timeout_s) {
  if (timeout_s > 0.0) stamps.max_age_s = timeout_s;
  return stamps;
}

// Sleeps in small steps until `ready()` or the timeout; returns ready().
template <typename Ready>
bool PollUntil(double timeout_s, Ready&& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// What one image stream holds, and how its pixels become floats.
enum class Stream { kDistance, kAmplitude, kIntensity };

template <typename T>
T Load(const uint8_t* p, bool swap) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Decodes `m` into *out (already width x height), or says why it cannot be used.
std::optional<Refusal> DecodeImage(const Image& m, Stream stream, const CameraIntrinsics& in,
                                   cv::Mat_<float>* out) {
  const std::string encoding = m.encoding_ != nullptr ? m.encoding_ : "";
  int bytes = 0;
  bool millimetres = false;
  if (encoding == "32FC1") {
    bytes = 4;
  } else if (encoding == "16UC1" || (encoding == "mono16" && stream != Stream::kDistance)) {
    bytes = 2;
    millimetres = stream == Stream::kDistance;
  } else {
    return Refusal::kEncoding;
  }
  if (static_cast<int>(m.width_) != in.width || static_cast<int>(m.height_) != in.height) {
    return Refusal::kSize;
  }
  const uint64_t row_bytes = static_cast<uint64_t>(m.width_) * bytes;
  if (m.step_ < row_bytes || m.data_._length < static_cast<uint64_t>(m.step_) * m.height_) {
    return Refusal::kSize;
  }
  constexpr bool kHostBig = std::endian::native == std::endian::big;
  const bool swap = (m.is_bigendian_ != 0) != kHostBig;
  for (int v = 0; v < in.height; ++v) {
    const uint8_t* row = m.data_._buffer + static_cast<uint64_t>(v) * m.step_;
    float* dst = (*out)[v];
    if (bytes == 4) {
      if (!swap) {
        std::memcpy(dst, row, row_bytes);
      } else {
        for (int u = 0; u < in.width; ++u) dst[u] = Load<float>(row + 4 * u, true);
      }
    } else {
      for (int u = 0; u < in.width; ++u) {
        const uint16_t raw = Load<uint16_t>(row + 2 * u, swap);
        dst[u] = millimetres ? (raw == 0 ? kNaN : raw * 0.001f) : static_cast<float>(raw);
      }
    }
    if (stream == Stream::kDistance && bytes == 4) {
      // REP 118: NaN (and 0 from some drivers) is no reading; so are the +/-inf of "too far" and
      // "too near", which a radial-distance pipeline cannot place.
      for (int u = 0; u < in.width; ++u) {
        if (!(std::isfinite(dst[u]) && dst[u] > 0.0f)) dst[u] = kNaN;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

const char* RefusalName(Refusal r) {
  switch (r) {
    case Refusal::kEncoding:
      return "encoding";
    case Refusal::kSize:
      return "size";
    case Refusal::kFrameId:
      return "frame_id";
    case Refusal::kGeometry:
      return "geometry";
    case Refusal::kCameraInfo:
      return "camera_info";
    case Refusal::kFuture:
      return "future";
  }
  return "?";
}

uint64_t SourceCounters::refused_total() const {
  uint64_t n = 0;
  for (const auto& r : refused) n += r.load(std::memory_order_relaxed);
  return n;
}

bool StampPolicy::Future(int64_t stamp_ns) const {
  return clock != nullptr &&
         stamp_ns > clock->NowNs() + static_cast<int64_t>(future_tolerance_s * 1e9);
}

bool StampPolicy::Expired(int64_t kept_stamp_ns) const {
  return clock != nullptr && kept_stamp_ns < clock->NowNs() - static_cast<int64_t>(max_age_s * 1e9);
}

int64_t StampNs(int32_t sec, uint32_t nanosec) {
  return static_cast<int64_t>(sec) * 1000000000 + static_cast<int64_t>(nanosec);
}

void SplitStamp(int64_t ns, int32_t* sec, uint32_t* nanosec) {
  int64_t s = ns / 1000000000;
  int64_t rest = ns % 1000000000;
  if (rest < 0) {
    rest += 1000000000;
    --s;
  }
  *sec = static_cast<int32_t>(s);
  *nanosec = static_cast<uint32_t>(rest);
}

// --- camera ---------------------------------------------------------------------------------

struct Ros2Camera::Impl {
  // Images of one stamp being gathered from the three streams.
  struct Pending {
    int64_t stamp_ns = 0;  // 0: free
    bool has[3] = {false, false, false};
    cv::Mat_<float> image[3];
  };
  static constexpr int kPending = 4;

  Impl(const Participant& p, const Ros2CameraTopics& t)
      : depth(p, &sensor_msgs_msg_dds__Image__desc, t.depth, t.qos, Endpoint::Kind::kReader),
        info(p, &sensor_msgs_msg_dds__CameraInfo__desc, t.camera_info, t.camera_info_qos,
             Endpoint::Kind::kReader) {
    if (!t.amplitude.empty()) {
      amplitude = std::make_unique<Endpoint>(p, &sensor_msgs_msg_dds__Image__desc, t.amplitude,
                                             t.qos, Endpoint::Kind::kReader);
    }
    if (!t.intensity.empty()) {
      intensity = std::make_unique<Endpoint>(p, &sensor_msgs_msg_dds__Image__desc, t.intensity,
                                             t.qos, Endpoint::Kind::kReader);
    }
  }

  bool Complete(const Pending& p) const {
    return p.has[0] && (p.has[1] || !amplitude) && (p.has[2] || !intensity);
  }

  Endpoint depth;
  Endpoint info;
  std::unique_ptr<Endpoint> amplitude;
  std::unique_ptr<Endpoint> intensity;
  CameraInfo connected{};  // the CameraInfo taken at Connect (sizes and matrices only)
  std::array<double, 5> connected_d{};
  bool info_changed = false;
  std::array<Pending, kPending> pending;
  // The newest complete frame, delivered until a newer one is complete.
  bool has_current = false;
  int64_t current_stamp_ns = 0;
  cv::Mat_<float> current[3];
};

Ros2Camera::Ros2Camera(const Participant& participant, const CameraConfig& config,
                       const Ros2CameraTopics& topics, const StampPolicy& stamps)
    : config_(config),
      topics_(topics),
      stamps_(WithTimeout(stamps, topics.timeout_s)),
      impl_(std::make_unique<Impl>(participant, topics)) {}

Ros2Camera::~Ros2Camera() = default;

namespace {

// The problem with a CameraInfo as this project's pinhole, or "": the one rule of
// hw/camera_info.h, plus what only the message has (binning, region of interest).
std::string IntrinsicsOf(const CameraInfo& m, CameraIntrinsics* in) {
  if (m.binning_x_ > 1 || m.binning_y_ > 1) return "binning is not supported";
  const auto& roi = m.roi_;
  if ((roi.width_ != 0 && roi.width_ != m.width_) ||
      (roi.height_ != 0 && roi.height_ != m.height_)) {
    return "a region of interest is not supported";
  }
  CameraInfoData info;
  // Beyond the size ApplyCameraInfo accepts, without wrapping into it.
  info.width = static_cast<int>(std::min<uint32_t>(m.width_, 1u << 20));
  info.height = static_cast<int>(std::min<uint32_t>(m.height_, 1u << 20));
  std::copy(std::begin(m.k_), std::end(m.k_), info.k.begin());
  info.distortion_model = m.distortion_model_ != nullptr ? m.distortion_model_ : "";
  info.d.assign(m.d_._buffer, m.d_._buffer + m.d_._length);
  return ApplyCameraInfo(info, in);
}

bool SameInfo(const CameraInfo& a, const CameraInfo& b, const std::array<double, 5>& d_a) {
  if (a.width_ != b.width_ || a.height_ != b.height_) return false;
  for (int i = 0; i < 9; ++i) {
    if (a.k_[i] != b.k_[i]) return false;
  }
  for (uint32_t i = 0; i < 5; ++i) {
    const double k = i < b.d_._length ? b.d_._buffer[i] : 0.0;
    if (k != d_a[i]) return false;
  }
  return true;
}

}  // namespace

std::string Ros2Camera::Connect(double timeout_s) {
  Impl& m = *impl_;
  std::string problem;
  bool got = false;
  PollUntil(timeout_s, [&] {
    TakeEach<CameraInfo>(m.info.handle(), [&](const CameraInfo& info) {
      counters_.received.fetch_add(1, std::memory_order_relaxed);
      if (got) return;
      if (!FrameIs(info.header_, topics_.frame_id)) {
        counters_.Refuse(Refusal::kFrameId);
        problem = std::string("CameraInfo frame_id '") +
                  (info.header_.frame_id_ ? info.header_.frame_id_ : "") + "', configured '" +
                  topics_.frame_id + "'";
        return;
      }
      CameraIntrinsics in = config_.intrinsics;
      problem = IntrinsicsOf(info, &in);
      if (!problem.empty()) return;
      m.connected_d = in.distortion;
      config_.intrinsics = in;
      std::memcpy(m.connected.k_, info.k_, sizeof info.k_);
      m.connected.width_ = info.width_;
      m.connected.height_ = info.height_;
      got = true;
    });
    return got;
  });
  const std::string where =
      "camera " + config_.name + " (" + DdsTopicName(topics_.camera_info) + ")";
  if (!got) {
    return where + ": " +
           (problem.empty() ? "no CameraInfo within " + std::to_string(timeout_s) + " s" : problem);
  }
  const CameraIntrinsics& in = config_.intrinsics;
  for (auto& p : m.pending) {
    for (auto& image : p.image) image.create(in.height, in.width);
  }
  for (auto& image : m.current) image.create(in.height, in.width);
  return "";
}

bool Ros2Camera::Acquire(uint64_t cycle, const ExposureTiming&, TofFrame* frame) {
  Impl& m = *impl_;
  const CameraIntrinsics& in = config_.intrinsics;
  if (m.current[0].empty()) return false;  // not connected
  TakeEach<CameraInfo>(m.info.handle(), [&](const CameraInfo& info) {
    counters_.received.fetch_add(1, std::memory_order_relaxed);
    // Another optics than at Connect: the pixel rays no longer fit, so the frames are refused
    // until the CameraInfo is the connected one again. Another frame is counted, not used.
    if (FrameIs(info.header_, topics_.frame_id)) {
      m.info_changed = !SameInfo(m.connected, info, m.connected_d);
    } else {
      counters_.Refuse(Refusal::kFrameId);
    }
  });
  auto take_stream = [&](const Endpoint* reader, Stream stream) {
    if (reader == nullptr) return;
    const int s = static_cast<int>(stream);
    TakeEach<Image>(reader->handle(), [&](const Image& image) {
      counters_.received.fetch_add(1, std::memory_order_relaxed);
      if (!FrameIs(image.header_, topics_.frame_id)) {
        counters_.Refuse(Refusal::kFrameId);
        return;
      }
      const int64_t stamp = HeaderNs(image.header_);
      if (!MayReplace(stamp, m.has_current, m.current_stamp_ns, stamps_, &counters_)) return;
      // Its stamp's entry, else a free one, else the oldest gives way.
      Impl::Pending* slot = nullptr;
      for (auto& p : m.pending) {
        if (p.stamp_ns == stamp) slot = &p;
      }
      if (slot == nullptr) {
        for (auto& p : m.pending) {
          if (slot == nullptr || p.stamp_ns < slot->stamp_ns) slot = &p;
        }
        if (slot->stamp_ns != 0) counters_.superseded.fetch_add(1, std::memory_order_relaxed);
        *slot = Impl::Pending{
            stamp, {false, false, false}, {slot->image[0], slot->image[1], slot->image[2]}};
      }
      if (const auto refusal = DecodeImage(image, stream, in, &slot->image[s])) {
        counters_.Refuse(*refusal);
        return;
      }
      slot->has[s] = true;
    });
  };
  take_stream(&m.depth, Stream::kDistance);
  take_stream(m.amplitude.get(), Stream::kAmplitude);
  take_stream(m.intensity.get(), Stream::kIntensity);

  // The newest complete entry becomes the current frame; the entries before it are done.
  Impl::Pending* newest = nullptr;
  for (auto& p : m.pending) {
    if (p.stamp_ns != 0 && m.Complete(p) && (newest == nullptr || p.stamp_ns > newest->stamp_ns)) {
      newest = &p;
    }
  }
  if (newest != nullptr && m.has_current && newest->stamp_ns <= m.current_stamp_ns &&
      !stamps_.Expired(m.current_stamp_ns)) {
    newest = nullptr;  // (a set completed late, older than the one delivered)
  }
  if (newest != nullptr) {
    const int64_t stamp = newest->stamp_ns;
    for (int s = 0; s < 3; ++s) {
      if (newest->has[s]) newest->image[s].copyTo(m.current[s]);
    }
    if (!m.amplitude) m.current[1].setTo(1.0f);  // no amplitude: every finite pixel reliable
    if (!m.intensity) {
      if (m.amplitude) {
        m.current[1].copyTo(m.current[2]);  // no ambient light in eq. 4.2
      } else {
        m.current[2].setTo(0.0f);
      }
    }
    for (auto& p : m.pending) {
      if (p.stamp_ns != 0 && p.stamp_ns <= stamp) {
        if (&p != newest) counters_.superseded.fetch_add(1, std::memory_order_relaxed);
        p.stamp_ns = 0;
      }
    }
    m.has_current = true;
    m.current_stamp_ns = stamp;
    counters_.last_stamp_ns.store(stamp, std::memory_order_relaxed);
  }
  if (m.info_changed) {
    counters_.Refuse(Refusal::kCameraInfo);
    return false;
  }
  if (!m.has_current) return false;
  frame->sensor_id = config_.sensor_id;
  frame->cycle = cycle;
  frame->trigger_ns = m.current_stamp_ns;
  frame->exposure_start_ns = m.current_stamp_ns;
  frame->exposure_end_ns = m.current_stamp_ns;
  frame->ready_ns = m.current_stamp_ns;
  frame->integration_s = config_.integration_s;
  frame->flags = 0;
  m.current[0].copyTo(frame->distance_m);
  m.current[1].copyTo(frame->amplitude);
  m.current[2].copyTo(frame->intensity);
  counters_.delivered.fetch_add(1, std::memory_order_relaxed);
  return true;
}

// --- laser ----------------------------------------------------------------------------------

struct Ros2Laser::Impl {
  Impl(const Participant& p, const Ros2Topic& t)
      : reader(p, &sensor_msgs_msg_dds__LaserScan__desc, t.topic, t.qos, Endpoint::Kind::kReader) {}
  // Makes `s` (of the laser's geometry) the scan the next cycle takes.
  void Keep(const Scan& s) {
    const float range_min = std::isfinite(s.range_min_) ? s.range_min_ : 0.0f;
    current.resize(s.ranges_._length);
    for (uint32_t i = 0; i < s.ranges_._length; ++i) {
      const float r = s.ranges_._buffer[i];
      // Below range_min is no measurement (REP 117 reports "too near" as -inf, which is kept).
      current[i] = std::isfinite(r) && r < range_min ? kNaN : r;
    }
    has_current = true;
    current_taken = false;
    current_stamp_ns = HeaderNs(s.header_);
  }

  Endpoint reader;
  bool has_current = false;
  bool current_taken = false;  // a cycle took the current scan
  int64_t current_stamp_ns = 0;
  std::vector<float> current;
};

Ros2Laser::Ros2Laser(const Participant& participant, const LaserConfig& config,
                     const Ros2Topic& topic, const std::string& frame_id, const StampPolicy& stamps,
                     double timeout_s)
    : config_(config),
      frame_id_(frame_id),
      timeout_s_(timeout_s),
      stamps_(WithTimeout(stamps, timeout_s)),
      impl_(std::make_unique<Impl>(participant, topic)) {}

Ros2Laser::~Ros2Laser() = default;

std::string Ros2Laser::Connect(double timeout_s) {
  std::string problem;
  bool got = false;
  PollUntil(timeout_s, [&] {
    TakeEach<Scan>(impl_->reader.handle(), [&](const Scan& s) {
      counters_.received.fetch_add(1, std::memory_order_relaxed);
      if (got) return;
      if (!FrameIs(s.header_, frame_id_)) {
        counters_.Refuse(Refusal::kFrameId);
        problem = std::string("scan frame_id '") +
                  (s.header_.frame_id_ ? s.header_.frame_id_ : "") + "', configured '" + frame_id_ +
                  "'";
        return;
      }
      if (!(s.angle_increment_ > 0.0f) || !std::isfinite(s.angle_min_) || s.ranges_._length == 0 ||
          !(s.range_max_ > 0.0f) || !std::isfinite(s.range_max_) ||
          s.angle_increment_ * (s.ranges_._length - 1) > 2.0 * M_PI + 1e-3) {
        problem =
            "scan geometry unusable (needs beams, a positive, counter-clockwise increment "
            "over at most one turn and a finite range_max)";
        return;
      }
      config_.first_angle_rad = s.angle_min_;
      config_.angle_step_rad = s.angle_increment_;
      config_.beams = static_cast<int>(s.ranges_._length);
      config_.max_range_m = s.range_max_;
      // The first cycle may use its ranges, unless it is stamped in the future: kept, it would
      // hide every scan until its stamp came (its geometry still counts).
      if (MayReplace(HeaderNs(s.header_), false, 0, stamps_, &counters_)) impl_->Keep(s);
      got = true;
    });
    return got;
  });
  if (!got) {
    return "laser (" + impl_->reader.topic() + "): " +
           (problem.empty() ? "no scan within " + std::to_string(timeout_s) + " s" : problem);
  }
  if (impl_->has_current) {
    counters_.last_stamp_ns.store(impl_->current_stamp_ns, std::memory_order_relaxed);
  }
  return "";
}

bool Ros2Laser::Acquire(uint64_t cycle, int64_t, LaserScan* scan) {
  Impl& m = *impl_;
  TakeEach<Scan>(m.reader.handle(), [&](const Scan& s) {
    counters_.received.fetch_add(1, std::memory_order_relaxed);
    if (!FrameIs(s.header_, frame_id_)) {
      counters_.Refuse(Refusal::kFrameId);
      return;
    }
    if (static_cast<int>(s.ranges_._length) != config_.beams ||
        s.angle_min_ != static_cast<float>(config_.first_angle_rad) ||
        s.angle_increment_ != static_cast<float>(config_.angle_step_rad)) {
      counters_.Refuse(Refusal::kGeometry);
      return;
    }
    const int64_t stamp = HeaderNs(s.header_);
    if (!MayReplace(stamp, m.has_current, m.current_stamp_ns, stamps_, &counters_)) return;
    if (m.has_current && !m.current_taken)
      counters_.superseded.fetch_add(1, std::memory_order_relaxed);
    m.Keep(s);
    counters_.last_stamp_ns.store(stamp, std::memory_order_relaxed);
  });
  if (!m.has_current) return false;
  scan->cycle = cycle;
  scan->stamp_ns = m.current_stamp_ns;
  scan->angle_min_rad = static_cast<float>(config_.first_angle_rad);
  scan->angle_increment_rad = static_cast<float>(config_.angle_step_rad);
  scan->range_max_m = static_cast<float>(config_.max_range_m);
  scan->ranges_m.assign(m.current.begin(), m.current.end());
  m.current_taken = true;
  counters_.delivered.fetch_add(1, std::memory_order_relaxed);
  return true;
}

// --- odometry -------------------------------------------------------------------------------

struct Ros2Odometry::Impl {
  Impl(const Participant& p, const Ros2Topic& t)
      : reader(p, &nav_msgs_msg_dds__Odometry__desc, t.topic, t.qos, Endpoint::Kind::kReader) {}
  Endpoint reader;
};

Ros2Odometry::Ros2Odometry(const Participant& participant, const Ros2Topic& topic,
                           const std::string& frame_id, const StampPolicy& stamps, double timeout_s)
    : frame_id_(frame_id),
      stamps_(WithTimeout(stamps, timeout_s)),
      impl_(std::make_unique<Impl>(participant, topic)) {}

Ros2Odometry::~Ros2Odometry() = default;

bool Ros2Odometry::Read(uint64_t, int64_t, OdometryPose* pose) {
  const OdometrySample s = Poll();
  *pose = OdometryPose{s.valid, s.stamp_ns, s.x_m, s.y_m, s.yaw_rad};
  return s.valid;
}

OdometrySample Ros2Odometry::Poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  TakeEach<Odometry>(impl_->reader.handle(), [&](const Odometry& o) {
    counters_.received.fetch_add(1, std::memory_order_relaxed);
    if (!FrameIs(o.header_, frame_id_)) {
      counters_.Refuse(Refusal::kFrameId);
      return;
    }
    const int64_t stamp = HeaderNs(o.header_);
    if (!MayReplace(stamp, newest_.valid, newest_.stamp_ns, stamps_, &counters_)) return;
    const auto& q = o.pose_.pose_.orientation_;
    newest_.valid = true;
    newest_.stamp_ns = stamp;
    newest_.x_m = o.pose_.pose_.position_.x_;
    newest_.y_m = o.pose_.pose_.position_.y_;
    newest_.yaw_rad =
        std::atan2(2.0 * (q.w_ * q.z_ + q.x_ * q.y_), 1.0 - 2.0 * (q.y_ * q.y_ + q.z_ * q.z_));
    newest_.vx_mps = o.twist_.twist_.linear_.x_;
    newest_.wz_radps = o.twist_.twist_.angular_.z_;
    counters_.last_stamp_ns.store(stamp, std::memory_order_relaxed);
  });
  if (newest_.valid) counters_.delivered.fetch_add(1, std::memory_order_relaxed);
  return newest_;
}

}  // namespace tofguard::hw::ros2
