// The robot on ROS 2 (hw/ros2/): its cameras, laser and odometry as ROS 2 subscriptions, and the
// sink that publishes the virtual scan, the classified points, the speed limit and diagnostics.
// `run` with ros2.enabled uses these instead of the simulator; the engine cannot tell.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "hw/ros2/dds.h"
#include "hw/ros2/ros2_publishers.h"
#include "hw/ros2/ros2_sensors.h"

namespace tofguard::robot {

// The obstacle and drop points of a cycle, laser frame (x forward, z up from the laser), for
// PointCloud2: an obstacle pixel at its (corrected) range along its ray, a drop pixel at the floor
// point it expected (the drop's edge), nothing above `max_height_m`. `geometry` per camera.
void ClassifiedPoints(const LaserConfig& laser, std::span<const PixelGeometry> geometry,
                      double max_height_m, std::span<const bool> frame_ok,
                      std::span<const CameraResult> results,
                      std::vector<hw::ros2::CloudPoint>* out);

class Ros2Robot {
 public:
  // Subscribes to every configured topic and waits (ros2.connect_timeout_s) for each camera's
  // CameraInfo and a first laser scan; *config's camera intrinsics and laser geometry become
  // theirs, so the engine built from it has the sensors' own pixels and beams. Throws
  // ConfigError naming the topic on a timeout, a frame_id mismatch or an unusable CameraInfo.
  explicit Ros2Robot(engine::RobotConfig* config);
  ~Ros2Robot();

  engine::Sensors sensors() const;
  const hw::ros2::Participant& participant() const { return *participant_; }
  const std::vector<std::unique_ptr<hw::ros2::Ros2Camera>>& cameras() const { return cameras_; }
  const hw::ros2::Ros2Laser& laser() const { return *laser_; }
  hw::ros2::Ros2Odometry* odometry() const { return odometry_.get(); }

 private:
  hw::SystemClock clock_;
  std::unique_ptr<hw::ros2::Participant> participant_;
  std::vector<std::unique_ptr<hw::ros2::Ros2Camera>> cameras_;
  std::unique_ptr<hw::ros2::Ros2Laser> laser_;
  std::unique_ptr<hw::ros2::Ros2Odometry> odometry_;
};

// Publishes every cycle's scan (stamped with the laser's stamp of the cycle, the laser's frame),
// points and speed limit, and every ros2.diagnostics_period_s a DiagnosticArray with one status
// per source (ok / recovering / refused: reason / missing) and one for the engine (rate, drops,
// latency p99, speed). `robot` (optional) adds its sources' counters and has its odometry taken
// every cycle (for the obstacle memory to come); `live` adds the engine's counters.
class Ros2Sink : public engine::ScanSink {
 public:
  Ros2Sink(const hw::ros2::Participant& participant, const engine::RobotConfig& config,
           const Ros2Robot* robot, const engine::LiveStatus* live);
  ~Ros2Sink() override;
  void Consume(const engine::CycleSlot& slot) override;

  // The range_min and range_max the scans carry: every range tofguard reports lies within.
  float range_min_m() const { return range_min_m_; }
  float range_max_m() const { return range_max_m_; }
  uint64_t published() const { return published_; }

 private:
  void AddPoints(const engine::CycleSlot& slot);
  void PublishDiagnostics(const engine::CycleSlot& slot, int64_t now_ns);

  engine::RobotConfig config_;
  const Ros2Robot* robot_;
  const engine::LiveStatus* live_;
  hw::ros2::Ros2Outputs outputs_;
  std::vector<PixelGeometry> geometry_;  // per camera, for the points
  std::vector<hw::ros2::CloudPoint> cloud_;
  float range_min_m_ = 0.0f;
  float range_max_m_ = 0.0f;
  uint64_t published_ = 0;
  int64_t next_diagnostics_ns_ = 0;
  uint64_t cycles_at_last_diagnostics_ = 0;
  int64_t last_diagnostics_ns_ = 0;
  std::vector<hw::ros2::DiagnosticEntry> entries_;
  // Per source (cameras, laser, odometry), its counters at the last diagnostics: what came
  // since is the rate, and a refusal since then names why a source is stale.
  struct SourceSnapshot {
    uint64_t received = 0;
    std::array<uint64_t, hw::ros2::kRefusalCount> refused{};
  };
  std::vector<SourceSnapshot> last_counts_;
  hw::ros2::OdometrySample odometry_;  // the newest, taken every cycle
};

}  // namespace tofguard::robot
