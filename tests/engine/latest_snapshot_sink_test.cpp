// The monitor's sink: the newest cycle, a deep copy the engine never writes into while the
// viewer holds it.
#include "engine/latest_snapshot_sink.h"

#include <gtest/gtest.h>

namespace tofguard::engine {
namespace {

// A finished cycle with 2 x 3 images whose distances all read `distance_m`.
CycleSlot Slot(uint64_t cycle, float distance_m, bool left_ok = true) {
  CycleSlot s;
  s.cycle = cycle;
  const int64_t stamp_ns = static_cast<int64_t>(cycle) * 100'000'000;  // 10 Hz, sensor clock
  s.timing.laser_stamp_ns = stamp_ns;
  s.laser.stamp_ns = stamp_ns;
  for (int i = 0; i < kCameraCount; ++i) {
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

}  // namespace
}  // namespace tofguard::engine
