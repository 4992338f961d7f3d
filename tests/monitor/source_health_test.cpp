// The health panel's model against the real engine: a simulated camera that stops delivering
// shows as stale within two periods, with the reason, and the scan as degraded. Fast mode: the
// graph runs on the simulated clock, one Run(1) per cycle, no sleeps.
#include "monitor/source_health.h"

#include <gtest/gtest.h>

#include "engine/config.h"
#include "engine/engine.h"
#include "robot/config_file.h"
#include "robot/latest_snapshot_sink.h"
#include "robot/simulated_robot.h"

namespace tofguard::monitor {
namespace {

// A simulated camera that delivers nothing from cycle `stop_at` on (unplugged).
class StoppingCamera : public hw::TofCamera {
 public:
  StoppingCamera(hw::TofCamera* camera, uint64_t stop_at) : camera_(camera), stop_at_(stop_at) {}
  const CameraConfig& config() const override { return camera_->config(); }
  void SetIntegrationTime(double s) override { camera_->SetIntegrationTime(s); }
  void SetFrameRate(double hz) override { camera_->SetFrameRate(hz); }
  void SetTriggerMode(hw::TriggerMode mode) override { camera_->SetTriggerMode(mode); }
  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    return cycle < stop_at_ && camera_->Acquire(cycle, timing, frame);
  }

 private:
  hw::TofCamera* camera_;
  uint64_t stop_at_;
};

constexpr uint64_t kStopAt = 5;
constexpr int kRight = 1;

class SourceHealthTest : public ::testing::Test {
 protected:
  SourceHealthTest()
      : config_(Config()),
        robot_(robot::MakeSimulatedRobot(
            config_,
            robot::LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml"))),
        stopping_(robot_.cameras[kRight].get(), kStopAt) {
    engine::Sensors sensors = robot_.sensors();
    sensors.cameras[kRight] = &stopping_;
    engine_ = std::make_unique<engine::Engine>(config_, sensors, engine::RunSettings{2, false});
    engine_->AddSink(&sink_);
  }
  static engine::RobotConfig Config() {
    engine::RobotConfig c = robot::LoadRobotConfig("");
    c.processing.floor_method.assign(c.processing.floor_method.size(),
                                     nodes::FloorMethod::kSimple);  // no floor model needed
    return c;
  }
  // Runs the next cycle and returns the health the panel shows for it.
  HealthModel Cycle() {
    engine_->Run(1);
    const robot::CycleSnapshot& s = sink_.Latest();
    EXPECT_EQ(s.cycle, cycle_++);
    return ComputeHealth(s, config_.rate_hz, 0.0);
  }

  engine::RobotConfig config_;
  robot::SimulatedRobot robot_;
  StoppingCamera stopping_;
  robot::LatestSnapshotSink sink_;
  std::unique_ptr<engine::Engine> engine_;
  uint64_t cycle_ = 0;
};

TEST_F(SourceHealthTest, NothingIsShownBeforeTheFirstCycle) {
  EXPECT_FALSE(ComputeHealth(sink_.Latest(), 10.0, 0.0).valid);
}

TEST_F(SourceHealthTest, RunningSourcesAreFreshAtTheExpectedRate) {
  HealthModel h;
  for (uint64_t k = 0; k < kStopAt; ++k) h = Cycle();
  ASSERT_TRUE(h.valid);
  for (const SourceStatus& s : h.InUse()) {
    EXPECT_EQ(s.state, SourceState::kOk);
    EXPECT_EQ(s.reason, "");
    EXPECT_EQ(s.drops, 0u);
    EXPECT_DOUBLE_EQ(s.age_s, 0.0);
    EXPECT_NEAR(s.rate_hz, 10.0, 0.05);  // sensor stamps of a 10 Hz trigger chain
    EXPECT_DOUBLE_EQ(s.expected_rate_hz, 10.0);
  }
  EXPECT_FALSE(h.degraded);
  EXPECT_EQ(h.degraded_beams, 0);
}

TEST_F(SourceHealthTest, AStoppedCameraIsStaleWithinTwoPeriods) {
  for (uint64_t k = 0; k < kStopAt; ++k) Cycle();
  const double period_s = 1.0 / config_.rate_hz;
  // Stopped at cycle kStopAt: its data ages one period per cycle; at most two periods old it
  // is refused (amber), older it is stale (red).
  for (uint64_t k = 0; k < 4; ++k) {
    const HealthModel h = Cycle();
    const SourceStatus& right = h.sources[kRight];
    EXPECT_NEAR(right.age_s, (k + 1) * period_s, 1e-6) << "cycle " << kStopAt + k;
    EXPECT_EQ(right.state, k + 1 > kStalePeriods ? SourceState::kStale : SourceState::kRefused)
        << "cycle " << kStopAt + k;
    EXPECT_EQ(right.reason, "delivered nothing");
    EXPECT_EQ(right.drops, k + 1);
    // The others go on, and the scan says it is degraded.
    EXPECT_EQ(h.sources[0].state, SourceState::kOk);
    EXPECT_EQ(h.sources[robot::kLaserSource].state, SourceState::kOk);
    EXPECT_TRUE(h.degraded);
    EXPECT_EQ(h.sources_out, 1);
    EXPECT_GT(h.degraded_beams, 10);
  }
}

TEST_F(SourceHealthTest, AStalledEngineMakesEverySourceStale) {
  for (uint64_t k = 0; k < 3; ++k) Cycle();
  const HealthModel h = ComputeHealth(sink_.Latest(), config_.rate_hz, 0.25);
  for (const SourceStatus& s : h.InUse()) {
    EXPECT_EQ(s.state, SourceState::kStale);
    EXPECT_EQ(s.reason, "no new cycle");
  }
}

// The status bar over the dashboard: OK, then DEGRADED naming the camera out and why, NO DATA
// once no new cycle came for two periods, and STOP when the governed speed is 0.
TEST_F(SourceHealthTest, TheStatusBarSaysWhatThePlannerGetsAndWhy) {
  const std::vector<std::string> names = {"left camera", "right camera", "laser"};
  HealthModel h;
  for (uint64_t k = 0; k < kStopAt; ++k) h = Cycle();
  StatusSummary s = ComputeStatus(h, names, 0.0, config_.rate_hz);
  EXPECT_EQ(s.verdict, ScanVerdict::kOk);
  EXPECT_EQ(s.headline, "OK");
  EXPECT_TRUE(s.reasons.empty());
  EXPECT_NE(s.speed.find("max safe speed"), std::string::npos);

  h = Cycle();  // the right camera delivers nothing from here on
  s = ComputeStatus(h, names, 0.0, config_.rate_hz);
  EXPECT_EQ(s.verdict, ScanVerdict::kDegraded);
  ASSERT_GE(s.reasons.size(), 1u);
  EXPECT_EQ(s.reasons[0], "right camera refused: delivered nothing");

  s = ComputeStatus(h, names, 0.3, config_.rate_hz);
  EXPECT_EQ(s.verdict, ScanVerdict::kNoData);
  EXPECT_EQ(s.reasons[0], "no new cycle for 0.3 s");

  h.max_speed_mps = 0.0;
  s = ComputeStatus(h, names, 0.0, config_.rate_hz);
  EXPECT_EQ(s.verdict, ScanVerdict::kStop);
  EXPECT_EQ(s.headline, "STOP");
  EXPECT_EQ(s.reasons[0], "right camera refused: delivered nothing");

  EXPECT_EQ(
      ComputeStatus(ComputeHealth(robot::CycleSnapshot(), 10.0, 0.0), names, 0.0, 10.0).verdict,
      ScanVerdict::kNoData);
}

}  // namespace
}  // namespace tofguard::monitor
