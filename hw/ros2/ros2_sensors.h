// Real sensors on ROS 2 topics, behind the engine's sensor interfaces (hw/sensors.h): a ToF
// camera from sensor_msgs/Image (distance, amplitude, intensity) and CameraInfo, the robot's
// laser from sensor_msgs/LaserScan, and nav_msgs/Odometry. Each Acquire takes what arrived since
// the last and delivers the newest complete input (camera: the three images of one stamp), or
// the previous one again when nothing new came: the engine judges its age on the sensor clock
// (engine.max_age_s) and refuses it when stale. A message that cannot be used (wrong encoding,
// a size that disagrees with the CameraInfo, data shorter than its size, another frame_id, a
// laser whose geometry changed) is refused here and counted by reason; inputs a newer one
// replaced before any cycle took it are counted as superseded. Nothing grows with the message
// rate: the DDS readers keep the last `qos.depth` samples and the cameras pair stamps in a
// fixed ring.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "core/robot_model.h"
#include "core/types.h"
#include "hw/ros2/dds.h"
#include "hw/ros2_options.h"
#include "hw/sensors.h"

namespace tofguard::hw::ros2 {

// Why a message was not used.
enum class Refusal : uint8_t {
  kEncoding = 0,  // an image encoding tofguard does not read for that stream
  kSize,          // image size differs from the CameraInfo, or data shorter than step * height
  kFrameId,       // header.frame_id differs from the configured frame
  kGeometry,      // laser: beam count or angles differ from the first scan's
  kCameraInfo,    // camera: the CameraInfo changed since start (its frames are refused)
  kFuture,        // stamped later than now + the tolerance: it must not displace real data
};
inline constexpr int kRefusalCount = 6;
const char* RefusalName(Refusal r);  // "encoding", "size", ...

// Counters of one ROS 2 source, readable from any thread.
struct SourceCounters {
  std::atomic<uint64_t> received{0};    // messages taken from DDS
  std::atomic<uint64_t> delivered{0};   // inputs handed to the engine (repeats included)
  std::atomic<uint64_t> superseded{0};  // replaced by a newer one before any cycle took it
  std::array<std::atomic<uint64_t>, kRefusalCount> refused{};
  std::atomic<int64_t> last_stamp_ns{0};  // newest usable input's stamp

  uint64_t refused_total() const;
  void Refuse(Refusal r) { refused[static_cast<int>(r)].fetch_add(1, std::memory_order_relaxed); }
};

// How a source judges stamps on the sensor clock before keeping a message: one stamped in the
// future (beyond future_tolerance_s) is refused, else it would hide every real message until
// its time; and once the kept input is older than max_age_s, a message stamped before it is
// taken (a restarted driver, a clock stepped back) instead of being ignored for ever.
struct StampPolicy {
  const SensorClock* clock = nullptr;  // null: no checks (tests that feed stamps of their own)
  double max_age_s = 0.25;
  double future_tolerance_s = 0.05;

  bool Future(int64_t stamp_ns) const;
  bool Expired(int64_t kept_stamp_ns) const;
};

// Nanoseconds since the epoch of a ROS 2 stamp; and back.
int64_t StampNs(int32_t sec, uint32_t nanosec);
void SplitStamp(int64_t ns, int32_t* sec, uint32_t* nanosec);

class Ros2Camera final : public TofCamera {
 public:
  // `config` is the configured camera (name, mount, modulation); its intrinsics are replaced by
  // the CameraInfo's at Connect(). The participant must outlive the camera.
  Ros2Camera(const Participant& participant, const CameraConfig& config,
             const Ros2CameraTopics& topics, const StampPolicy& stamps);
  ~Ros2Camera() override;

  // Waits up to `timeout_s` for a CameraInfo with the configured frame_id and takes its size, K
  // and D (plumb_bob, or none) as this camera's intrinsics. Returns the problem, or "".
  std::string Connect(double timeout_s);

  const CameraConfig& config() const override { return config_; }
  // The camera's driver owns its exposure and rate: nothing to set from here.
  void SetIntegrationTime(double) override {}
  void SetFrameRate(double) override {}
  void SetTriggerMode(TriggerMode) override {}
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;
  double timeout_s() const override { return topics_.timeout_s; }

  const SourceCounters& counters() const { return counters_; }
  const Ros2CameraTopics& topics() const { return topics_; }

 private:
  struct Impl;
  CameraConfig config_;
  Ros2CameraTopics topics_;
  StampPolicy stamps_;
  SourceCounters counters_;
  std::unique_ptr<Impl> impl_;
};

class Ros2Laser final : public LaserScanner {
 public:
  // `timeout_s` as TofCamera::timeout_s (0: the engine's).
  Ros2Laser(const Participant& participant, const LaserConfig& config, const Ros2Topic& topic,
            const std::string& frame_id, const StampPolicy& stamps, double timeout_s = 0.0);
  ~Ros2Laser() override;

  // Waits up to `timeout_s` for a scan with the configured frame_id and takes its geometry
  // (angle_min, angle_increment, beam count, range_max) as the laser's, so that the virtual
  // scan has the laser's own beams. Returns the problem (none came, a clockwise scan), or "".
  std::string Connect(double timeout_s);

  const LaserConfig& config() const override { return config_; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override;
  double timeout_s() const override { return timeout_s_; }
  const SourceCounters& counters() const { return counters_; }

 private:
  struct Impl;
  LaserConfig config_;
  std::string frame_id_;
  double timeout_s_ = 0.0;
  StampPolicy stamps_;
  SourceCounters counters_;
  std::unique_ptr<Impl> impl_;
};

// The newest odometry of the robot, for the obstacle memory of the closed-loop drive.
struct OdometrySample {
  bool valid = false;
  int64_t stamp_ns = 0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;  // pose in the odometry frame
  double vx_mps = 0.0, wz_radps = 0.0;         // twist in the child frame
};

// nav_msgs/Odometry for the engine's obstacle memory (hw::OdometrySource) and for the
// diagnostics. Thread-safe: the engine's laser node and the output sink both poll it.
class Ros2Odometry : public OdometrySource {
 public:
  // `timeout_s` as TofCamera::timeout_s (0: stamps.max_age_s).
  Ros2Odometry(const Participant& participant, const Ros2Topic& topic, const std::string& frame_id,
               const StampPolicy& stamps, double timeout_s = 0.0);
  ~Ros2Odometry();
  // Takes what arrived and returns the newest usable sample (valid false before the first).
  OdometrySample Poll();
  // The newest usable pose, whatever `stamp_ns` (the engine checks its age against
  // timeout_s()).
  bool Read(uint64_t cycle, int64_t stamp_ns, OdometryPose* pose) override;
  double timeout_s() const override { return stamps_.max_age_s; }
  // How old a sample may be and still be used: the timeout, or the engine's max age.
  double max_age_s() const { return stamps_.max_age_s; }
  const SourceCounters& counters() const { return counters_; }

 private:
  struct Impl;
  std::string frame_id_;
  StampPolicy stamps_;
  SourceCounters counters_;
  std::mutex mutex_;  // guards newest_ and the reader's take
  OdometrySample newest_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tofguard::hw::ros2
