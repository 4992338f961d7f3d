#include "planner/cdl_planner.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace tofguard::planner {
namespace {

// A laser at the robot's centre, 361 beams over -90..90 deg, nothing within range.
VirtualScan OpenScan() {
  VirtualScan scan;
  scan.angle_min_rad = static_cast<float>(-std::numbers::pi / 2);
  scan.angle_increment_rad = static_cast<float>(std::numbers::pi / 360);
  scan.range_max_m = 4.0f;
  scan.range_m.assign(361, INFINITY);
  scan.max_speed_mps = 1.0;
  return scan;
}

// A wall across the path `x` ahead of the laser, from y0 to y1.
void AddWall(VirtualScan* scan, double x, double y0, double y1) {
  for (size_t i = 0; i < scan->range_m.size(); ++i) {
    const double a = scan->angle_min_rad + i * scan->angle_increment_rad;
    if (std::cos(a) <= 0.0) continue;
    const double y = x * std::tan(a);
    if (y >= y0 && y <= y1) scan->range_m[i] = static_cast<float>(x / std::cos(a));
  }
}

Footprint Robot() { return Footprint{0.25, 0.25, 0.19}; }

TEST(FreePathTest, StraightAheadIsTheGapToAWallLessFrontAndMargin) {
  PlannerOptions o;
  VirtualScan scan = OpenScan();
  AddWall(&scan, 1.0, -0.5, 0.5);
  const auto points = ScanPoints(scan, Mount{});
  const double free = FreePathLength(points, Robot(), 0.0, o);
  EXPECT_NEAR(free, 1.0 - 0.25 - o.margin_m, o.step_m + 1e-9);
  // Turning hard left, the wall's right part is passed by: a longer free path.
  EXPECT_GT(FreePathLength(points, Robot(), o.max_curvature_per_m, o), free);
  // A point inside the footprint: nothing is free.
  EXPECT_EQ(FreePathLength({Eigen::Vector2d(0.1, 0.0)}, Robot(), 0.0, o), 0.0);
}

TEST(FreePathTest, ThePointsComeFromTheLasersMount) {
  VirtualScan scan = OpenScan();
  scan.range_m[180] = 1.0f;  // straight ahead of the laser
  Mount laser;
  laser.x_m = 0.18;
  const auto points = ScanPoints(scan, laser);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x(), 1.18, 1e-6);
  EXPECT_NEAR(points[0].y(), 0.0, 1e-6);
}

TEST(CdlPlannerTest, DrivesStraightAtAGoalAheadInTheOpen) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  const Command c = planner.Plan(OpenScan(), Motion{0.4, 0.0}, {3.0, 0.0}, 0.1);
  EXPECT_NEAR(c.v_mps, 0.4, 1e-9);
  EXPECT_NEAR(c.w_radps, 0.0, 1e-9);
  EXPECT_FALSE(c.goal_reached);
}

TEST(CdlPlannerTest, TurnsTowardAGoalToTheLeft) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  const Command c = planner.Plan(OpenScan(), Motion{0.2, 0.0}, {1.0, 1.0}, 0.1);
  EXPECT_GT(c.w_radps, 0.0);
  EXPECT_GT(c.v_mps, 0.0);
}

TEST(CdlPlannerTest, GoesAroundABoxInThePath) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  VirtualScan scan = OpenScan();
  AddWall(&scan, 0.8, -0.15, 0.15);  // a 30 cm box front 0.8 m ahead, the goal behind it
  const Command c = planner.Plan(scan, Motion{0.3, 0.0}, {3.0, 0.0}, 0.1);
  EXPECT_GT(c.v_mps, 0.0);
  EXPECT_NE(c.curvature_per_m, 0.0) << "an arc past the box";
  EXPECT_GE(c.free_m, 0.8 - 0.25);
}

TEST(CdlPlannerTest, EverySpeedCommandedStopsWithinItsFreePath) {
  PlannerOptions o;
  CdlPlanner planner(o, Robot(), Mount{});
  for (double wall = 0.35; wall < 2.0; wall += 0.05) {
    VirtualScan scan = OpenScan();
    AddWall(&scan, wall, -2.0, 2.0);  // wall across everything ahead
    const Command c = planner.Plan(scan, Motion{0.4, 0.0}, {3.0, 0.0}, 0.1);
    const double stop = c.v_mps * 0.1 + c.v_mps * c.v_mps / (2.0 * o.deceleration_mps2);
    EXPECT_LE(stop, c.free_m + 1e-9) << "wall at " << wall;
  }
}

// Closed loop on an ideal robot (the command is driven for one period at the planner's own
// limits): toward a wall 2 m ahead with the scan's governed speed at 0.25 m/s, the speed never
// exceeds the governor's and the robot stops before the wall, with its margin kept.
TEST(CdlPlannerTest, StopsBeforeAWallAtTheGovernedSpeed) {
  const PlannerOptions o;
  CdlPlanner planner(o, Robot(), Mount{});
  double x = 0.0, v = 0.0, top = 0.0;
  const double wall = 2.0, period = 0.1;
  for (int k = 0; k < 120; ++k) {
    VirtualScan scan = OpenScan();
    scan.max_speed_mps = 0.25;
    AddWall(&scan, wall - x, -2.0, 2.0);
    const Command c = planner.Plan(scan, Motion{v, 0.0}, {5.0 - x, 0.0}, period);
    EXPECT_LE(c.v_mps, 0.25 + 1e-9) << "cycle " << k;
    // One period at the commanded speed, reached at the planner's limits.
    const double v1 = c.v_mps >= v ? std::min(c.v_mps, v + o.acceleration_mps2 * period)
                                   : std::max(c.v_mps, v - o.deceleration_mps2 * period);
    x += 0.5 * (v + v1) * period;
    v = v1;
    top = std::max(top, v);
    ASSERT_LE(x + Robot().front_m, wall) << "hit the wall at cycle " << k;
  }
  EXPECT_NEAR(top, 0.25, 1e-9) << "it drives at the governed speed";
  EXPECT_EQ(v, 0.0);
  EXPECT_GE(wall - (x + Robot().front_m), o.margin_m) << "the margin is kept";
  EXPECT_LE(wall - (x + Robot().front_m), o.margin_m + o.stop_short_m + 0.05) << "not far short";
}

TEST(CdlPlannerTest, AStopScanOrAWallAtTheBumperStopsIt) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  VirtualScan stop = OpenScan();
  stop.max_speed_mps = 0.0;  // the fail-safe
  EXPECT_EQ(planner.Plan(stop, Motion{0.0, 0.0}, {3.0, 0.0}, 0.1).v_mps, 0.0);
  VirtualScan wall = OpenScan();
  AddWall(&wall, 0.30, -2.0, 2.0);
  const Command c = planner.Plan(wall, Motion{0.0, 0.0}, {3.0, 0.0}, 0.1);
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_EQ(c.w_radps, 0.0) << "the wall is within the turning circle";
  EXPECT_EQ(c.free_m, 0.0);
  EXPECT_EQ(c.note, "blocked");
}

// A goal behind: turned to on the spot while nothing is within the footprint's turning circle
// (0.38 m with the margin); with something there, not.
TEST(CdlPlannerTest, TurnsOnTheSpotTowardAGoalBehindWhereThatIsSafe) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  const Command c = planner.Plan(OpenScan(), Motion{0.0, 0.0}, {-1.0, 0.5}, 0.1);
  EXPECT_EQ(c.v_mps, 0.0);
  EXPECT_GT(c.w_radps, 0.0);
  EXPECT_EQ(c.note, "turning on the spot");
  VirtualScan near = OpenScan();
  AddWall(&near, 0.30, 0.10, 0.20);  // at the front corner
  const Command d = planner.Plan(near, Motion{0.0, 0.0}, {-1.0, 0.5}, 0.1);
  EXPECT_NE(d.note, "turning on the spot");
}

TEST(CdlPlannerTest, AGoalWithinToleranceIsReached) {
  CdlPlanner planner(PlannerOptions{}, Robot(), Mount{});
  const Command c = planner.Plan(OpenScan(), Motion{0.1, 0.0}, {0.05, 0.0}, 0.1);
  EXPECT_TRUE(c.goal_reached);
  EXPECT_EQ(c.v_mps, 0.0);
}

TEST(PlannerOptionsTest, AreValidatedByName) {
  PlannerOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.step_m = 5.0;
  EXPECT_NE(o.Validate().find("planner.step_m"), std::string::npos);
  o = PlannerOptions{};
  o.curvatures = 20;  // straight ahead would not be a candidate
  EXPECT_NE(o.Validate().find("planner.curvatures"), std::string::npos);
}

}  // namespace
}  // namespace tofguard::planner
