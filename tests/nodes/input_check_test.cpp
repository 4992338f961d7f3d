#include "nodes/input_check.h"

#include <gtest/gtest.h>

namespace tofguard::nodes {
namespace {

// A 3 x 1 frame of cycle 7 exposed exactly as expected.
TofFrame Frame() {
  TofFrame f;
  f.cycle = 7;
  f.exposure_start_ns = 700'000'000;
  f.exposure_end_ns = 710'000'000;
  f.ready_ns = 733'000'000;
  f.distance_m = (cv::Mat_<float>(1, 3) << 1.0f, 1.5f, 2.0f);
  f.amplitude = (cv::Mat_<float>(1, 3) << 10.0f, 20.0f, 30.0f);
  f.intensity = (cv::Mat_<float>(1, 3) << 50.0f, 60.0f, 70.0f);
  return f;
}

ExpectedInput Expected() { return {7, 3, 1, 700'000'000, 710'000'000, 0.1}; }

// The previous plausible frame: cycle 6, 100 ms earlier, other content.
InputHistory Previous() {
  InputHistory h;
  h.has_previous = true;
  h.cycle = 6;
  h.stamp_ns = 600'000'000;
  h.hash = 1;
  h.good_in_a_row = 10;
  return h;
}

InputFault Check(const TofFrame& f, const InputHistory& h = Previous(),
                 const InputCheckOptions& o = {}) {
  uint64_t hash = 0;
  return CheckFrame(f, Expected(), h, o, &hash);
}

TEST(InputCheckTest, APlausibleFrameIsOk) { EXPECT_EQ(Check(Frame()), InputFault::kOk); }

TEST(InputCheckTest, RefusesAnImageOfTheWrongSize) {
  TofFrame f = Frame();
  f.distance_m = cv::Mat_<float>(1, 2, 1.0f);
  EXPECT_EQ(Check(f), InputFault::kWrongSize);
}

TEST(InputCheckTest, RefusesMoreThanTheInvalidShare) {
  TofFrame f = Frame();
  f.distance_m(0, 0) = kNaN;
  f.distance_m(0, 1) = -kInf;
  EXPECT_EQ(Check(f), InputFault::kInvalidFlood);  // 2 of 3 > 0.5
  f.distance_m(0, 1) = 1.5f;
  EXPECT_EQ(Check(f), InputFault::kOk);  // 1 of 3
}

TEST(InputCheckTest, RefusesAFrameWithoutAmplitude) {
  TofFrame f = Frame();
  f.amplitude.setTo(0.0f);
  EXPECT_EQ(Check(f), InputFault::kNoAmplitude);
  f = Frame();
  f.amplitude(0, 2) = -1.0f;
  EXPECT_EQ(Check(f), InputFault::kNoAmplitude);
}

TEST(InputCheckTest, RefusesASaturatedFrameAboveTheSaturatedShare) {
  TofFrame f = Frame();
  f.distance_m(0, 0) = kNaN;
  f.flags = kFrameSaturated;
  EXPECT_EQ(Check(f), InputFault::kSaturated);  // 1 of 3 > 0.2
  f.distance_m(0, 0) = 1.0f;
  EXPECT_EQ(Check(f), InputFault::kOk);  // the flag alone: a few saturated pixels
}

TEST(InputCheckTest, RefusesAnOverlappedExposureUnlessAllowed) {
  TofFrame f = Frame();
  f.flags = kFrameExposureOverlap;
  EXPECT_EQ(Check(f), InputFault::kOverlap);
  InputCheckOptions o;
  o.reject_overlap = false;
  EXPECT_EQ(Check(f, Previous(), o), InputFault::kOk);
}

TEST(InputCheckTest, ChecksTheStampsAgainstThePreviousAndTheExpected) {
  TofFrame f = Frame();
  f.cycle = 6;
  EXPECT_EQ(Check(f), InputFault::kFrozen);
  f = Frame();
  f.exposure_start_ns = 600'000'000;
  EXPECT_EQ(Check(f), InputFault::kFrozen);
  f.exposure_start_ns = 500'000'000;
  EXPECT_EQ(Check(f), InputFault::kClockBack);
  f.exposure_start_ns = 760'000'000;  // 60 ms late, tolerance 50 ms
  EXPECT_EQ(Check(f), InputFault::kFuture);
  f.exposure_start_ns = 640'000'000;
  EXPECT_EQ(Check(f), InputFault::kStale);
  f = Frame();
  f.ready_ns = 710'000'000 + 150'000'001;  // past 1.5 periods after the exposure end
  EXPECT_EQ(Check(f), InputFault::kLate);
}

// A frame's own stamps must agree: exposure end after its start (four integrations at least),
// read out after its end. Equal stamps or a 1 s integration in a 26 ms window are refused.
TEST(InputCheckTest, RefusesAFrameWhoseOwnStampsDisagree) {
  TofFrame f = Frame();
  ASSERT_EQ(Check(f), InputFault::kOk);
  f.exposure_end_ns = f.exposure_start_ns;
  EXPECT_EQ(Check(f), InputFault::kBadTiming) << "exposure start = end";
  f = Frame();
  f.ready_ns = f.exposure_end_ns - 1;
  EXPECT_EQ(Check(f), InputFault::kBadTiming) << "read out before the exposure ended";
  f = Frame();
  f.integration_s = 1.0;
  EXPECT_EQ(Check(f), InputFault::kBadTiming) << "1 s integration in a short exposure";
}

TEST(InputCheckTest, RefusesTheSameImageAsThePrevious) {
  TofFrame f = Frame();
  InputHistory h = Previous();
  h.hash = ImageHash(f.distance_m);
  EXPECT_EQ(Check(f, h), InputFault::kFrozen);
  f.distance_m(0, 1) = 1.5001f;
  EXPECT_EQ(Check(f, h), InputFault::kOk);
}

TEST(InputCheckTest, ChecksTheLaserBeamCountAndStamps) {
  LaserScan scan;
  scan.cycle = 7;
  scan.stamp_ns = 700'000'000;
  scan.ranges_m.assign(3, kInf);
  const ExpectedInput e{7, 3, 1, 700'000'000, 700'000'000, 0.1};
  uint64_t hash = 1;
  EXPECT_EQ(CheckScan(scan, e, Previous(), {}, &hash), InputFault::kOk);
  EXPECT_EQ(hash, 0u) << "no finite beam: not hashed";
  scan.ranges_m.resize(2);
  EXPECT_EQ(CheckScan(scan, e, Previous(), {}, &hash), InputFault::kWrongSize);
  scan.ranges_m.resize(3);
  scan.cycle = 6;
  EXPECT_EQ(CheckScan(scan, e, Previous(), {}, &hash), InputFault::kFrozen);
}

TEST(InputCheckTest, RefusesALaserScanIdenticalToThePreviousWhenEnoughBeamsAreFinite) {
  LaserScan scan;
  scan.cycle = 7;
  scan.stamp_ns = 700'000'000;
  scan.ranges_m = {1.0f, 2.0f, kInf, kNaN, 3.0f};
  const ExpectedInput e{7, 5, 1, 700'000'000, 700'000'000, 0.1};
  InputCheckOptions o;
  o.laser_frozen_min_beams = 3;
  InputHistory h = Previous();
  h.hash = ScanHash(scan.ranges_m);
  uint64_t hash = 0;
  EXPECT_EQ(CheckScan(scan, e, h, o, &hash), InputFault::kFrozen);
  EXPECT_EQ(hash, h.hash);
  scan.ranges_m[4] = 3.001f;  // one beam's noise differs: a live scanner
  EXPECT_EQ(CheckScan(scan, e, h, o, &hash), InputFault::kOk);
  EXPECT_NE(hash, h.hash);
  scan.ranges_m[4] = 3.0f;
  o.laser_frozen_min_beams = 4;  // only 3 finite beams: too little to tell
  EXPECT_EQ(CheckScan(scan, e, h, o, &hash), InputFault::kOk);
  EXPECT_EQ(hash, 0u);
  o.laser_frozen_min_beams = 0;  // off
  EXPECT_EQ(CheckScan(scan, e, h, o, &hash), InputFault::kOk);
}

TEST(InputCheckTest, ASourceIsUsedAgainAfterRecoveryFramesGoodInputs) {
  InputCheckOptions o;
  o.recovery_frames = 3;
  InputHistory h;
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 1, 1, 0, o, &h), InputFault::kOk);  // starts trusted
  EXPECT_EQ(UpdateHistory(InputFault::kMissing, 2, 0, 0, o, &h), InputFault::kMissing);
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 3, 3, 0, o, &h), InputFault::kRecovering);
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 4, 4, 0, o, &h), InputFault::kRecovering);
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 5, 5, 0, o, &h), InputFault::kOk);
  EXPECT_EQ(h.cycle, 5u);
}

TEST(InputCheckTest, NamesEveryFault) {
  for (int k = 0; k < kInputFaultCount; ++k) {
    EXPECT_STRNE(InputFaultName(static_cast<InputFault>(k)), "?") << k;
  }
}

// Real devices (ExpectedInput::live): the frame carries only its sensor stamp, the cycle's time
// is the expected one, and the newest frame may be delivered again.
namespace live {

constexpr int64_t kCycleNs = 5'000'000'000;

TofFrame LiveFrame(int64_t stamp_ns) {
  TofFrame f = Frame();
  f.exposure_start_ns = f.exposure_end_ns = f.ready_ns = stamp_ns;
  return f;
}

ExpectedInput LiveExpected() {
  ExpectedInput e{7, 3, 1, kCycleNs, kCycleNs, 0.1};
  e.live = true;
  return e;
}

InputFault CheckLive(const TofFrame& f, const InputHistory& h, uint64_t* hash) {
  return CheckFrame(f, LiveExpected(), h, InputCheckOptions{}, hash);
}

TEST(InputCheckLiveTest, AcceptsAFrameWithinMaxAgeWithoutTriggerTiming) {
  uint64_t hash = 0;
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 200'000'000), InputHistory{}, &hash), InputFault::kOk);
}

TEST(InputCheckLiveTest, RefusesOlderThanMaxAgeAndFutureStamps) {
  uint64_t hash = 0;
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 260'000'000), InputHistory{}, &hash),
            InputFault::kStale);  // max_age_s 0.25
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs + 60'000'000), InputHistory{}, &hash),
            InputFault::kFuture);  // stamp_tolerance_s 0.05
}

// A source with a timeout of its own (a ROS 2 input's timeout_s) is judged on it, not on
// max_age_s: a slow camera may be older, a laser that must be fresh younger.
TEST(InputCheckLiveTest, ASourcesOwnTimeoutReplacesMaxAge) {
  uint64_t hash = 0;
  ExpectedInput slow = LiveExpected();
  slow.max_age_s = 0.5;
  EXPECT_EQ(CheckFrame(LiveFrame(kCycleNs - 400'000'000), slow, InputHistory{}, InputCheckOptions{},
                       &hash),
            InputFault::kOk);
  EXPECT_EQ(CheckFrame(LiveFrame(kCycleNs - 510'000'000), slow, InputHistory{}, InputCheckOptions{},
                       &hash),
            InputFault::kStale);
  ExpectedInput strict = LiveExpected();
  strict.max_age_s = 0.1;
  EXPECT_EQ(CheckFrame(LiveFrame(kCycleNs - 150'000'000), strict, InputHistory{},
                       InputCheckOptions{}, &hash),
            InputFault::kStale);
}

TEST(InputCheckLiveTest, ARepeatIsNotFrozenButARestampedImageIs) {
  const InputCheckOptions options;
  InputHistory h;
  uint64_t hash = 0;
  const TofFrame first = LiveFrame(kCycleNs - 100'000'000);
  ASSERT_EQ(CheckLive(first, h, &hash), InputFault::kOk);
  UpdateHistory(InputFault::kOk, 7, first.exposure_start_ns, hash, options, &h);
  EXPECT_EQ(CheckLive(first, h, &hash), InputFault::kOk) << "the same frame again";
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 50'000'000), h, &hash), InputFault::kFrozen)
      << "the same image with a new stamp: a stuck driver";
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 150'000'000), h, &hash), InputFault::kClockBack);
}

TEST(InputCheckLiveTest, AnEarlierStampIsOutOfOrderOnlyWhileTheLastIsFresh) {
  InputHistory h;
  h.has_previous = true;
  h.stamp_ns = kCycleNs - 100'000'000;
  h.hash = 1;
  uint64_t hash = 0;
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 120'000'000), h, &hash), InputFault::kClockBack);
  // The last one used is stale and the clock stepped back: a new frame, judged by its age.
  h.stamp_ns = kCycleNs + 30'000'000'000;  // stamped on the clock before it stepped back 30 s
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 10'000'000), h, &hash), InputFault::kClockBack)
      << "a previous stamp in the future is not stale";
  h.stamp_ns = kCycleNs - 900'000'000;  // a driver that died 0.9 s ago and restarted
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 950'000'000), h, &hash), InputFault::kStale);
  EXPECT_EQ(CheckLive(LiveFrame(kCycleNs - 20'000'000), h, &hash), InputFault::kOk);
}

TEST(InputCheckLiveTest, RepeatsDoNotCountTowardsRecovery) {
  InputCheckOptions options;
  options.recovery_frames = 2;
  InputHistory h;
  UpdateHistory(InputFault::kStale, 1, 0, 0, options, &h);
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 2, 100, 11, options, &h), InputFault::kRecovering);
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 3, 100, 11, options, &h), InputFault::kRecovering)
      << "the same input again is no second good one";
  EXPECT_EQ(UpdateHistory(InputFault::kOk, 4, 200, 12, options, &h), InputFault::kOk);
}

}  // namespace live

}  // namespace
}  // namespace tofguard::nodes
