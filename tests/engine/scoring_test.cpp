#include "engine/scoring.h"

#include <gtest/gtest.h>

namespace tofguard::engine {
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

}  // namespace
}  // namespace tofguard::engine
