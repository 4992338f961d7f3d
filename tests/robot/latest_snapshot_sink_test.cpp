// The monitor's sink: the newest cycle, a deep copy the engine never writes into while the
// viewer holds it, made only for cycles a viewer can see.
#include "robot/latest_snapshot_sink.h"

#include <chrono>

#include <gtest/gtest.h>

#include "engine/config.h"
#include "robot/config_file.h"
#include "robot/simulated_robot.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

// A finished cycle with 2 x 3 images whose distances all read `distance_m`.
CycleSlot Slot(uint64_t cycle, float distance_m, bool left_ok = true) {
  CycleSlot s;
  s.cycle = cycle;
  const int64_t stamp_ns = static_cast<int64_t>(cycle) * 100'000'000;  // 10 Hz, sensor clock
  s.timing.laser_stamp_ns = stamp_ns;
  s.laser.stamp_ns = stamp_ns;
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    s.timing.camera[i].exposure_start_ns = stamp_ns;
    s.frames[i].exposure_start_ns = stamp_ns;
    s.frames[i].distance_m = cv::Mat_<float>(2, 3, distance_m);
    s.frames[i].amplitude = cv::Mat_<float>(2, 3, 100.0f);
    s.frames[i].intensity = cv::Mat_<float>(2, 3, 200.0f);
    s.results[i].distance_m = cv::Mat_<float>(2, 3, distance_m);
    s.results[i].dl_m = cv::Mat_<float>(2, 3, 0.01f);
    s.results[i].classes = cv::Mat_<uint8_t>(2, 3, static_cast<uint8_t>(PixelClass::kFloor));
    s.results[i].beam_range_m = {kInf, distance_m, kInf};
    s.frame_ok[i] = true;
  }
  s.frame_ok[0] = left_ok;
  if (!left_ok) s.frame_fault[0] = nodes::InputFault::kFrozen;
  s.laser.ranges_m = {1.0f, 2.0f, 3.0f};
  s.laser_ok = true;
  s.truth.valid = true;
  s.truth.hazard_range_m = {kInf, distance_m, kInf};
  s.scan.range_m = {1.0f, distance_m, 3.0f};
  s.scan.source = {BeamSource::kLaser, BeamSource::kCamera0, BeamSource::kLaser};
  s.scan.max_speed_mps = 0.4;
  s.out_wall_ns = static_cast<int64_t>(cycle + 1) * 100'000'000;  // 10 Hz
  s.latency_s = 0.1;
  return s;
}

TEST(LatestSnapshotSinkTest, IsInvalidBeforeTheFirstCycle) {
  LatestSnapshotSink sink;
  EXPECT_FALSE(sink.Latest().valid);
}

TEST(LatestSnapshotSinkTest, GivesTheNewestCycleAsADeepCopy) {
  LatestSnapshotSink sink;
  CycleSlot slot = Slot(7, 0.5f);
  sink.Consume(slot);
  slot.frames[0].distance_m(0, 0) = 9.0f;  // the engine reuses its slot
  const CycleSnapshot& s = sink.Latest();
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.cycle, 7u);
  EXPECT_EQ(s.seq, 1u);
  EXPECT_FLOAT_EQ(s.frames[0].distance_m(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(s.results[1].beam_range_m[1], 0.5f);
  EXPECT_FLOAT_EQ(s.truth.hazard_range_m[1], 0.5f);
  EXPECT_EQ(s.scan.source[1], BeamSource::kCamera0);
  EXPECT_DOUBLE_EQ(s.scan.max_speed_mps, 0.4);
}

TEST(LatestSnapshotSinkTest, SkipsToTheNewestWhenTheViewerFallsBehind) {
  LatestSnapshotSink sink;
  for (uint64_t c = 0; c < 5; ++c) sink.Consume(Slot(c, 0.1f * c));
  EXPECT_EQ(sink.Latest().cycle, 4u);
  EXPECT_EQ(sink.Latest().seq, 5u);
}

TEST(LatestSnapshotSinkTest, WhatTheViewerHoldsDoesNotChangeUntilItAsksAgain) {
  LatestSnapshotSink sink;
  sink.Consume(Slot(1, 0.5f));
  const CycleSnapshot& held = sink.Latest();
  for (uint64_t c = 2; c < 6; ++c) sink.Consume(Slot(c, 1.0f));
  EXPECT_EQ(held.cycle, 1u);
  EXPECT_FLOAT_EQ(held.frames[1].distance_m(1, 2), 0.5f);
  EXPECT_EQ(sink.Latest().cycle, 5u);
}

TEST(LatestSnapshotSinkTest, SaysWhyASourcesInputWasNotUsedAndHowOldItsDataIs) {
  LatestSnapshotSink sink;
  sink.Consume(Slot(0, 0.5f));
  sink.Consume(Slot(1, 0.5f, /*left_ok=*/false));
  const CycleSnapshot& s = sink.Latest();
  EXPECT_FALSE(s.sources[0].used);
  EXPECT_EQ(s.sources[0].fault, nodes::InputFault::kFrozen);
  EXPECT_EQ(s.sources[0].expected_stamp_ns - s.sources[0].last_ok_stamp_ns, 100'000'000);
  EXPECT_TRUE(s.sources[1].used);
  EXPECT_EQ(s.sources[1].fault, nodes::InputFault::kOk);
}

TEST(LatestSnapshotSinkTest, CountsDeliveriesAndFailuresPerSource) {
  LatestSnapshotSink sink;
  sink.Consume(Slot(0, 0.5f));
  sink.Consume(Slot(1, 0.5f, /*left_ok=*/false));
  sink.Consume(Slot(2, 0.5f));
  const CycleSnapshot& s = sink.Latest();
  EXPECT_EQ(s.sources[0].delivered, 2u);
  EXPECT_EQ(s.sources[0].failed, 1u);
  EXPECT_EQ(s.sources[0].last_ok_wall_ns, 300'000'000);
  EXPECT_EQ(s.sources[0].last_ok_stamp_ns, 200'000'000);
  EXPECT_EQ(s.sources[0].expected_stamp_ns, 200'000'000);
  EXPECT_TRUE(s.sources[0].used);
  EXPECT_EQ(s.sources[1].delivered, 3u);
  EXPECT_EQ(s.sources[kLaserSource].delivered, 3u);
  EXPECT_NEAR(s.sources[1].rate_hz, 10.0, 1e-9);  // from the sensor's stamps
  EXPECT_NEAR(s.sources[0].rate_hz, 5.0, 1e-9);   // usable at 0 and 0.2 s only
  EXPECT_NEAR(s.cycle_rate_hz, 10.0, 1e-9);
  EXPECT_EQ(sink.latency().count, 3u);
  EXPECT_NEAR(sink.latency().p50_s, 0.1, 0.001);
}

TEST(LatestSnapshotSinkTest, CopiesEveryCycleSpacedMoreThanTheIntervalApart) {
  LatestSnapshotSink sink;  // 5 ms; the cycles leave 100 ms apart, as in a real-time run
  for (uint64_t c = 0; c < 6; ++c) {
    sink.Consume(Slot(c, 0.5f));
    EXPECT_EQ(sink.Latest().cycle, c);
    EXPECT_EQ(sink.Latest().seq, c + 1);
  }
  EXPECT_EQ(sink.copies(), 6u);
}

TEST(LatestSnapshotSinkTest, CopiesOncePerIntervalAndTheLastOfTheRun) {
  LatestSnapshotSink sink(0, std::chrono::milliseconds(5));
  for (uint64_t c = 0; c < 20; ++c) {
    CycleSlot slot = Slot(c, 0.5f);
    slot.out_wall_ns = static_cast<int64_t>(c) * 1'000'000;  // 1 ms apart
    slot.last_of_run = c == 19;
    sink.Consume(slot);
    if (c == 3) {
      EXPECT_EQ(sink.Latest().cycle, 0u) << "cycle 3 comes 3 ms after the copy of 0";
    }
  }
  EXPECT_EQ(sink.copies(), 5u);  // cycles 0, 5, 10 and 15, then 19, the last
  const CycleSnapshot& s = sink.Latest();
  EXPECT_EQ(s.cycle, 19u);
  EXPECT_EQ(s.seq, 20u) << "seq counts every cycle delivered, copied or not";
  // The health counters and the latency histogram see every cycle.
  EXPECT_EQ(s.sources[1].delivered, 20u);
  EXPECT_EQ(s.sources[kLaserSource].delivered, 20u);
  EXPECT_NEAR(s.cycle_rate_hz, 1000.0, 1e-6);
  EXPECT_EQ(sink.latency().count, 20u);
}

TEST(LatestSnapshotSinkTest, InFastModeCopiesFewCyclesYetShowsTheLastDelivered) {
  RobotConfig config = LoadRobotConfig("");
  config.processing.floor_method.assign(config.processing.floor_method.size(),
                                        nodes::FloorMethod::kSimple);  // no floor model needed
  SimulatedRobot robot = MakeSimulatedRobot(
      config, LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml"));
  Engine engine(config, robot.sensors(), RunSettings{2, /*realtime=*/false});
  const auto interval = std::chrono::milliseconds(50);  // long: sanitizer builds run slowly
  LatestSnapshotSink sink(0, interval);
  engine.AddSink(&sink);
  uint64_t cycles = 0;
  for (uint64_t count : {uint64_t{1000}, uint64_t{500}}) {
    const uint64_t copies_before = sink.copies();
    const auto start = std::chrono::steady_clock::now();
    engine.Run(count);
    const auto wall = std::chrono::steady_clock::now() - start;
    cycles += count;
    const CycleSnapshot& s = sink.Latest();
    EXPECT_EQ(s.cycle, cycles - 1) << "the last cycle of the run, whatever the interval";
    EXPECT_EQ(s.seq, cycles);
    EXPECT_EQ(s.sources[kLaserSource].delivered, cycles);
    EXPECT_EQ(sink.latency().count, cycles);
    // At most one copy per interval of the run's wall time, plus the first and the last.
    EXPECT_LE(sink.copies() - copies_before, 2 + static_cast<uint64_t>(wall / interval))
        << "run ending at cycle " << cycles;
  }
  EXPECT_LT(sink.copies() * 4, cycles) << "far fewer copies than cycles: " << sink.copies();
}

}  // namespace
// The remote stream's decimation (ros2.monitor_max_pixels): the smallest step that fits.
TEST(ImageStepTest, IsTheSmallestStepThatLeavesAtMostTheLimit) {
  EXPECT_EQ(ImageStep(640, 480, 0), 1) << "0: every pixel";
  EXPECT_EQ(ImageStep(64, 48, 240 * 180), 1);
  EXPECT_EQ(ImageStep(224, 172, 240 * 180), 1);
  EXPECT_EQ(ImageStep(640, 480, 240 * 180), 3);  // 214 x 160
  EXPECT_EQ(ImageStep(640, 480, 320 * 240), 2);
  EXPECT_EQ(ImageStep(641, 481, 320 * 240), 3) << "ceil: 321 x 241 is too many";
  EXPECT_EQ(ImageStep(64, 48, 1), 64) << "one pixel";
}

TEST(ImageStepTest, DecimateKeepsEveryStepthPixelAndExpandShowsItAsItsBlock) {
  cv::Mat_<float> depth(5, 7);
  cv::Mat_<uint8_t> classes(5, 7);
  for (int v = 0; v < 5; ++v) {
    for (int u = 0; u < 7; ++u) {
      depth(v, u) = static_cast<float>(10 * v + u);
      classes(v, u) = static_cast<uint8_t>(v * 7 + u);
    }
  }
  cv::Mat small_depth, small_classes, rays;
  DecimateImage(depth, 3, &small_depth);
  DecimateImage(classes, 3, &small_classes);
  ASSERT_EQ(small_depth.size(), cv::Size(3, 2));  // columns 0 3 6, rows 0 3
  EXPECT_EQ(small_depth.at<float>(1, 2), 36.0f);
  EXPECT_EQ(small_classes.at<uint8_t>(1, 1), 3 * 7 + 3);
  cv::Mat_<cv::Vec3f> ray(5, 7, cv::Vec3f(0.0f, 0.0f, 1.0f));
  ray(3, 6) = cv::Vec3f(1.0f, 2.0f, 3.0f);
  DecimateImage(ray, 3, &rays);
  EXPECT_EQ(rays.at<cv::Vec3f>(1, 2), cv::Vec3f(1.0f, 2.0f, 3.0f));
  cv::Mat shown;
  ExpandImage(small_depth, 3, depth.size(), &shown);
  ASSERT_EQ(shown.size(), depth.size());
  EXPECT_EQ(shown.at<float>(4, 6), 36.0f);
  EXPECT_EQ(shown.at<float>(2, 2), 0.0f);
  EXPECT_EQ(shown.at<float>(3, 5), 33.0f);
  cv::Mat copy;
  DecimateImage(depth, 1, &copy);
  EXPECT_EQ(cv::norm(copy, depth, cv::NORM_INF), 0.0) << "step 1: the whole image";
}

}  // namespace tofguard::robot
