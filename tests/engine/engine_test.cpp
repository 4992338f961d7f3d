// Graph behaviour with fake sensors: joining, ordering, bounded in-flight, overload, blocking.
#include "engine/engine.h"

#include <chrono>
#include <mutex>
#include <set>

#include <gtest/gtest.h>

#include "engine/config.h"
#include "robot/config_file.h"
#include "tests/uniform_frame.h"

namespace tofguard::engine {
using namespace tofguard::robot;
namespace {

// A camera that stamps the cycle number into every pixel's amplitude, so a mixed-up join
// shows in the data, not only in the metadata.
class CycleStampCamera : public hw::TofCamera {
 public:
  explicit CycleStampCamera(const CameraConfig& config) : config_(config) {}
  const CameraConfig& config() const override { return config_; }
  void SetIntegrationTime(double) override {}
  void SetFrameRate(double) override {}
  void SetTriggerMode(hw::TriggerMode) override {}
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    // Far beyond the floor: every pixel looks into a drop; a little different every cycle, as a
    // real camera's noise is, so that the frozen-input check does not refuse it.
    FillUniformFrame(config_, cycle, timing, 5.0f + 1e-3f * static_cast<float>(cycle % 512),
                     static_cast<float>(cycle), 1.0f, frame);
    return !fail;
  }
  bool fail = false;

 private:
  CameraConfig config_;
};

class FakeLaser : public hw::LaserScanner {
 public:
  explicit FakeLaser(const LaserConfig& config) : config_(config) {}
  const LaserConfig& config() const override { return config_; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    scan->cycle = cycle;
    scan->stamp_ns = stamp_ns;
    scan->angle_min_rad = static_cast<float>(config_.first_angle_rad);
    scan->angle_increment_rad = static_cast<float>(config_.angle_step_rad);
    scan->range_max_m = static_cast<float>(config_.max_range_m);
    scan->ranges_m.assign(config_.beams, kInf);
    return true;
  }

 private:
  LaserConfig config_;
};

// Checks every delivered cycle for consistency and records the order.
class CheckingSink : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override {
    cycles.push_back(slot.cycle);
    if (slot.last_of_run) last_of_run.push_back(slot.cycle);
    for (int i = 0; i < kDefaultCameraCount; ++i) {
      if (slot.frames[i].cycle != slot.cycle) ++mixed;
      if (slot.frames[i].amplitude(0, 0) != static_cast<float>(slot.cycle)) ++mixed;
    }
    if (slot.laser.cycle != slot.cycle || slot.scan.cycle != slot.cycle) ++mixed;
    if (busy_ms > 0) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_ms);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
  }
  std::vector<uint64_t> cycles;
  std::vector<uint64_t> last_of_run;  // the cycles flagged CycleSlot::last_of_run
  int mixed = 0;
  int busy_ms = 0;
};

struct Rig {
  explicit Rig(RobotConfig c)
      : config(std::move(c)), a(config.cameras[0]), b(config.cameras[1]), laser(config.laser) {}
  Sensors sensors() { return Sensors{{&a, &b}, &laser, nullptr}; }
  RobotConfig config;
  CycleStampCamera a;
  CycleStampCamera b;
  FakeLaser laser;
};

RobotConfig SmallConfig() {
  RobotConfig c = LoadRobotConfig("");
  // The stamp cameras show no floor to calibrate on; these tests are about the graph.
  c.processing.floor_method.assign(c.processing.floor_method.size(), nodes::FloorMethod::kSimple);
  for (CameraConfig& cam : c.cameras) {
    cam.intrinsics.width = 8;
    cam.intrinsics.height = 6;
  }
  return c;
}

TEST(EngineTest, JoinsBothCamerasAndTheLaserOfTheSameCycle) {
  RobotConfig config = SmallConfig();
  config.engine.max_in_flight = 8;
  Rig rig(config);
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  CheckingSink sink;
  engine.AddSink(&sink);
  engine.Run(2000);
  EXPECT_EQ(sink.cycles.size(), 2000u);
  EXPECT_EQ(sink.mixed, 0);
}

TEST(EngineTest, DeliversScansInCycleOrder) {
  RobotConfig config = SmallConfig();
  config.engine.max_in_flight = 8;
  Rig rig(config);
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  CheckingSink sink;
  engine.AddSink(&sink);
  engine.Run(1000);
  engine.Run(1000);  // a second run continues the numbering
  ASSERT_EQ(sink.cycles.size(), 2000u);
  for (size_t i = 0; i < sink.cycles.size(); ++i) EXPECT_EQ(sink.cycles[i], i);
}

TEST(EngineTest, MarksTheLastCycleOfEveryRunAndNoOther) {
  RobotConfig config = SmallConfig();
  config.engine.max_in_flight = 4;  // slots are reused: a flag once set must be cleared
  Rig rig(config);
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  CheckingSink sink;
  engine.AddSink(&sink);
  engine.Run(100);
  engine.Run(1);
  engine.Run(50);
  EXPECT_EQ(sink.last_of_run, (std::vector<uint64_t>{99, 100, 150}));
}

TEST(EngineTest, RunsWithASingleThread) {
  Rig rig(SmallConfig());
  Engine engine(rig.config, rig.sensors(), RunSettings{1, false});
  CheckingSink sink;
  engine.AddSink(&sink);
  engine.Run(200);
  EXPECT_EQ(engine.Stats().cycles, 200u);
  EXPECT_EQ(sink.mixed, 0);
}

TEST(EngineTest, FastModeNeverDropsAndStaysWithinTheTokenBound) {
  RobotConfig config = SmallConfig();
  config.engine.max_in_flight = 3;
  Rig rig(config);
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  CheckingSink sink;
  sink.busy_ms = 1;  // the consumer is the bottleneck
  engine.AddSink(&sink);
  engine.Run(100);
  const RunStats stats = engine.Stats();
  EXPECT_EQ(stats.cycles, 100u);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_LE(stats.max_in_flight_seen, 3);
}

TEST(EngineTest, OverloadDropsTheOldestCyclesAndStaysBounded) {
  // The sensors produce a cycle every millisecond; the consumer needs 10 ms per cycle.
  RobotConfig config = SmallConfig();
  config.rate_hz = 1000.0;
  config.trigger.phase_readout_s = 0.0;
  config.trigger.readout_s = 0.0;
  config.engine.max_in_flight = 2;
  config.engine.pending_depth = 1;
  // Real-time runs give up on a sensor call after deadline_periods periods (1.5 ms here); this
  // test is about the consumer, so the fake cameras get 100 ms on this shared machine.
  config.engine.input.deadline_periods = 100.0;
  Rig rig(config);
  Engine engine(rig.config, rig.sensors(), RunSettings{2, true});
  CheckingSink sink;
  sink.busy_ms = 10;
  engine.AddSink(&sink);
  engine.Run(300);
  const RunStats stats = engine.Stats();
  EXPECT_EQ(stats.cycles + stats.dropped, 300u);
  EXPECT_GT(stats.dropped, 200u);  // about nine in ten must go
  EXPECT_LE(stats.max_in_flight_seen, 2);
  ASSERT_FALSE(sink.cycles.empty());
  EXPECT_EQ(sink.cycles.back(), 299u) << "drop-oldest keeps the newest cycle";
  EXPECT_EQ(sink.last_of_run, std::vector<uint64_t>{299}) << "and flags it the last of the run";
  for (size_t i = 1; i < sink.cycles.size(); ++i) EXPECT_LT(sink.cycles[i - 1], sink.cycles[i]);
  EXPECT_EQ(sink.mixed, 0);
}

TEST(EngineTest, AMissingCameraFrameBlocksItsSectorInsteadOfReportingFree) {
  Rig rig(SmallConfig());
  rig.a.fail = true;
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  struct Capture : ScanSink {
    void Consume(const CycleSlot& slot) override {
      blocked = 0;
      for (size_t i = 0; i < slot.scan.range_m.size(); ++i) {
        if (std::isfinite(slot.scan.range_m[i]) && slot.scan.tof_sensor[i] == 0) ++blocked;
      }
      ok = slot.frame_ok[0];
    }
    int blocked = 0;
    bool ok = true;
  } capture;
  engine.AddSink(&capture);
  engine.Run(3);
  EXPECT_FALSE(capture.ok);
  EXPECT_GT(capture.blocked, 10) << "camera A's sector must be reported blocked";
  EXPECT_EQ(engine.Stats().acquire_failures, 3u);
}

TEST(EngineTest, OptionChangesTakeEffectForLaterCycles) {
  Rig rig(SmallConfig());
  Engine engine(rig.config, rig.sensors(), RunSettings{2, false});
  ProcessingOptions bad = engine.processing_options();
  bad.floor.threshold = -1.0;
  EXPECT_NE(engine.SetProcessingOptions(bad), "");
  ProcessingOptions no_brakes = engine.processing_options();
  no_brakes.speed.deceleration_mps2 = 0.0;  // eq. 4.1 would divide by it
  EXPECT_NE(engine.SetProcessingOptions(no_brakes), "");
  ProcessingOptions good = engine.processing_options();
  good.floor.threshold = 0.2;
  EXPECT_EQ(engine.SetProcessingOptions(good), "");
  EXPECT_DOUBLE_EQ(engine.processing_options().floor.threshold, 0.2);
}

}  // namespace
}  // namespace tofguard::engine
