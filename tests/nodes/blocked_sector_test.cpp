#include "nodes/blocked_sector.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The default robot's left camera: 0.40 m high, 45 deg down, 5 deg outwards, portrait.
PixelGeometry LeftCamera() { return test::DefaultLeftCameraGeometry(); }

TEST(BlockedSectorTest, CoversTheCamerasViewWithoutGapsAtItsNearEdge) {
  LaserConfig laser;  // the default robot's: at x = 0.18 m, 361 beams over 180 deg
  laser.mount.x_m = 0.18;
  const BeamGeometry beams = BeamGeometry::FromLaser(laser);
  std::vector<float> near_edge;
  ComputeBlockedSector(LeftCamera(), beams, &near_edge);
  ASSERT_EQ(near_edge.size(), 361u);
  int first = -1;
  int last = -1;
  for (int i = 0; i < 361; ++i) {
    if (!std::isfinite(near_edge[i])) continue;
    if (first < 0) first = i;
    last = i;
    // The view's near edge lies 0.18 m ahead of the laser; nothing is nearer, nothing past 1 m.
    EXPECT_GT(near_edge[i], 0.17f) << "beam " << i;
    EXPECT_LT(near_edge[i], 1.0f) << "beam " << i;
  }
  // Left camera: from just right of straight ahead to about 50 deg left.
  EXPECT_GT(beams.angle_min_rad + first * beams.angle_increment_rad, -12.0 * kDeg);
  EXPECT_LT(beams.angle_min_rad + last * beams.angle_increment_rad, 60.0 * kDeg);
  EXPECT_GT(last - first, 80);
  for (int i = first; i <= last; ++i) EXPECT_TRUE(std::isfinite(near_edge[i])) << "gap at " << i;
}

}  // namespace
}  // namespace tofguard::nodes
