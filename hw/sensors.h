// Sensor interfaces. Every device has a simulated twin (hw/sim_*), an in-memory replay
// (hw/memory_sensors.h) and, in later work, recorded-replay and real drivers; the engine only
// sees these interfaces and cannot tell them apart.
#pragma once

#include <array>
#include <cstdint>

#include "core/robot_model.h"
#include "core/types.h"

namespace tofguard::hw {

enum class TriggerMode {
  kChained,      // camera B's trigger is camera A's ready signal (SPEC §2)
  kFreeRunning,  // both cameras triggered by the cycle clock at once
};

// When one camera's frame of one cycle was triggered, exposed and read out, on the sensor
// clock (nanoseconds since the run started).
struct ExposureTiming {
  int64_t trigger_ns = 0;
  int64_t exposure_start_ns = 0;
  int64_t exposure_end_ns = 0;
  int64_t ready_ns = 0;
  bool overlap = false;  // another camera's exposure overlapped [start, end]
  // Share of each of the four phase images, in order, during which another camera's phase
  // images were exposing, in [0, 1]: how much of the other camera's light this frame collected.
  // Filled by TriggerChain; a camera lit by nobody else has all zeros.
  std::array<double, 4> overlap_fraction{};
};

// Stamps *frame as camera `sensor_id`'s frame of `cycle`, exposed with `timing` (the trigger,
// exposure and ready stamps); the images, integration time and flags are the camera's to set.
inline void StampFrame(int sensor_id, uint64_t cycle, const ExposureTiming& timing,
                       TofFrame* frame) {
  frame->sensor_id = sensor_id;
  frame->cycle = cycle;
  frame->trigger_ns = timing.trigger_ns;
  frame->exposure_start_ns = timing.exposure_start_ns;
  frame->exposure_end_ns = timing.exposure_end_ns;
  frame->ready_ns = timing.ready_ns;
}

// A time-of-flight camera (PMD O3 class).
// Not thread-safe: one acquisition at a time (the engine calls it from a serial node).
class TofCamera {
 public:
  virtual ~TofCamera() = default;
  virtual const CameraConfig& config() const = 0;
  // Integration time per phase image, seconds; applies from the next frame.
  virtual void SetIntegrationTime(double seconds) = 0;
  virtual void SetFrameRate(double hz) = 0;
  virtual void SetTriggerMode(TriggerMode mode) = 0;
  // Delivers the frame of `cycle` exposed with `timing` into *frame. The frame's images are
  // reused between calls (no allocation once sized). Returns false if the camera delivered
  // no frame.
  virtual bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) = 0;
  // A live source's own timeout (SensorClock): its newest frame older than this at a cycle is
  // stale and its sector blocked; 0 = engine.max_age_s.
  virtual double timeout_s() const { return 0.0; }
};

// A horizontal 2D laser scanner. Not thread-safe.
class LaserScanner {
 public:
  virtual ~LaserScanner() = default;
  virtual const LaserConfig& config() const = 0;
  // Delivers the scan of `cycle` stamped `stamp_ns` into *scan (buffers reused).
  virtual bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) = 0;
  // As TofCamera::timeout_s, for every beam.
  virtual double timeout_s() const { return 0.0; }
};

// The robot's odometry (wheel odometry, or nav_msgs/Odometry). Not thread-safe.
class OdometrySource {
 public:
  virtual ~OdometrySource() = default;
  // The pose at `stamp_ns`, the laser's stamp of `cycle`, or the newest there is; false if none.
  virtual bool Read(uint64_t cycle, int64_t stamp_ns, OdometryPose* pose) = 0;
  // A pose further than this from the cycle's laser stamp is not used; 0 = engine.max_age_s.
  virtual double timeout_s() const { return 0.0; }
};

// Which of the trigger chain's cycles the inputs of a cycle were taken in, for the timing the
// engine expects of them. Live sensors take cycle n in cycle n (no map); a replay serves its
// n-th recorded cycle, taken in the cycle its seq names: a live run that dropped cycles left
// gaps in seq, and each later frame must be expected at its own time, not n periods in.
// Thread-safe (const).
class CycleMap {
 public:
  virtual ~CycleMap() = default;
  virtual uint64_t SensorCycle(uint64_t cycle) const = 0;
};

// The clock real devices stamp their data on (ROS time: the system clock, ns since the epoch).
// With one, the engine paces cycles on the steady clock at rate_hz, takes the newest input of
// each source every cycle and judges its age against this clock's now (engine.max_age_s);
// without one, the inputs are expected at the trigger chain's timing (simulator, replay).
// Thread-safe.
class SensorClock {
 public:
  virtual ~SensorClock() = default;
  virtual int64_t NowNs() const = 0;
};

// The system clock, as ROS 2 stamps messages.
class SystemClock final : public SensorClock {
 public:
  int64_t NowNs() const override;
};

// Ground truth for scoring: the simulator knows the scene. Not thread-safe.
class TruthSource {
 public:
  virtual ~TruthSource() = default;
  virtual void Fill(uint64_t cycle, GroundTruth* truth) = 0;
};

}  // namespace tofguard::hw
