#include "nodes/merge.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace tofguard::nodes {
namespace {

LaserScan Laser(std::vector<float> ranges_m) {
  LaserScan scan;
  scan.cycle = 42;
  scan.stamp_ns = 1'000'000'007;
  scan.angle_min_rad = -1.5707964f;
  scan.angle_increment_rad = 0.008726646f;
  scan.range_max_m = 8.0f;
  scan.ranges_m = std::move(ranges_m);
  return scan;
}

CameraResult Camera(int sensor_id, std::vector<float> beam_range_m) {
  CameraResult result;
  result.sensor_id = sensor_id;
  result.beam_range_m = std::move(beam_range_m);
  return result;
}

VirtualScan Merge(const LaserScan& laser, std::vector<const CameraResult*> cameras) {
  VirtualScan out;
  MergeScan(laser, cameras, MergeOptions{}, &out);
  return out;
}

using S = BeamSource;

TEST(MergeTest, WithoutCamerasTheScanIsTheLaser) {
  const VirtualScan v = Merge(Laser({1.0f, 2.5f}), {});
  EXPECT_EQ(v.range_m, (std::vector<float>{1.0f, 2.5f}));
  EXPECT_EQ(v.source, (std::vector<S>{S::kLaser, S::kLaser}));
  EXPECT_EQ(v.tof_range_m, (std::vector<float>{kInf, kInf}));
  EXPECT_EQ(v.tof_sensor, (std::vector<int8_t>{-1, -1}));
}

TEST(MergeTest, NanLaserBeamIsBlockedNotFree) {
  // Planners read NaN as free space (SPEC §8): the beam is an obstacle at 5 cm, from the laser.
  const VirtualScan v = Merge(Laser({kNaN}), {});
  EXPECT_FLOAT_EQ(v.range_m[0], 0.05f);
  EXPECT_EQ(v.source[0], S::kLaser);
  EXPECT_TRUE(std::isnan(v.laser_range_m[0]));  // the scan itself is kept as scanned
}

TEST(MergeTest, ALaserRangeThatIsNoMeasurementIsBlockedNotPassedOn) {
  // Beyond the scanner's 8 m, or negative: no scanner measures it; +inf and -inf are readings.
  const VirtualScan v = Merge(Laser({1e6f, -0.5f, 8.0f, kInf, -kInf}), {});
  EXPECT_FLOAT_EQ(v.range_m[0], 0.05f);
  EXPECT_FLOAT_EQ(v.range_m[1], 0.05f);
  EXPECT_EQ(v.range_m[2], 8.0f);
  EXPECT_EQ(v.range_m[3], kInf);
  EXPECT_EQ(v.range_m[4], -kInf);
  EXPECT_EQ(v.degraded, (std::vector<uint8_t>{1, 1, 0, 0, 0}));
  EXPECT_EQ(v.laser_range_m[0], 1e6f) << "the scan itself is kept as scanned";
}

TEST(MergeTest, NoReturnAnywhereIsFreeWithNoSource) {
  const CameraResult cam = Camera(0, {kInf});
  const VirtualScan v = Merge(Laser({kInf}), {&cam});
  EXPECT_EQ(v.range_m[0], kInf);
  EXPECT_EQ(v.source[0], S::kNone);
  EXPECT_EQ(v.tof_sensor[0], -1);
}

TEST(MergeTest, NearerCameraObstacleWins) {
  // A 15 cm box under the scan plane: the laser sees the wall at 3 m, the camera the box.
  const CameraResult cam = Camera(0, {0.25f, kInf});
  const VirtualScan v = Merge(Laser({3.0f, 3.0f}), {&cam});
  EXPECT_EQ(v.range_m, (std::vector<float>{0.25f, 3.0f}));
  EXPECT_EQ(v.source, (std::vector<S>{S::kCamera0, S::kLaser}));
  EXPECT_EQ(v.laser_range_m, (std::vector<float>{3.0f, 3.0f}));
  EXPECT_EQ(v.tof_range_m, (std::vector<float>{0.25f, kInf}));
  EXPECT_EQ(v.tof_sensor, (std::vector<int8_t>{0, -1}));
}

TEST(MergeTest, FartherCameraObstacleLosesButIsKept) {
  const CameraResult cam = Camera(1, {0.6f});
  const VirtualScan v = Merge(Laser({0.5f}), {&cam});
  EXPECT_EQ(v.range_m[0], 0.5f);
  EXPECT_EQ(v.source[0], S::kLaser);
  EXPECT_EQ(v.tof_range_m[0], 0.6f);
  EXPECT_EQ(v.tof_sensor[0], 1);
}

TEST(MergeTest, TieGoesToTheLaser) {
  const CameraResult cam = Camera(0, {0.5f});
  const VirtualScan v = Merge(Laser({0.5f}), {&cam});
  EXPECT_EQ(v.source[0], S::kLaser);
}

TEST(MergeTest, CameraNearerThanTheBlockedRangeWins) {
  const CameraResult cam = Camera(1, {0.03f});
  const VirtualScan v = Merge(Laser({kNaN}), {&cam});
  EXPECT_EQ(v.range_m[0], 0.03f);
  EXPECT_EQ(v.source[0], CameraSource(1));
}

TEST(MergeTest, CameraBehindTheBlockedRangeLosesToIt) {
  const CameraResult cam = Camera(1, {0.3f});
  const VirtualScan v = Merge(Laser({kNaN}), {&cam});
  EXPECT_FLOAT_EQ(v.range_m[0], 0.05f);
  EXPECT_EQ(v.source[0], S::kLaser);
}

TEST(MergeTest, NearestCameraPerBeamIsNamedBySensorId) {
  // The cameras come in any order; the source follows sensor_id, not the position in the list.
  const CameraResult right = Camera(1, {0.4f, 0.9f, kInf});
  const CameraResult left = Camera(0, {0.7f, 0.3f, kInf});
  const VirtualScan v = Merge(Laser({2.0f, 2.0f, 2.0f}), {&right, &left});
  EXPECT_EQ(v.tof_range_m, (std::vector<float>{0.4f, 0.3f, kInf}));
  EXPECT_EQ(v.tof_sensor, (std::vector<int8_t>{1, 0, -1}));
  EXPECT_EQ(v.source, (std::vector<S>{CameraSource(1), S::kCamera0, S::kLaser}));
}

TEST(MergeTest, TieBetweenCamerasGoesToTheEarlierOne) {
  const CameraResult a = Camera(1, {0.4f});
  const CameraResult b = Camera(0, {0.4f});
  EXPECT_EQ(Merge(Laser({2.0f}), {&a, &b}).tof_sensor[0], 1);
}

TEST(MergeTest, NanCameraEntryIsIgnored) {
  const CameraResult a = Camera(0, {kNaN});
  const CameraResult b = Camera(1, {0.4f});
  const VirtualScan v = Merge(Laser({2.0f}), {&a, &b});
  EXPECT_EQ(v.tof_range_m[0], 0.4f);
  EXPECT_EQ(v.tof_sensor[0], 1);
}

TEST(MergeTest, CopiesCycleStampAndBeamLayoutFromTheLaser) {
  const LaserScan laser = Laser({1.0f});
  const VirtualScan v = Merge(laser, {});
  EXPECT_EQ(v.cycle, 42u);
  EXPECT_EQ(v.stamp_ns, 1'000'000'007);
  EXPECT_EQ(v.angle_min_rad, laser.angle_min_rad);
  EXPECT_EQ(v.angle_increment_rad, laser.angle_increment_rad);
  EXPECT_EQ(v.range_max_m, 8.0f);
}

TEST(MergeTest, ReusesTheOutputBuffers) {
  const LaserScan laser = Laser(std::vector<float>(361, 2.0f));
  const CameraResult cam = Camera(0, std::vector<float>(361, 1.0f));
  const std::vector<const CameraResult*> cameras = {&cam};
  VirtualScan out;
  MergeScan(laser, cameras, {}, &out);
  const float* range = out.range_m.data();
  const BeamSource* source = out.source.data();
  MergeScan(laser, cameras, {}, &out);
  EXPECT_EQ(out.range_m.data(), range);
  EXPECT_EQ(out.source.data(), source);
}

TEST(MergeTest, CameraWithAnotherBeamCountIsRejected) {
  const CameraResult cam = Camera(0, {1.0f});
  EXPECT_THROW(Merge(Laser({2.0f, 2.0f}), {&cam}), cv::Exception);
}

TEST(MergeTest, CameraWithoutAValidSensorIdIsRejected) {
  const CameraResult cam = Camera(-1, {1.0f});
  EXPECT_THROW(Merge(Laser({2.0f}), {&cam}), cv::Exception);
}

TEST(MergeTest, DefaultOptionsAreValid) { EXPECT_EQ(MergeOptions{}.Validate(), ""); }

TEST(MergeTest, BlockedRangeOutOfRangeIsNamedInTheError) {
  MergeOptions options;
  options.laser_blocked_range_m = 0.0;  // 0 is not a range (REP-117)
  EXPECT_EQ(options.Validate(), "merge.laser_blocked_range_m must be in [0.01, 1], got 0");
}

TEST(MergeTest, FlagsNaNLaserBeamsAndAFailedCamerasPlaceholderDegraded) {
  const CameraResult ok = Camera(0, {kInf, 0.8f, kInf, kInf});
  CameraResult failed = Camera(1, {kInf, kInf, 0.3f, kInf});
  failed.source_failed = true;
  const VirtualScan v = Merge(Laser({kNaN, 2.0f, 2.0f, 2.0f}), {&ok, &failed});
  EXPECT_EQ(v.degraded, (std::vector<uint8_t>{1, 0, 1, 0}));
  EXPECT_TRUE(v.degraded_any);
  EXPECT_FLOAT_EQ(v.range_m[2], 0.3f);
}

TEST(MergeTest, AHealthyScanIsNotDegraded) {
  const CameraResult ok = Camera(0, {kInf, 0.8f});
  const VirtualScan v = Merge(Laser({1.0f, kInf}), {&ok});
  EXPECT_EQ(v.degraded, (std::vector<uint8_t>{0, 0}));
  EXPECT_FALSE(v.degraded_any);
}

}  // namespace
}  // namespace tofguard::nodes
