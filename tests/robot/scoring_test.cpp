#include "robot/scoring.h"

#include <gtest/gtest.h>

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

VirtualScan ScanOf(std::vector<float> ranges) {
  VirtualScan s;
  s.range_m = std::move(ranges);
  return s;
}

GroundTruth TruthOf(std::vector<float> ranges) {
  GroundTruth t;
  t.valid = true;
  t.hazard_range_m = std::move(ranges);
  return t;
}

TEST(ScoringTest, ToleranceIsTheLargerOfFiveCentimetresAndTenPercent) {
  EXPECT_DOUBLE_EQ(HitTolerance(0.3), 0.05);
  EXPECT_DOUBLE_EQ(HitTolerance(2.0), 0.2);
}

TEST(ScoringTest, ClassifiesHitMissedAndFalseObstacleBeams) {
  DetectionScore score;
  ScoreScan(ScanOf({0.52f, 0.70f, 0.30f, 1.0f, kInf, kNaN}),
            TruthOf({0.50f, 0.50f, 0.50f, kInf, kInf, 0.40f}), &score);
  EXPECT_EQ(score.hazard_beams, 4u);
  EXPECT_EQ(score.hit, 1u);
  EXPECT_EQ(score.missed, 2u) << "farther than the hazard, and NaN read naively as free";
  EXPECT_EQ(score.false_obstacle, 2u) << "nearer than the hazard, and finite on a free beam";
  EXPECT_EQ(score.free_beams, 2u);
  EXPECT_NEAR(score.mean_error_m(), 0.02, 1e-6);
}

// Each camera's beams are scored against the hazards in its own view: a camera that misses what
// only it can see is caught even when the other camera or the laser covers the merged scan.
TEST(ScoringTest, ScoreSinkScoresEachCameraAgainstItsOwnView) {
  CycleSlot slot;
  slot.truth = TruthOf({0.50f, 0.80f, kInf});
  slot.truth.camera_hazard_range_m = {{0.50f, kInf, kInf}, {0.60f, 0.80f, kInf}};
  slot.scan = ScanOf({0.50f, 0.80f, kInf});
  slot.results[0].beam_range_m = {0.51f, kInf, 0.40f};  // hit, free, false obstacle
  slot.results[1].beam_range_m = {kInf, 0.81f, kInf};   // missed, hit, free
  ScoreSink sink;
  sink.Consume(slot);
  EXPECT_EQ(sink.score().hit, 2u);
  const DetectionScore& left = sink.camera_scores()[0];
  EXPECT_EQ(left.scans, 1u);
  EXPECT_EQ(left.hazard_beams, 1u);
  EXPECT_EQ(left.hit, 1u);
  EXPECT_EQ(left.false_obstacle, 1u);
  const DetectionScore& right = sink.camera_scores()[1];
  EXPECT_EQ(right.hazard_beams, 2u);
  EXPECT_EQ(right.hit, 1u);
  EXPECT_EQ(right.missed, 1u);
  // The scans that see something (2 hazard beams) and find it (half of them hits).
  EXPECT_EQ(left.scans_seeing, 0u) << "one hazard beam is not enough to judge";
  EXPECT_EQ(right.scans_seeing, 1u);
  EXPECT_EQ(right.scans_detecting, 0u) << "one hit needs a second";
  EXPECT_EQ(sink.score().scans_seeing, 1u);
  EXPECT_EQ(sink.score().scans_detecting, 1u);
}

TEST(ScoringTest, ScoreSinkWithoutPerCameraTruthScoresOnlyTheScan) {
  CycleSlot slot;
  slot.truth = TruthOf({0.50f});
  slot.scan = ScanOf({0.50f});
  slot.results[0].beam_range_m = {kInf};
  ScoreSink sink;
  sink.Consume(slot);
  EXPECT_EQ(sink.score().hit, 1u);
  EXPECT_EQ(sink.camera_scores()[0].scans, 0u);
  EXPECT_EQ(sink.camera_scores()[1].scans, 0u);
}

}  // namespace
}  // namespace tofguard::robot
