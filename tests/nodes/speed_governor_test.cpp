#include "nodes/speed_governor.h"

#include <gtest/gtest.h>

namespace tofguard::nodes {
namespace {

TEST(SpeedGovernorTest, ReproducesTheThesisWorkedValues) {
  // SPEC §4, a = 0.5 m/s^2, s = 0.9 m.
  EXPECT_NEAR(MaxSafeSpeed(0.10, 0.9, 0.5), 0.900, 0.005);
  EXPECT_NEAR(MaxSafeSpeed(0.77, 0.9, 0.5), 0.640, 0.005);
  EXPECT_NEAR(MaxSafeSpeed(0.20, 0.9, 0.5), 0.850, 0.005);
}

TEST(SpeedGovernorTest, ReproducesTable5_2) {
  EXPECT_NEAR(MaxSafeSpeed(0.20, 0.25, 0.5), 0.410, 0.005);
  EXPECT_NEAR(MaxSafeSpeed(0.20, 0.50, 0.5), 0.610, 0.005);
  EXPECT_NEAR(MaxSafeSpeed(0.77, 0.25, 0.5), 0.250, 0.005);
  EXPECT_NEAR(MaxSafeSpeed(0.77, 0.50, 0.5), 0.420, 0.005);
}

TEST(SpeedGovernorTest, StopsWithinTheDetectionDistance) {
  const double t = 0.3, s = 0.6, a = 0.8;
  const double v = MaxSafeSpeed(t, s, a);
  EXPECT_NEAR(v * t + v * v / (2 * a), s, 1e-12);
}

TEST(SpeedGovernorTest, NoDistanceMeansStop) {
  EXPECT_EQ(MaxSafeSpeed(0.1, 0.0, 0.5), 0.0);
  EXPECT_EQ(MaxSafeSpeed(0.1, -1.0, 0.5), 0.0);
}

TEST(SpeedGovernorTest, ValidateNamesTheOption) {
  SpeedGovernorOptions o;
  o.deceleration_mps2 = 0.0;
  EXPECT_NE(o.Validate().find("speed.deceleration_mps2"), std::string::npos);
  EXPECT_EQ(SpeedGovernorOptions().Validate(), "");
}

TEST(SpeedGovernorTest, OneCameraOutLowersTheSpeedAndTheLaserOrBothCamerasOutStop) {
  EXPECT_DOUBLE_EQ(GovernedSpeed(0.4, 0, 2, false, 0.5), 0.4);
  EXPECT_DOUBLE_EQ(GovernedSpeed(0.4, 1, 2, false, 0.5), 0.2);
  EXPECT_DOUBLE_EQ(GovernedSpeed(0.4, 2, 2, false, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(GovernedSpeed(0.4, 0, 2, true, 0.5), 0.0);
}

}  // namespace
}  // namespace tofguard::nodes
