#include "hw/sim_laser.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultLaser;
using testing::SceneFromYaml;

constexpr int kAhead = 180;  // beam 180 of 361 points straight ahead (0 deg)

const char* kWallAt2m =
    "walls:\n  - {x1_m: 2.05, y1_m: -3, x2_m: 2.05, y2_m: 3, height_m: 1, thickness_m: 0.1, "
    "reflectivity: 0.6}\n";

LaserScan Scan(const LaserConfig& config, std::shared_ptr<const Scene> scene, uint64_t cycle = 0) {
  SimLaser laser(config, std::move(scene));
  LaserScan scan;
  EXPECT_TRUE(laser.Acquire(cycle, 1234, &scan));
  return scan;
}

TEST(SimLaserTest, SeesAWallAtItsRangeWithinNoise) {
  const LaserConfig config = DefaultLaser();
  const LaserScan scan = Scan(config, SceneFromYaml(kWallAt2m));
  EXPECT_NEAR(scan.ranges_m[kAhead], 2.0 - 0.18, 4 * config.noise_sd_m);
  // 30 deg to the left the beam meets the wall farther out.
  EXPECT_NEAR(scan.ranges_m[kAhead + 60], (2.0 - 0.18) / std::cos(M_PI / 6), 4 * config.noise_sd_m);
}

TEST(SimLaserTest, DoesNotSeeA15cmBoxBelowItsScanPlane) {
  const LaserScan scan =
      Scan(DefaultLaser(), SceneFromYaml(std::string(kWallAt2m) +
                                         "boxes:\n  - {x_m: 0.575, y_m: 0, size_x_m: 0.15, "
                                         "size_y_m: 0.15, height_m: 0.15, reflectivity: 0.9}\n"));
  EXPECT_NEAR(scan.ranges_m[kAhead], 1.82, 0.05);  // the wall behind it
}

TEST(SimLaserTest, SeesABoxTallerThanItsScanPlane) {
  const LaserScan scan =
      Scan(DefaultLaser(), SceneFromYaml("boxes:\n  - {x_m: 0.575, y_m: 0, size_x_m: 0.15, "
                                         "size_y_m: 0.15, height_m: 0.5, reflectivity: 0.9}\n"));
  EXPECT_NEAR(scan.ranges_m[kAhead], 0.50 - 0.18, 0.05);
}

TEST(SimLaserTest, ReadsInfinityWhenNothingIsWithinRange) {
  const LaserScan scan = Scan(DefaultLaser(), std::make_shared<const Scene>());
  for (float r : scan.ranges_m) EXPECT_EQ(r, kInf);
}

TEST(SimLaserTest, FillsTheScanGeometryFromTheConfig) {
  const LaserScan scan = Scan(DefaultLaser(), std::make_shared<const Scene>(), 9);
  EXPECT_EQ(scan.ranges_m.size(), 361u);
  EXPECT_EQ(scan.cycle, 9u);
  EXPECT_EQ(scan.stamp_ns, 1234);
  EXPECT_FLOAT_EQ(scan.angle_min_rad, -M_PI / 2);
  EXPECT_FLOAT_EQ(scan.angle_increment_rad, 0.5 * M_PI / 180);
  EXPECT_FLOAT_EQ(scan.range_max_m, 8.0f);
}

TEST(SimLaserTest, NoiseDependsOnlyOnSeedCycleAndBeam) {
  const auto scene = SceneFromYaml(kWallAt2m);
  const LaserConfig config = DefaultLaser();
  SimLaser laser(config, scene);
  LaserScan scan;
  ASSERT_TRUE(laser.Acquire(8, 0, &scan));
  ASSERT_TRUE(laser.Acquire(3, 0, &scan));
  const float* data = scan.ranges_m.data();
  EXPECT_EQ(scan.ranges_m, Scan(config, scene, 3).ranges_m);
  EXPECT_NE(scan.ranges_m, Scan(config, scene, 4).ranges_m);
  ASSERT_TRUE(laser.Acquire(4, 0, &scan));
  EXPECT_EQ(scan.ranges_m.data(), data);  // buffer reused
}

}  // namespace
}  // namespace tofguard::hw
