#include "hw/drive_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tofguard::hw {
namespace {

TEST(DiffDriveTest, ReachesTheCommandedSpeedAtItsAccelerationAndBrakesAtItsDeceleration) {
  DriveLimits limits;
  limits.acceleration_mps2 = 0.5;
  limits.deceleration_mps2 = 1.0;
  DiffDrive drive(Pose2{}, limits);
  drive.Step(0.4, 0.0, 0.1);
  EXPECT_NEAR(drive.v_mps(), 0.05, 1e-12);
  for (int i = 0; i < 20; ++i) drive.Step(0.4, 0.0, 0.1);
  EXPECT_NEAR(drive.v_mps(), 0.4, 1e-12);
  drive.Step(0.0, 0.0, 0.1);
  EXPECT_NEAR(drive.v_mps(), 0.3, 1e-12);
  EXPECT_NEAR(drive.pose().y_m, 0.0, 1e-12);
  EXPECT_GT(drive.pose().x_m, 0.0);
}

TEST(DiffDriveTest, AConstantArcEndsOnItsCircle) {
  DriveLimits limits;
  limits.acceleration_mps2 = 100.0;
  limits.yaw_acceleration_radps2 = 100.0;
  DiffDrive drive(Pose2{}, limits);
  drive.Step(0.5, 0.5, 0.01);  // up to speed (radius 1 m)
  const Pose2 start = drive.pose();
  for (int i = 0; i < 314; ++i) drive.Step(0.5, 0.5, 0.01);  // a quarter turn and a bit
  // The circle's centre is 1 m to the left of the start.
  const Pose2 centre = Compose(start, Pose2{0.0, 1.0, 0.0});
  EXPECT_NEAR(std::hypot(drive.pose().x_m - centre.x_m, drive.pose().y_m - centre.y_m), 1.0, 1e-3);
}

TEST(WheelOdometryTest, DriftsDeterministicallyWithTheDistance) {
  OdometryDrift drift;
  WheelOdometry a(Pose2{}, drift), b(Pose2{}, drift);
  for (int i = 0; i < 100; ++i) {
    a.Update(0.04, 0.0);
    b.Update(0.04, 0.0);
  }
  EXPECT_EQ(a.pose().x_m, b.pose().x_m);
  EXPECT_EQ(a.pose().y_m, b.pose().y_m);
  EXPECT_NEAR(a.distance_m(), 4.0 * 1.01, 1e-9);  // 1 % long
  EXPECT_NE(a.pose().yaw_rad, 0.0);               // a heading error
  EXPECT_LT(std::abs(a.pose().yaw_rad), 0.1);     // of a plausible size: sd 0.02 rad at 4 m
  drift.seed = 2;
  WheelOdometry c(Pose2{}, drift);
  for (int i = 0; i < 100; ++i) c.Update(0.04, 0.0);
  EXPECT_NE(c.pose().yaw_rad, a.pose().yaw_rad);
}

SceneSpec BoxAt(double x, double y, double height) {
  SceneSpec spec;
  Box box;
  box.x_m = x;
  box.y_m = y;
  box.size_x_m = 0.1;
  box.size_y_m = 0.1;
  box.height_m = height;
  spec.boxes.push_back(box);
  return spec;
}

TEST(FootprintContactTest, AnObjectUnderTheFootprintIsTouchedALowOneIsDrivenOver) {
  const Footprint f{0.25, 0.25, 0.19};
  const Scene box(BoxAt(0.30, 0.0, 0.06));  // 6 cm box, its near face 0.25 m ahead
  EXPECT_TRUE(FootprintContact(box, Pose2{0.01, 0.0, 0.0}, f).any);
  EXPECT_FALSE(FootprintContact(box, Pose2{-0.02, 0.0, 0.0}, f).any);
  // Beside the robot after a turn: a side contact.
  const Scene beside(BoxAt(0.0, 0.22, 0.04));
  const Contact side = FootprintContact(beside, Pose2{}, f);
  EXPECT_TRUE(side.any);
  EXPECT_FALSE(side.drop);
  EXPECT_NEAR(side.height_m, 0.04, 1e-9);
  const Scene cable(BoxAt(0.0, 0.0, 0.015));  // a flat cable: under the clearance
  EXPECT_FALSE(FootprintContact(cable, Pose2{}, f).any);
}

TEST(FootprintContactTest, AWheelOverADropFalls) {
  SceneSpec spec;
  Drop drop;
  drop.x_min_m = 0.2;
  drop.x_max_m = 2.0;
  drop.y_min_m = -2.0;
  drop.y_max_m = 2.0;
  drop.depth_m = 0.12;
  spec.drops.push_back(drop);
  const Scene curb(spec);
  const Footprint f{0.25, 0.25, 0.19};
  EXPECT_FALSE(FootprintContact(curb, Pose2{-0.10, 0.0, 0.0}, f).any);
  const Contact caster = FootprintContact(curb, Pose2{0.0, 0.0, 0.0}, f);  // front over the edge
  EXPECT_TRUE(caster.any);
  EXPECT_TRUE(caster.drop);
  EXPECT_NEAR(caster.height_m, -0.12, 1e-9);
}

}  // namespace
}  // namespace tofguard::hw
