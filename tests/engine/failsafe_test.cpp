// Fault injection into the real graph (Engine) with fake sources: each fault must give the
// documented output (docs/safety.md) from the first faulty cycle on, well within the 2 cycles
// (200 ms at 10 Hz) allowed, and the source must be used again after engine.recovery_frames good
// inputs once the fault ends. Fast mode: the graph runs on the simulated clock, no sleeps.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/stats.h"
#include "engine/config.h"
#include "engine/engine.h"
#include "hw/deadline_sensors.h"
#include "nodes/blocked_sector.h"
#include "nodes/speed_governor.h"
#include "robot/config_file.h"
#include "tests/uniform_frame.h"

namespace tofguard::engine {
using namespace tofguard::robot;
namespace {

using nodes::InputFault;

constexpr uint64_t kFaultStart = 6;
constexpr uint64_t kFaultEnd = 12;  // first cycle without the fault
constexpr uint64_t kCycles = 20;
constexpr int64_t kSecondNs = 1'000'000'000;

// A camera that delivers plausible frames (the floor seen at its expected range, varied a little
// per cycle as noise would) and, in [kFaultStart, kFaultEnd), applies `fault` to them.
class FaultyCamera : public hw::TofCamera {
 public:
  using Fault = std::function<bool(uint64_t cycle, TofFrame* frame, const TofFrame& last_good)>;
  explicit FaultyCamera(const CameraConfig& config) : config_(config) {}
  const CameraConfig& config() const override { return config_; }
  void SetIntegrationTime(double) override {}
  void SetFrameRate(double) override {}
  void SetTriggerMode(hw::TriggerMode) override {}
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    FillUniformFrame(config_, cycle, timing, 1.0f + 1e-3f * static_cast<float>(cycle % 512), 100.0f,
                     200.0f, frame);
    frame->integration_s = config_.integration_s;
    if (fault && cycle >= kFaultStart && cycle < kFaultEnd) return fault(cycle, frame, last_good_);
    last_good_ = *frame;
    last_good_.distance_m = frame->distance_m.clone();
    last_good_.amplitude = frame->amplitude.clone();
    last_good_.intensity = frame->intensity.clone();
    return true;
  }
  Fault fault;

 private:
  CameraConfig config_;
  TofFrame last_good_;
};

class FaultyLaser : public hw::LaserScanner {
 public:
  using Fault = std::function<bool(uint64_t cycle, LaserScan* scan)>;
  explicit FaultyLaser(const LaserConfig& config) : config_(config) {}
  const LaserConfig& config() const override { return config_; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    scan->cycle = cycle;
    scan->stamp_ns = stamp_ns;
    scan->angle_min_rad = static_cast<float>(config_.first_angle_rad);
    scan->angle_increment_rad = static_cast<float>(config_.angle_step_rad);
    scan->range_max_m = static_cast<float>(config_.max_range_m);
    scan->ranges_m.assign(config_.beams, Range(cycle));  // a wall 5 m away, noisy per cycle
    if (fault && cycle >= kFaultStart && cycle < kFaultEnd) return fault(cycle, scan);
    return true;
  }
  static float Range(uint64_t cycle) { return 5.0f + 1e-3f * static_cast<float>(cycle % 512); }
  Fault fault;

 private:
  LaserConfig config_;
};

// What the planner got in one cycle.
struct Output {
  uint64_t cycle = 0;
  std::array<bool, kMaxCameras> frame_ok{};
  std::array<InputFault, kMaxCameras> fault{};
  bool laser_ok = false;
  InputFault laser_fault = InputFault::kOk;
  std::vector<float> range_m;
  std::vector<uint8_t> degraded;
  bool degraded_any = false;
  double reaction_time_s = 0.0;
  double max_speed_mps = 0.0;
  int64_t out_wall_ns = 0;
};

class Recorder : public ScanSink {
 public:
  void Consume(const CycleSlot& s) override {
    Output o;
    o.cycle = s.cycle;
    o.frame_ok = s.frame_ok;
    o.fault = s.frame_fault;
    o.laser_ok = s.laser_ok;
    o.laser_fault = s.laser_fault;
    o.range_m = s.scan.range_m;
    o.degraded = s.scan.degraded;
    o.degraded_any = s.scan.degraded_any;
    o.reaction_time_s = s.scan.reaction_time_s;
    o.max_speed_mps = s.scan.max_speed_mps;
    o.out_wall_ns = s.out_wall_ns;
    out.push_back(std::move(o));
    if (then) then(out.back());
  }
  std::vector<Output> out;
  std::function<void(const Output&)> then;
};

RobotConfig SmallConfig() {
  RobotConfig c = LoadRobotConfig("");
  c.processing.floor_method.assign(c.processing.floor_method.size(), nodes::FloorMethod::kSimple);
  for (CameraConfig& cam : c.cameras) {
    cam.intrinsics.width = 8;
    cam.intrinsics.height = 6;
  }
  return c;
}

struct Rig {
  explicit Rig(RobotConfig c = SmallConfig())
      : config(std::move(c)), a(config.cameras[0]), b(config.cameras[1]), laser(config.laser) {
    const nodes::BeamGeometry beams = nodes::BeamGeometry::FromLaser(config.laser);
    for (int i = 0; i < kDefaultCameraCount; ++i) {
      nodes::ComputeBlockedSector(
          ComputePixelGeometry(config.cameras[i].intrinsics, config.cameras[i].mount), beams,
          &blocked[i]);
    }
  }
  // Runs `cycles` cycles through the real graph and returns what was delivered; `sensors`
  // replaces the rig's own (e.g. wrapped ones), `then` is called after each delivery.
  std::vector<Output> Run(RunStats* stats = nullptr, RunSettings settings = {2, false},
                          uint64_t cycles = kCycles, std::optional<Sensors> sensors = {},
                          std::function<void(const Output&)> then = {}) {
    Engine engine(config, sensors.value_or(Sensors{{&a, &b}, &laser, nullptr}), settings);
    Recorder recorder;
    recorder.then = std::move(then);
    engine.AddSink(&recorder);
    engine.Run(cycles);
    if (stats != nullptr) *stats = engine.Stats();
    return recorder.out;
  }
  RobotConfig config;
  FaultyCamera a;
  FaultyCamera b;
  FaultyLaser laser;
  std::array<std::vector<float>, kDefaultCameraCount> blocked;
};

double HealthySpeed(const Output& o) { return nodes::MaxSafeSpeed(o.reaction_time_s, 0.25, 0.5); }

// Never NaN, and every beam of camera `camera`'s view blocked at its near edge (or nearer) and
// flagged degraded.
void ExpectSectorBlocked(const Rig& rig, const Output& o, int camera, uint64_t cycle) {
  int sector = 0;
  for (size_t i = 0; i < o.range_m.size(); ++i) {
    ASSERT_FALSE(std::isnan(o.range_m[i])) << "cycle " << cycle << " beam " << i;
    const float edge = rig.blocked[camera][i];
    if (!std::isfinite(edge)) continue;
    ++sector;
    EXPECT_LE(o.range_m[i], edge) << "cycle " << cycle << " beam " << i;
    EXPECT_EQ(o.degraded[i], 1) << "cycle " << cycle << " beam " << i;
  }
  EXPECT_GT(sector, 10);
  EXPECT_TRUE(o.degraded_any) << "cycle " << cycle;
}

void ExpectHealthy(const Output& o, uint64_t cycle) {
  EXPECT_TRUE(o.frame_ok[0] && o.frame_ok[1] && o.laser_ok) << "cycle " << cycle;
  EXPECT_FALSE(o.degraded_any) << "cycle " << cycle;
  for (uint8_t d : o.degraded) ASSERT_EQ(d, 0) << "cycle " << cycle;
  EXPECT_DOUBLE_EQ(o.max_speed_mps, HealthySpeed(o)) << "cycle " << cycle;
}

// The contract for a camera fault: healthy before, from the first faulty cycle blocked + degraded
// with the speed lowered and the reason `reason`, the recovering frames still blocked, and
// healthy again at the recovery_frames-th good frame.
void ExpectCameraFaultHandled(Rig& rig, int camera, InputFault reason) {
  RunStats stats;
  const std::vector<Output> out = rig.Run(&stats);
  ASSERT_EQ(out.size(), kCycles);
  const int recovery = rig.config.engine.input.recovery_frames;
  const uint64_t recovered = kFaultEnd + recovery - 1;
  for (uint64_t k = 0; k < kCycles; ++k) {
    const Output& o = out[k];
    if (k < kFaultStart || k >= recovered) {
      ExpectHealthy(o, k);
      continue;
    }
    EXPECT_FALSE(o.frame_ok[camera]) << "cycle " << k;
    EXPECT_EQ(o.fault[camera], k < kFaultEnd ? reason : InputFault::kRecovering) << "cycle " << k;
    ExpectSectorBlocked(rig, o, camera, k);
    EXPECT_NEAR(o.max_speed_mps, rig.config.engine.degraded_speed_factor * HealthySpeed(o), 1e-12)
        << "cycle " << k;
    EXPECT_GT(o.max_speed_mps, 0.0);
  }
  EXPECT_EQ(stats.input_faults[static_cast<int>(reason)], kFaultEnd - kFaultStart);
  EXPECT_EQ(stats.input_faults[static_cast<int>(InputFault::kRecovering)],
            static_cast<uint64_t>(recovery - 1));
  EXPECT_EQ(stats.degraded_scans, recovered - kFaultStart);
}

void SetNaNShare(TofFrame* frame, double share, float value = kNaN) {
  const int n = static_cast<int>(std::lround(share * frame->distance_m.total()));
  float* d = frame->distance_m[0];
  for (int k = 0; k < n; ++k) d[k] = value;
}

TEST(FailsafeTest, HealthySourcesGiveAnUndegradedScanAtFullSpeed) {
  Rig rig;
  RunStats stats;
  const std::vector<Output> out = rig.Run(&stats);
  for (uint64_t k = 0; k < out.size(); ++k) ExpectHealthy(out[k], k);
  for (int k = 1; k < nodes::kInputFaultCount; ++k) EXPECT_EQ(stats.input_faults[k], 0u) << k;
  EXPECT_EQ(stats.degraded_scans, 0u);
}

TEST(FailsafeTest, CameraADeadBlocksItsSectorAndHalvesTheSpeed) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame*, const TofFrame&) { return false; };
  ExpectCameraFaultHandled(rig, 0, InputFault::kMissing);
}

TEST(FailsafeTest, CameraAThrowingIsTreatedAsDead) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame*, const TofFrame&) -> bool {
    throw std::runtime_error("USB gone");
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kMissing);
}

TEST(FailsafeTest, CameraBFrozenWithOldTimestampsIsRefused) {
  Rig rig;
  rig.b.fault = [](uint64_t, TofFrame* frame, const TofFrame& last) {
    *frame = last;  // the driver hands out its last frame again, stamps and all
    return true;
  };
  ExpectCameraFaultHandled(rig, 1, InputFault::kFrozen);
}

TEST(FailsafeTest, CameraBFrozenWithFreshTimestampsAndIdenticalContentIsRefused) {
  Rig rig;
  rig.b.fault = [](uint64_t, TofFrame* frame, const TofFrame& last) {
    last.distance_m.copyTo(frame->distance_m);  // stamps fresh, the image stuck
    return true;
  };
  ExpectCameraFaultHandled(rig, 1, InputFault::kFrozen);
}

TEST(FailsafeTest, NoInvalidPixelsIsAccepted) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 0.0);
    return true;
  };
  const std::vector<Output> out = rig.Run();
  for (uint64_t k = 0; k < out.size(); ++k) ExpectHealthy(out[k], k);
}

TEST(FailsafeTest, HalfTheFrameInvalidIsAcceptedAtTheDefaultLimit) {
  // "More than max_invalid_share" (0.5) is refused: exactly half is still a frame.
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 0.5);
    return true;
  };
  const std::vector<Output> out = rig.Run();
  for (uint64_t k = 0; k < out.size(); ++k) {
    EXPECT_TRUE(out[k].frame_ok[0]) << k;
    EXPECT_DOUBLE_EQ(out[k].max_speed_mps, HealthySpeed(out[k])) << k;
  }
}

TEST(FailsafeTest, HalfTheFrameInvalidIsRefusedBelowThatLimit) {
  Rig rig;
  rig.config.engine.input.max_invalid_share = 0.4;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 0.5);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kInvalidFlood);
}

TEST(FailsafeTest, AllPixelsNaNIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 1.0);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kInvalidFlood);
}

TEST(FailsafeTest, AllPixelsPlusInfinityIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 1.0, kInf);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kInvalidFlood);
}

TEST(FailsafeTest, AllPixelsMinusInfinityIsRefused) {
  Rig rig;
  rig.b.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 1.0, -kInf);
    return true;
  };
  ExpectCameraFaultHandled(rig, 1, InputFault::kInvalidFlood);
}

TEST(FailsafeTest, AllZeroAmplitudeIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    frame->amplitude.setTo(0.0f);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kNoAmplitude);
}

TEST(FailsafeTest, NegativeAmplitudeIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    frame->amplitude(2, 3) = -1.0f;
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kNoAmplitude);
}

TEST(FailsafeTest, SaturatedFrameIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    SetNaNShare(frame, 0.3);
    frame->flags |= kFrameSaturated;
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kSaturated);
}

TEST(FailsafeTest, InterferedFrameIsRefused) {
  Rig rig;
  rig.b.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    frame->flags |= kFrameExposureOverlap;
    return true;
  };
  ExpectCameraFaultHandled(rig, 1, InputFault::kOverlap);
}

TEST(FailsafeTest, WrongImageSizeIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    frame->distance_m.create(3, 4);
    frame->distance_m.setTo(1.0f);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kWrongSize);
}

void ShiftStamps(TofFrame* frame, int64_t ns) {
  frame->trigger_ns += ns;
  frame->exposure_start_ns += ns;
  frame->exposure_end_ns += ns;
  frame->ready_ns += ns;
}

TEST(FailsafeTest, ClockJumpingBackOneSecondIsRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    ShiftStamps(frame, -kSecondNs);
    return true;
  };
  // At cycle 6 one second back lands before every earlier frame of the run.
  ExpectCameraFaultHandled(rig, 0, InputFault::kClockBack);
}

TEST(FailsafeTest, ClockJumpingBackSixtySecondsIsRefused) {
  Rig rig;
  rig.b.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    ShiftStamps(frame, -60 * kSecondNs);
    return true;
  };
  ExpectCameraFaultHandled(rig, 1, InputFault::kClockBack);
}

TEST(FailsafeTest, FramesFromTheFutureAreRefused) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    ShiftStamps(frame, 10 * kSecondNs);
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kFuture);
}

TEST(FailsafeTest, AFrameReadOutAfterTheDeadlineIsMissing) {
  Rig rig;
  rig.a.fault = [](uint64_t, TofFrame* frame, const TofFrame&) {
    frame->ready_ns = frame->exposure_end_ns + 160'000'000;  // 1.6 periods after the exposure
    return true;
  };
  ExpectCameraFaultHandled(rig, 0, InputFault::kLate);
}

TEST(FailsafeTest, BothCamerasDeadStopsTheRobot) {
  Rig rig;
  auto dead = [](uint64_t, TofFrame*, const TofFrame&) { return false; };
  rig.a.fault = dead;
  rig.b.fault = dead;
  const std::vector<Output> out = rig.Run();
  for (uint64_t k = kFaultStart; k < kFaultEnd + 2; ++k) {
    ExpectSectorBlocked(rig, out[k], 0, k);
    ExpectSectorBlocked(rig, out[k], 1, k);
    EXPECT_EQ(out[k].max_speed_mps, 0.0) << k;
  }
  for (uint64_t k = kFaultEnd + 2; k < kCycles; ++k) ExpectHealthy(out[k], k);
}

void ExpectLaserFaultHandled(Rig& rig, InputFault reason) {
  RunStats stats;
  const std::vector<Output> out = rig.Run(&stats);
  ASSERT_EQ(out.size(), kCycles);
  const uint64_t recovered = kFaultEnd + rig.config.engine.input.recovery_frames - 1;
  const float near_edge = static_cast<float>(rig.config.processing.merge.laser_blocked_range_m);
  for (uint64_t k = 0; k < kCycles; ++k) {
    const Output& o = out[k];
    if (k < kFaultStart || k >= recovered) {
      ExpectHealthy(o, k);
      continue;
    }
    EXPECT_FALSE(o.laser_ok) << k;
    EXPECT_EQ(o.laser_fault, k < kFaultEnd ? reason : InputFault::kRecovering) << k;
    EXPECT_EQ(o.max_speed_mps, 0.0) << "laser out: stop, cycle " << k;
    for (size_t i = 0; i < o.range_m.size(); ++i) {
      ASSERT_LE(o.range_m[i], near_edge) << "cycle " << k << " beam " << i;
      ASSERT_EQ(o.degraded[i], 1) << "cycle " << k << " beam " << i;
    }
  }
  EXPECT_EQ(stats.input_faults[static_cast<int>(reason)], kFaultEnd - kFaultStart);
  EXPECT_EQ(stats.stop_scans, recovered - kFaultStart);
  EXPECT_EQ(stats.max_speed_mps, 0.0) << "the run stopped the robot: its commanded speed is 0";
  EXPECT_GT(stats.reaction_speed_mps, 0.0);
}

// The run's max_speed_mps is the speed it commanded, not eq. 4.1 with every source in: one
// camera out in every scan is half of it, every scan a stop is 0.
TEST(FailsafeTest, TheRunReportsTheSpeedItCommandedNotTheUngovernedOne) {
  {
    Rig rig;
    rig.a.fault = [](uint64_t, TofFrame*, const TofFrame&) { return false; };
    RunStats stats;
    rig.Run(&stats);
    EXPECT_GT(stats.max_speed_mps, 0.0);
    ASSERT_EQ(rig.config.engine.degraded_speed_factor, 0.5);
    EXPECT_LT(stats.max_speed_mps, 0.6 * stats.reaction_speed_mps) << "halved, not full";
  }
  {
    Rig rig;
    rig.laser.fault = [](uint64_t, LaserScan*) { return false; };
    RunStats stats;
    rig.Run(&stats);
    EXPECT_EQ(stats.max_speed_mps, 0.0);
  }
}

TEST(FailsafeTest, LaserDeadBlocksEveryBeamAndStops) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan*) { return false; };
  ExpectLaserFaultHandled(rig, InputFault::kMissing);
}

TEST(FailsafeTest, LaserFrozenIsRefused) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->cycle = kFaultStart - 1;  // the last scan again
    scan->stamp_ns = static_cast<int64_t>(kFaultStart - 1) * 100'000'000;
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kFrozen);
}

TEST(FailsafeTest, LaserFrozenWithFreshTimestampsAndIdenticalRangesIsRefused) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->ranges_m.assign(scan->ranges_m.size(), FaultyLaser::Range(kFaultStart - 1));
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kFrozen);
}

TEST(FailsafeTest, LaserSeeingNothingInRangeIsNotFrozen) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->ranges_m.assign(scan->ranges_m.size(), kInf);  // open space: the same every time
    return true;
  };
  const std::vector<Output> out = rig.Run();
  for (uint64_t k = 0; k < kCycles; ++k) ExpectHealthy(out[k], k);
}

// A scan of nothing but NaN beams is refused: the laser is out, the robot stops.
TEST(FailsafeTest, LaserOfNothingButNaNIsRefusedAndStops) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->ranges_m.assign(scan->ranges_m.size(), std::nanf(""));
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kInvalidFlood);
}

// 1e6 m from an 8 m scanner is no measurement: refused, not passed on as free space.
TEST(FailsafeTest, LaserRangesBeyondItsMaximumAreRefused) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->ranges_m.assign(scan->ranges_m.size(), 1e6f);
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kInvalidFlood);
}

TEST(FailsafeTest, LaserWithTheWrongBeamCountIsRefused) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->ranges_m.resize(scan->ranges_m.size() / 2);
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kWrongSize);
}

TEST(FailsafeTest, LaserClockJumpingBackIsRefused) {
  Rig rig;
  rig.laser.fault = [](uint64_t, LaserScan* scan) {
    scan->stamp_ns -= kSecondNs;
    return true;
  };
  ExpectLaserFaultHandled(rig, InputFault::kClockBack);
}

TEST(FailsafeTest, RecoveryWaitsForTheConfiguredNumberOfGoodFrames) {
  Rig rig;
  rig.config.engine.input.recovery_frames = 5;
  rig.a.fault = [](uint64_t, TofFrame*, const TofFrame&) { return false; };
  ExpectCameraFaultHandled(rig, 0, InputFault::kMissing);
}

// A driver call that blocks until released, as a hung camera's would.
class Hang {
 public:
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    released_cv_.wait(lock, [this] { return released_; });
  }
  void Release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released_ = true;
    }
    released_cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable released_cv_;
  bool released_ = false;
};

// Makes the camera's driver hang in the Acquire of kFaultStart until `hang` is released.
void HangAtFaultStart(FaultyCamera* camera, Hang* hang) {
  camera->fault = [hang](uint64_t cycle, TofFrame*, const TofFrame&) {
    if (cycle == kFaultStart) hang->Wait();
    return true;
  };
}

// Camera A's Acquire hangs at kFaultStart until the scan of that very cycle has been delivered:
// the join must not wait for it. Every cycle is delivered; from kFaultStart on, until the driver
// returns and recovery_frames good frames have come, camera A's sector is blocked and flagged;
// then all is healthy again. The first faulty cycle is the hung one, and the fault is contiguous.
void ExpectHungCameraHandled(Rig& rig, const std::vector<Output>& out, uint64_t cycles) {
  ASSERT_EQ(out.size(), cycles);
  uint64_t first_bad = cycles;
  uint64_t last_bad = 0;
  for (uint64_t k = 0; k < cycles; ++k) {
    EXPECT_EQ(out[k].cycle, k);
    if (out[k].frame_ok[0]) continue;
    first_bad = std::min(first_bad, k);
    last_bad = std::max(last_bad, k);
  }
  EXPECT_EQ(first_bad, kFaultStart);
  EXPECT_EQ(out[kFaultStart].fault[0], InputFault::kMissing);
  ASSERT_LT(last_bad + 1, cycles) << "camera A never came back";
  for (uint64_t k = 0; k < cycles; ++k) {
    if (k < first_bad || k > last_bad) {
      ExpectHealthy(out[k], k);
      continue;
    }
    EXPECT_FALSE(out[k].frame_ok[0]) << "cycle " << k;
    EXPECT_TRUE(out[k].fault[0] == InputFault::kMissing ||
                out[k].fault[0] == InputFault::kRecovering)
        << "cycle " << k;
    ExpectSectorBlocked(rig, out[k], 0, k);
    EXPECT_GT(out[k].max_speed_mps, 0.0) << "camera B and the laser still see";
  }
  EXPECT_EQ(out[last_bad].fault[0], InputFault::kRecovering);
}

TEST(FailsafeTest, CameraAHangingInsideItsDriverDoesNotStallTheGraph) {
  Rig rig;
  Hang hang;
  HangAtFaultStart(&rig.a, &hang);
  hw::DeadlineCamera a(&rig.a, 0.05);
  RunStats stats;
  const std::vector<Output> out =
      rig.Run(&stats, {2, false}, kCycles, Sensors{{&a, &rig.b}, &rig.laser, nullptr},
              [&hang, &a](const Output& o) {
                if (o.cycle != kFaultStart) return;
                // The hung cycle came out without the camera; now let the driver return, and
                // wait until it has (so that the run ends with the camera back in any schedule).
                hang.Release();
                while (a.busy()) std::this_thread::yield();
              });
  ExpectHungCameraHandled(rig, out, kCycles);
  EXPECT_EQ(a.timeouts(), 1u) << "one call waited for the hung driver, no more";
  EXPECT_EQ(stats.cycles, kCycles);
}

TEST(FailsafeTest, RealTimeRunsPutEverySensorBehindTheDeadline) {
  Rig rig;
  Hang hang;
  HangAtFaultStart(&rig.a, &hang);
  constexpr uint64_t kRealTimeCycles = kFaultStart + 8;  // 1.4 s on the wall clock at 10 Hz
  RunStats stats;
  const std::vector<Output> out =
      rig.Run(&stats, {2, true}, kRealTimeCycles, std::nullopt, [&hang](const Output& o) {
        if (o.cycle == kFaultStart) hang.Release();
      });
  ExpectHungCameraHandled(rig, out, kRealTimeCycles);
  EXPECT_GE(stats.acquire_timeouts, 1u);
  EXPECT_EQ(stats.dropped, 0u);
}

// Overload: both cameras take 1.2 periods per frame in cycles 6-11, so cycles queue at their
// acquire nodes. A scan must still leave as soon as its own inputs are in: the workers waiting
// on the next cycle's camera calls must not keep the laser and the processing of a complete
// cycle from running (that held three cycles' scans back until the tokens ran out).
TEST(FailsafeTest, RealTimeScansLeaveAsSoonAsTheirSlowCamerasDeliver) {
  Rig rig;
  constexpr uint64_t kRealTimeCycles = kFaultStart + 8;
  std::array<std::array<int64_t, kRealTimeCycles>, kDefaultCameraCount> returned_ns{};
  auto slow = [&returned_ns](int camera) {
    return [&returned_ns, camera](uint64_t cycle, TofFrame*, const TofFrame&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(120));  // the sensor's 1.2 periods
      returned_ns[camera][cycle] = SteadyNowNs();
      return true;
    };
  };
  rig.a.fault = slow(0);
  rig.b.fault = slow(1);
  RunStats stats;
  const std::vector<Output> out = rig.Run(&stats, {2, true}, kRealTimeCycles);
  int slow_cycles = 0;
  for (const Output& o : out) {
    if (o.cycle < kFaultStart || o.cycle >= kFaultEnd) continue;
    ++slow_cycles;
    const int64_t inputs_in = std::max(returned_ns[0][o.cycle], returned_ns[1][o.cycle]);
    EXPECT_LT(o.out_wall_ns - inputs_in, 50'000'000) << "cycle " << o.cycle << ": scan held back";
  }
  EXPECT_GE(slow_cycles, 4);
}

}  // namespace
}  // namespace tofguard::engine
