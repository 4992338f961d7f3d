// The graph's node bodies (engine/steps.h) called directly, without oneTBB: a camera's chain
// from a frame to beams, and the fail-safe outcomes of the merge and the speed governor.
#include "engine/steps.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "nodes/blocked_sector.h"
#include "nodes/speed_governor.h"
#include "robot/config_file.h"

namespace tofguard::engine {
namespace {

class CameraChainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config = robot::LoadRobotConfig("");
    camera = config.cameras[0];
    beams = nodes::BeamGeometry::FromLaser(config.laser);
    setup = MakeCameraSetup(camera, beams);
    options = config.processing;
    const CameraIntrinsics& in = camera.intrinsics;
    // The bare floor as the mount geometry expects it, bright enough to be reliable.
    frame.distance_m = setup.geometry.floor_range_m.clone();
    frame.amplitude.create(in.height, in.width);
    frame.amplitude.setTo(300.0f);
    frame.intensity.create(in.height, in.width);
    frame.intensity.setTo(400.0f);
    result.beam_range_m.assign(config.laser.beams, kInf);
    result.classes.create(in.height, in.width);
  }

  // The chain as the graph runs it for one frame, with the simple floor test.
  void RunChain() {
    Preprocess(frame, setup.unambiguous_m, options, nullptr, &scratch, &result);
    Classify(options, nodes::FloorMethod::kSimple, nullptr, setup.geometry, 0.0, 0, &ransac,
             &result);
    nodes::HiddenObstacleScratch hidden;
    Project(frame, options, nullptr, setup.geometry, beams, &hidden, &result);
  }

  int FiniteBeams() const {
    int n = 0;
    for (float r : result.beam_range_m) n += std::isfinite(r) ? 1 : 0;
    return n;
  }

  RobotConfig config;
  CameraConfig camera;
  nodes::BeamGeometry beams;
  CameraSetup setup;
  ProcessingOptions options;
  TofFrame frame;
  CameraResult result;
  PreprocessScratch scratch;
  nodes::RansacScratch ransac;
};

TEST_F(CameraChainTest, TheBareFloorIsFloorAndPutsNothingOnTheBeams) {
  RunChain();
  EXPECT_GT(result.class_count[static_cast<int>(PixelClass::kFloor)],
            0.9 * frame.distance_m.total());
  EXPECT_EQ(result.class_count[static_cast<int>(PixelClass::kObstacle)], 0);
  EXPECT_EQ(FiniteBeams(), 0);
}

TEST_F(CameraChainTest, APatchNearerThanTheFloorIsAnObstacleOnTheBeamsItCovers) {
  // A 10x10 patch in the middle of the image at 70 % of the floor's range: a box on the floor.
  const int u0 = frame.distance_m.cols / 2 - 5;
  const int v0 = frame.distance_m.rows / 2 - 5;
  cv::Mat_<float> patch = frame.distance_m(cv::Rect(u0, v0, 10, 10));
  patch *= 0.7f;
  RunChain();
  EXPECT_GE(result.class_count[static_cast<int>(PixelClass::kObstacle)], 50);
  ASSERT_GT(FiniteBeams(), 0);
  // The obstacle is ahead of the robot, no farther than the floor the patch hides.
  for (float r : result.beam_range_m) {
    if (std::isfinite(r)) {
      EXPECT_LT(r, 1.0f);
    }
  }
}

TEST_F(CameraChainTest, ACameraWithoutAFrameBlocksItsSectorAtTheNearEdgeNeverFree) {
  BlockSector(setup.blocked_m, &result);
  int blocked = 0;
  for (size_t b = 0; b < result.beam_range_m.size(); ++b) {
    EXPECT_EQ(result.beam_range_m[b], setup.blocked_m[b]);
    blocked += std::isfinite(result.beam_range_m[b]) ? 1 : 0;
  }
  EXPECT_GT(blocked, 0);  // the camera's view covers beams
}

TEST(MergeCycleTest, AMergeThatFailsLeavesEveryBeamBlockedAndDegraded) {
  const RobotConfig config = robot::LoadRobotConfig("");
  LaserScan laser;
  BlankLaserScan(config.laser, 3, 0, &laser);
  laser.ranges_m.resize(5);  // fewer beams than the scan: MergeScan refuses
  VirtualScan scan;
  scan.range_m.assign(config.laser.beams, kInf);
  scan.source.assign(config.laser.beams, BeamSource::kNone);
  scan.degraded.assign(config.laser.beams, 0);
  CameraResult camera;
  camera.beam_range_m.assign(config.laser.beams, kInf);
  const CameraResult* cameras[] = {&camera, &camera};
  const std::string failure = MergeCycle(laser, cameras, config.processing.merge, &scan);
  EXPECT_FALSE(failure.empty());
  EXPECT_TRUE(scan.degraded_any);
  for (size_t b = 0; b < scan.range_m.size(); ++b) {
    EXPECT_EQ(scan.range_m[b], static_cast<float>(config.processing.merge.laser_blocked_range_m));
    EXPECT_EQ(scan.degraded[b], 1);
  }
}

TEST(GovernTest, ASourceOutLowersTheSpeedAndTheLaserOutStops) {
  nodes::SpeedGovernorOptions speed;
  const double period_s = 0.1;
  const int64_t p99_ns = 50'000'000;
  const double eq41 =
      nodes::MaxSafeSpeed(0.15, speed.detection_distance_m, speed.deceleration_mps2);
  VirtualScan scan;
  const bool both[] = {true, true};
  Govern(both, true, period_s, 1, p99_ns, speed, 0.5, &scan);
  EXPECT_DOUBLE_EQ(scan.reaction_time_s, 0.15);
  EXPECT_DOUBLE_EQ(scan.max_speed_mps, eq41);
  EXPECT_FALSE(scan.degraded_any);

  const bool one[] = {true, false};
  Govern(one, true, period_s, 1, p99_ns, speed, 0.5, &scan);
  EXPECT_EQ(scan.sources_out, 1);
  EXPECT_TRUE(scan.degraded_any);
  EXPECT_DOUBLE_EQ(scan.max_speed_mps, 0.5 * eq41);

  VirtualScan stopped;
  Govern(both, false, period_s, 1, p99_ns, speed, 0.5, &stopped);
  EXPECT_EQ(stopped.max_speed_mps, 0.0);
}

// Temporal confirmation holds a first-seen obstacle back confirm_cycles - 1 cycles: the speed
// must be the one for that longer reaction time, or the robot goes too fast for it.
TEST(GovernTest, ConfirmationCyclesLengthenTheReactionTime) {
  nodes::SpeedGovernorOptions speed;
  const bool both[] = {true, true};
  VirtualScan once;
  Govern(both, true, 0.1, 1, 50'000'000, speed, 0.5, &once);
  VirtualScan confirmed;
  Govern(both, true, 0.1, 2, 50'000'000, speed, 0.5, &confirmed);
  EXPECT_DOUBLE_EQ(confirmed.reaction_time_s, 0.25);
  EXPECT_DOUBLE_EQ(confirmed.max_speed_mps,
                   nodes::MaxSafeSpeed(0.25, speed.detection_distance_m, speed.deceleration_mps2));
  EXPECT_LT(confirmed.max_speed_mps, once.max_speed_mps);
  EXPECT_DOUBLE_EQ(ReactionTime(0.1, 3, 0), 0.3);
}

TEST(CheckInputTest, NothingDeliveredIsMissingAndAGoodFrameIsUsed) {
  const RobotConfig config = robot::LoadRobotConfig("");
  const CameraConfig& camera = config.cameras[0];
  TofFrame frame;
  frame.distance_m.create(camera.intrinsics.height, camera.intrinsics.width);
  frame.distance_m.setTo(1.0f);
  frame.amplitude = cv::Mat_<float>(frame.distance_m.size(), 300.0f);
  frame.intensity = cv::Mat_<float>(frame.distance_m.size(), 400.0f);
  // Four 200 us integrations in 1 ms, read out after.
  frame.cycle = 0;
  frame.integration_s = 200e-6;
  frame.exposure_start_ns = 1'000'000;
  frame.exposure_end_ns = 2'000'000;
  frame.ready_ns = 2'500'000;
  const nodes::ExpectedInput expected{
      0, camera.intrinsics.width, camera.intrinsics.height, 1'000'000, 2'000'000, 0.1};
  nodes::InputHistory history;
  EXPECT_EQ(CheckCameraInput(false, frame, expected, config.engine.input, &history),
            nodes::InputFault::kMissing);
  nodes::InputHistory fresh;
  EXPECT_EQ(CheckCameraInput(true, frame, expected, config.engine.input, &fresh),
            nodes::InputFault::kOk);
}

TEST(HiddenObstacleStepTest, RunsOnlyWithTheModelsAmplitudesAndFloorNoise) {
  ProcessingOptions options;
  options.hidden_obstacles.amplitude_below = 0.8;
  CalibratedFloor floor;  // a model kept without amplitudes or dL
  EXPECT_FALSE(FindsHiddenObstacles(options, floor));
  std::vector<FloorModelFeature> features =
      FloorModelFeatures(options, nodes::FloorMethod::kSlope, &floor.model);
  ASSERT_EQ(features.size(), 1u);
  EXPECT_STREQ(features[0].option, "hidden_obstacles");
  EXPECT_FALSE(features[0].available);

  floor.floor_amplitude = cv::Mat_<float>(1, 1, 100.0f);
  floor.model.log_amplitude = cv::Mat_<float>(1, 1, std::log(100.0f));
  floor.model.reliable_sd_m = cv::Mat_<float>(1, 1, 0.003f);
  EXPECT_TRUE(FindsHiddenObstacles(options, floor));
  features = FloorModelFeatures(options, nodes::FloorMethod::kSlope, &floor.model);
  ASSERT_EQ(features.size(), 1u);
  EXPECT_TRUE(features[0].available);

  options.hidden_obstacles = {};  // off: nothing asked for
  EXPECT_FALSE(FindsHiddenObstacles(options, floor));
  EXPECT_TRUE(FloorModelFeatures(options, nodes::FloorMethod::kSlope, &floor.model).empty());
}

}  // namespace
}  // namespace tofguard::engine
