#include "hw/memory_sensors.h"

#include <memory>

#include <gtest/gtest.h>

#include "hw/sim_camera.h"
#include "hw/sim_laser.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

TofFrame ConstantFrame(float distance_m) {
  TofFrame f;
  f.distance_m = cv::Mat_<float>(48, 64, distance_m);
  f.amplitude = cv::Mat_<float>(48, 64, 100.0f);
  f.intensity = cv::Mat_<float>(48, 64, 300.0f);
  f.integration_s = 450e-6;
  return f;
}

TEST(MemoryTofCameraTest, ServesTheRecordedFramesInALoop) {
  MemoryTofCamera camera(testing::DefaultCamera(true), {ConstantFrame(0.5f), ConstantFrame(0.7f)});
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(3, ExposureTiming{}, &frame));
  EXPECT_FLOAT_EQ(frame.distance_m(10, 10), 0.7f);
  ASSERT_TRUE(camera.Acquire(4, ExposureTiming{}, &frame));
  EXPECT_FLOAT_EQ(frame.distance_m(10, 10), 0.5f);
  EXPECT_EQ(frame.cycle, 4u);
}

TEST(MemoryTofCameraTest, CopiesIntoTheCallersBuffersWithoutReallocating) {
  const TofFrame recorded = ConstantFrame(0.5f);
  MemoryTofCamera camera(testing::DefaultCamera(true), {recorded});
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(0, ExposureTiming{}, &frame));
  const uchar* data = frame.distance_m.data;
  EXPECT_NE(data, recorded.distance_m.data);  // a copy, not a view of the recording
  ASSERT_TRUE(camera.Acquire(1, ExposureTiming{}, &frame));
  EXPECT_EQ(frame.distance_m.data, data);
}

TEST(MemoryTofCameraTest, StampsTheFrameWithTheRequestedTiming) {
  const CameraConfig config = testing::DefaultCamera(false);
  MemoryTofCamera camera(config, {ConstantFrame(0.5f)});
  ExposureTiming timing;
  timing.trigger_ns = 10;
  timing.exposure_start_ns = 20;
  timing.exposure_end_ns = 30;
  timing.ready_ns = 40;
  timing.overlap = true;
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(5, timing, &frame));
  EXPECT_EQ(frame.sensor_id, config.sensor_id);
  EXPECT_EQ(frame.trigger_ns, 10);
  EXPECT_EQ(frame.ready_ns, 40);
  EXPECT_EQ(frame.flags, kFrameExposureOverlap);
}

TEST(MemoryTofCameraTest, WithoutFramesDeliversNothing) {
  MemoryTofCamera camera(testing::DefaultCamera(true), {});
  TofFrame frame;
  EXPECT_FALSE(camera.Acquire(0, ExposureTiming{}, &frame));
}

TEST(MemoryLaserTest, ServesTheRecordedScansStampedAsAsked) {
  LaserScan a;
  a.ranges_m = {1.0f, 2.0f};
  LaserScan b;
  b.ranges_m = {3.0f, kInf};
  MemoryLaser laser(testing::DefaultLaser(), {a, b});
  LaserScan scan;
  ASSERT_TRUE(laser.Acquire(1, 77, &scan));
  EXPECT_EQ(scan.ranges_m, b.ranges_m);
  EXPECT_EQ(scan.cycle, 1u);
  EXPECT_EQ(scan.stamp_ns, 77);
}

TEST(MemoryTruthTest, ServesTheRecordedTruthsInALoop) {
  GroundTruth t;
  t.valid = true;
  t.hazard_range_m = {0.5f, kInf};
  MemoryTruth truth({t});
  GroundTruth out;
  truth.Fill(9, &out);
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(out.hazard_range_m, t.hazard_range_m);
  MemoryTruth empty({});
  empty.Fill(0, &out);
  EXPECT_FALSE(out.valid);
}

TEST(RecordTofFramesTest, RecordsDeepCopiesOfConsecutiveCycles) {
  SimTofCamera sim(testing::DefaultCamera(true), std::make_shared<const Scene>(), SimOptions{});
  const TriggerChain chain(TriggerOptions{}, 10.0, {450e-6, 450e-6});
  const std::vector<TofFrame> frames = RecordTofFrames(sim, chain, 0, 5, 2);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].cycle, 5u);
  EXPECT_EQ(frames[1].cycle, 6u);
  EXPECT_NE(frames[0].distance_m.data, frames[1].distance_m.data);
  EXPECT_GT(cv::countNonZero(frames[0].distance_m != frames[1].distance_m), 3000);
  EXPECT_EQ(frames[1].ready_ns, chain.Timing(6).camera[0].ready_ns);
}

}  // namespace
}  // namespace tofguard::hw
