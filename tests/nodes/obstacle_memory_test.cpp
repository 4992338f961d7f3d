#include "nodes/obstacle_memory.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace tofguard::nodes {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The default robot (config/robots/default.yaml): two portrait cameras 0.40 m up, 45 deg down,
// 5 deg outwards, whose floor view begins ~0.37 m ahead of base_link; the laser at x = 0.18.
struct Robot {
  LaserConfig laser;
  std::vector<CameraConfig> cameras;
  Footprint footprint{0.25, 0.25, 0.19};
  Robot() {
    laser.mount.x_m = 0.18;
    for (int side : {1, -1}) {
      CameraConfig c;
      c.intrinsics.rotation_deg = 90;
      c.intrinsics.mirror = true;
      c.mount.x_m = 0.18;
      c.mount.y_m = 0.08 * side;
      c.mount.z_m = 0.40;
      c.mount.yaw_rad = 5.0 * kDeg * side;
      c.mount.pitch_rad = 45.0 * kDeg;
      cameras.push_back(c);
    }
  }
};

VirtualScan EmptyScan(const LaserConfig& laser) {
  VirtualScan s;
  s.angle_min_rad = static_cast<float>(laser.first_angle_rad);
  s.angle_increment_rad = static_cast<float>(laser.angle_step_rad);
  s.range_max_m = static_cast<float>(laser.max_range_m);
  const int n = laser.beams;
  s.laser_range_m.assign(n, INFINITY);
  s.tof_range_m.assign(n, INFINITY);
  s.tof_sensor.assign(n, -1);
  s.range_m.assign(n, INFINITY);
  s.source.assign(n, BeamSource::kNone);
  s.degraded.assign(n, 0);
  s.remembered.assign(n, 0);
  return s;
}

// A camera obstacle at the base-frame point (x, y), on the beam nearest to it.
int AddObstacle(const LaserConfig& laser, double x, double y, int camera, VirtualScan* s) {
  const double dx = x - laser.mount.x_m, dy = y - laser.mount.y_m;
  const int b = static_cast<int>(
      std::lround((std::atan2(dy, dx) - laser.first_angle_rad) / laser.angle_step_rad));
  const float r = static_cast<float>(std::hypot(dx, dy));
  s->tof_range_m[b] = r;
  s->tof_sensor[b] = static_cast<int8_t>(camera);
  s->range_m[b] = r;
  s->source[b] = CameraSource(camera);
  return b;
}

OdometryPose At(double x, double y, double yaw_deg, int cycle) {
  return OdometryPose{true, cycle * 100'000'000LL, x, y, yaw_deg * kDeg};
}

// On, keeping what was seen once (the sightings test below sets its own).
ObstacleMemoryOptions On() {
  ObstacleMemoryOptions o;
  o.enabled = true;
  o.min_sightings = 1;
  return o;
}

const bool kBothOk[] = {true, true};

TEST(ObstacleMemoryTest, KeepsAPointAfterItLeavesTheView) {
  const Robot robot;
  ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
  ASSERT_TRUE(memory.InView(0, 0.60, 0.0, 3.0));
  ASSERT_FALSE(memory.InView(0, 0.30, 0.0, 3.0)) << "below the view's near edge";

  VirtualScan seen = EmptyScan(robot.laser);
  AddObstacle(robot.laser, 0.60, 0.0, 0, &seen);
  memory.Update(On(), At(0, 0, 0, 0), kBothOk, &seen);
  EXPECT_EQ(seen.remembered[180], 0) << "a point in view is the camera's own";

  // 0.30 m on the obstacle lies under the near edge, and the cameras report nothing.
  VirtualScan later = EmptyScan(robot.laser);
  const MemoryReport report = memory.Update(On(), At(0.30, 0, 0, 1), kBothOk, &later);
  EXPECT_EQ(report.merged_beams, 1);
  EXPECT_EQ(later.remembered[180], 1);
  EXPECT_NEAR(later.range_m[180], 0.60 - 0.30 - 0.18, 1e-4) << "moved by the odometry";
  EXPECT_EQ(later.source[180], CameraSource(0));

  // Without memory the same scan stays empty.
  VirtualScan off = EmptyScan(robot.laser);
  memory.Update(ObstacleMemoryOptions{}, At(0.30, 0, 0, 1), kBothOk, &off);
  EXPECT_TRUE(std::isinf(off.range_m[180]));
}

TEST(ObstacleMemoryTest, MovesThePointUnderAKnownRotationAndTranslation) {
  const Robot robot;
  ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
  VirtualScan seen = EmptyScan(robot.laser);
  AddObstacle(robot.laser, 0.55, 0.12, 1, &seen);
  memory.Update(On(), At(1.0, 2.0, 30.0, 0), kBothOk, &seen);
  ASSERT_EQ(memory.points().size(), 1u);
  const double px = memory.points()[0].x_m, py = memory.points()[0].y_m;

  // Drive 0.2 m along the heading of 30 deg and turn 90 deg left: the point is then beside the
  // robot on its right, out of view.
  const double c30 = std::cos(30 * kDeg), s30 = std::sin(30 * kDeg);
  VirtualScan later = EmptyScan(robot.laser);
  memory.Update(On(), At(1.0 + 0.2 * c30, 2.0 + 0.2 * s30, 120.0, 1), kBothOk, &later);
  ASSERT_EQ(memory.points().size(), 1u);
  // In the new frame: translate by -0.2 along x, then rotate by -90 deg.
  const double x = px - 0.2, y = py;
  EXPECT_NEAR(memory.points()[0].x_m, y, 1e-5);
  EXPECT_NEAR(memory.points()[0].y_m, -x, 1e-5);
  EXPECT_NEAR(memory.points()[0].travel_m, 0.2, 1e-5);
}

TEST(ObstacleMemoryTest, APointSeenFreeAgainIsForgotten) {
  const Robot robot;
  ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
  VirtualScan seen = EmptyScan(robot.laser);
  AddObstacle(robot.laser, 0.60, 0.0, 0, &seen);
  memory.Update(On(), At(0, 0, 0, 0), kBothOk, &seen);
  VirtualScan later = EmptyScan(robot.laser);
  memory.Update(On(), At(0.30, 0, 0, 1), kBothOk, &later);
  ASSERT_EQ(later.remembered[180], 1);

  // Backing up brings the place into view again, and the cameras see floor there.
  VirtualScan back = EmptyScan(robot.laser);
  memory.Update(On(), At(0.0, 0, 0, 2), kBothOk, &back);
  EXPECT_EQ(back.remembered[180], 0);
  EXPECT_TRUE(memory.points().empty());
}

TEST(ObstacleMemoryTest, AgeTravelReachAndLostOdometryForget) {
  const Robot robot;
  auto remembered_after = [&](const ObstacleMemoryOptions& o, const OdometryPose& second,
                              const bool* camera_ok) {
    ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
    VirtualScan seen = EmptyScan(robot.laser);
    AddObstacle(robot.laser, 0.60, 0.0, 0, &seen);
    memory.Update(o, At(0, 0, 0, 0), kBothOk, &seen);
    VirtualScan later = EmptyScan(robot.laser);
    memory.Update(o, second, std::span(camera_ok, 2), &later);
    return later.remembered[180] != 0;
  };
  EXPECT_TRUE(remembered_after(On(), At(0.30, 0, 0, 1), kBothOk));
  ObstacleMemoryOptions young = On();
  young.max_age_s = 0.5;
  OdometryPose late = At(0.30, 0, 0, 1);
  late.stamp_ns = 600'000'000;
  EXPECT_FALSE(remembered_after(young, late, kBothOk)) << "older than max_age_s";
  ObstacleMemoryOptions short_trip = On();
  short_trip.max_travel_m = 0.2;
  EXPECT_FALSE(remembered_after(short_trip, At(0.30, 0, 0, 1), kBothOk)) << "driven too far";
  OdometryPose lost = At(0.30, 0, 0, 1);
  lost.valid = false;
  EXPECT_FALSE(remembered_after(On(), lost, kBothOk)) << "no odometry: the map cannot move";
  EXPECT_FALSE(remembered_after(On(), At(3.0, 0, 0, 1), kBothOk)) << "a jump clears the map";

  // A camera that is out does not see the place free: a point in its view is kept.
  ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
  VirtualScan seen = EmptyScan(robot.laser);
  AddObstacle(robot.laser, 0.60, 0.0, 0, &seen);
  memory.Update(On(), At(0, 0, 0, 0), kBothOk, &seen);
  VirtualScan blind = EmptyScan(robot.laser);
  const bool both_out[] = {false, false};
  memory.Update(On(), At(0.01, 0, 0, 1), both_out, &blind);
  EXPECT_EQ(blind.remembered[180], 1);
}

// A report in fewer than min_sightings cycles (noise at the near edge of the view) is not kept
// once out of view, and neither is one that moves with the robot (what its pitching makes of
// the floor at the near edge); an object standing still, reported as often, is.
TEST(ObstacleMemoryTest, OnlyAPlaceReportedOftenEnoughIsKeptOutOfView) {
  const Robot robot;
  ObstacleMemoryOptions o = On();
  o.min_sightings = 3;
  // (cycles reported, metres the reported point moves along with the robot per cycle)
  for (const auto& [sightings, follows] : {std::pair{2, 0.0}, {3, 0.0}, {3, 0.03}}) {
    ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
    for (int k = 0; k < sightings; ++k) {
      const double robot_x = 0.03 * k;
      VirtualScan seen = EmptyScan(robot.laser);
      // In the robot's frame: standing still in the world, or keeping pace with the robot.
      AddObstacle(robot.laser, 0.60 - robot_x + follows * k, 0.0, 0, &seen);
      memory.Update(o, At(robot_x, 0, 0, k), kBothOk, &seen);
    }
    VirtualScan later = EmptyScan(robot.laser);
    memory.Update(o, At(0.30, 0, 0, sightings), kBothOk, &later);
    const bool kept = sightings == 3 && follows == 0.0;
    EXPECT_EQ(later.remembered[180], kept ? 1 : 0)
        << sightings << " sighting(s), moving " << follows << " m per cycle";
  }
}

TEST(ObstacleMemoryTest, BlockedPlaceholdersAreNotRemembered) {
  const Robot robot;
  ObstacleMemory memory(robot.laser, robot.cameras, robot.footprint);
  VirtualScan seen = EmptyScan(robot.laser);
  const int b = AddObstacle(robot.laser, 0.60, 0.0, 0, &seen);
  seen.degraded[b] = 1;  // the camera's blocked sector, not a measurement
  memory.Update(On(), At(0, 0, 0, 0), kBothOk, &seen);
  EXPECT_TRUE(memory.points().empty());
}

TEST(ObstacleMemoryOptionsTest, AreValidatedByName) {
  ObstacleMemoryOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.reach_m = -1.0;
  EXPECT_NE(o.Validate().find("memory.reach_m"), std::string::npos) << o.Validate();
}

}  // namespace
}  // namespace tofguard::nodes
