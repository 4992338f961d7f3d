#include "nodes/amplitude_correction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

constexpr float kSlope = -0.02f;  // a darker surface reads 2 cm short per e-fold

// A model of w x 1 pixels: every pixel reads `range`, with amplitude `amplitude`, reliable.
FloorModel Model(int w, float range, float amplitude) {
  FloorModel m;
  m.key.width = w;
  m.key.height = 1;
  m.range_m = cv::Mat_<float>(1, w, range);
  m.sd_m = cv::Mat_<float>(1, w, 0.005f);
  m.reliable_sd_m = cv::Mat_<float>(1, w, 0.004f);
  m.reliable_dl_m = cv::Mat_<float>(1, w, 0.1f);
  m.log_amplitude = cv::Mat_<float>(1, w, std::log(amplitude));
  return m;
}

TEST(FloorCalibratorTest, KeepsTheMeanLogOfTheAmplitudeWhereItHadAReturnOftenEnough) {
  FloorModelKey key;
  key.width = 2;
  key.height = 1;
  FloorCalibrator calibrator(key);
  for (float a : {50.0f, 200.0f, 100.0f, 100.0f}) {
    cv::Mat_<float> d(1, 2, 0.6f);
    cv::Mat_<float> amplitude(1, 2);
    amplitude(0, 0) = a;
    amplitude(0, 1) = a == 50.0f ? a : 0.0f;  // a return in 1 of 4 frames
    calibrator.Add(d);
    calibrator.AddAmplitude(amplitude);
  }
  const FloorModel m = calibrator.Finish();
  ASSERT_FALSE(m.log_amplitude.empty());
  // The geometric mean: (50 * 200 * 100 * 100)^(1/4) = 100.
  EXPECT_NEAR(m.log_amplitude(0, 0), std::log(100.0f), 1e-5);
  EXPECT_TRUE(std::isnan(m.log_amplitude(0, 1)));
  EXPECT_EQ(m.amplitude_slope_m, 0.0f);  // measured only with the card
}

TEST(AmplitudeSlopeTest, TheCardsShorterReadingPerEFoldIsTheSlope) {
  // The card returns a third of the floor's light at every pixel; readings move by the slope
  // times ln 3, plus a little noise that the median sees through.
  const int w = 100;
  const FloorModel floor = Model(w, 0.60f, 120.0f);
  FloorModel card = Model(w, 0.60f + kSlope * std::log(3.0f), 40.0f);
  for (int u = 0; u < w; u += 10) card.range_m(0, u) += 0.05f;  // a few outliers
  const AmplitudeSlopeEstimate e = EstimateAmplitudeSlope(floor, card);
  EXPECT_EQ(e.pixels, w);
  EXPECT_NEAR(e.slope_m, kSlope, 1e-4);
  EXPECT_NEAR(e.log_ratio, std::log(3.0f), 1e-5);
}

TEST(AmplitudeSlopeTest, NotEstimatedWithoutEnoughPixelsTheCardChanged) {
  const int w = 100;
  const FloorModel floor = Model(w, 0.60f, 120.0f);
  // Barely darker (within kMinLogRatio): nothing to measure.
  EXPECT_EQ(EstimateAmplitudeSlope(floor, Model(w, 0.599f, 110.0f)).slope_m, 0.0f);
  // Unreliable under the card but for 5 pixels (less than kMinSlopeShare).
  FloorModel card = Model(w, 0.58f, 40.0f);
  for (int u = 5; u < w; ++u) card.reliable_sd_m(0, u) = kNaN;
  const AmplitudeSlopeEstimate e = EstimateAmplitudeSlope(floor, card);
  EXPECT_EQ(e.pixels, 5);
  EXPECT_EQ(e.slope_m, 0.0f);
  // A model kept without amplitude.
  FloorModel old = floor;
  old.log_amplitude.release();
  EXPECT_EQ(EstimateAmplitudeSlope(old, Model(w, 0.58f, 40.0f)).slope_m, 0.0f);
}

TEST(CorrectAmplitudeTest, OnlyPixelsBeyondTheMarginsMoveAndOnlyByTheErrorBeyondThem) {
  // Floor amplitude 100 everywhere; each pixel reads 0.60 m.
  const cv::Mat_<float> floor_amplitude(1, 7, 100.0f);
  cv::Mat_<float> d(1, 7, 0.60f);
  cv::Mat_<float> dl(1, 7, 0.1f);
  cv::Mat_<float> a(1, 7);
  a(0, 0) = 30.0f;   // a dark mat: 0.3 of the floor
  a(0, 1) = 70.0f;   // the cup's darkening: within the 0.6 margin
  a(0, 2) = 300.0f;  // brighter than the floor: left as read
  a(0, 3) = 30.0f;   // dark but unreliable
  dl(0, 3) = 0.9f;
  a(0, 4) = 0.0f;   // no amplitude
  a(0, 5) = 1e-6f;  // at the noise floor: the clamp
  a(0, 6) = 30.0f;
  d(0, 6) = kNaN;  // no reading
  cv::Mat_<float> out;
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 0.6, 0.0, &out), 2);
  EXPECT_NEAR(out(0, 0), 0.60f - kSlope * std::log(0.6f / 0.3f), 1e-6);  // 1.39 cm farther
  EXPECT_FLOAT_EQ(out(0, 1), 0.60f);
  EXPECT_FLOAT_EQ(out(0, 2), 0.60f);
  EXPECT_FLOAT_EQ(out(0, 3), 0.60f);
  EXPECT_FLOAT_EQ(out(0, 4), 0.60f);
  EXPECT_NEAR(out(0, 5), 0.60f - kSlope * (kMaxLogRatio - std::log(1.0f / 0.6f)), 1e-6);
  EXPECT_TRUE(std::isnan(out(0, 6)));
  // Without a margin (below = 1) the whole darkening is corrected, still only toward darker.
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 1.0, 0.0, &out), 3);
  EXPECT_NEAR(out(0, 0), 0.60f - kSlope * std::log(100.0f / 30.0f), 1e-6);
  EXPECT_NEAR(out(0, 1), 0.60f - kSlope * std::log(100.0f / 70.0f), 1e-6);
  EXPECT_FLOAT_EQ(out(0, 2), 0.60f);
  // A pixel 3 times as bright as the floor, with a margin of 2: pulled nearer by the error
  // between 2 and 3 times; the darker ones as before.
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 0.6, 2.0, &out), 3);
  EXPECT_NEAR(out(0, 2), 0.60f + kSlope * std::log(3.0f / 2.0f), 1e-6);
  EXPECT_LT(out(0, 2), 0.60f);
  EXPECT_NEAR(out(0, 0), 0.60f - kSlope * std::log(0.6f / 0.3f), 1e-6);
  // Only the bright side.
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 0.0, 2.0, &out), 1);
  EXPECT_FLOAT_EQ(out(0, 0), 0.60f);
  // A margin of 4: the pixel 3 times as bright stays as read.
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 0.0, 4.0, &out), 0);
  // A margin beyond the clamp (0.01 of the floor, e^-4.6): the pixel at the noise floor is not
  // moved, never toward the robot, and not counted (no second smoothing for it).
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, floor_amplitude, kSlope, 0.01, 0.0, &out), 0);
  EXPECT_FLOAT_EQ(out(0, 5), 0.60f);
  // No calibrated amplitude at a pixel: as read.
  cv::Mat_<float> unknown = floor_amplitude.clone();
  unknown(0, 0) = kNaN;
  EXPECT_EQ(CorrectAmplitude(d, a, dl, 0.4, unknown, kSlope, 0.6, 0.0, &out), 1);
  EXPECT_FLOAT_EQ(out(0, 0), 0.60f);
  // The floor's amplitude from the model's log, NaN where it is NaN.
  FloorModel m = Model(2, 0.6f, 100.0f);
  m.log_amplitude(0, 1) = kNaN;
  const cv::Mat_<float> back = FloorAmplitude(m);
  EXPECT_NEAR(back(0, 0), 100.0f, 1e-3);
  EXPECT_TRUE(std::isnan(back(0, 1)));
}

TEST(CorrectAmplitudeTest, AppliesWhenAskedForAndTheModelHasASlope) {
  FloorOptions options;
  FloorModel model = Model(2, 0.6f, 100.0f);
  model.amplitude_slope_m = kSlope;
  EXPECT_FALSE(CorrectsAmplitude(options, model)) << "off by default";
  options.amplitude_correction_above = 3.0;
  EXPECT_TRUE(CorrectsAmplitude(options, model));
  options = {};
  options.amplitude_correction_below = 0.6;
  EXPECT_TRUE(CorrectsAmplitude(options, model));
  model.amplitude_slope_m = 0.0f;  // no card pass
  EXPECT_FALSE(CorrectsAmplitude(options, model));
  model.amplitude_slope_m = kSlope;
  model.log_amplitude.release();  // a model kept without amplitude
  EXPECT_FALSE(CorrectsAmplitude(options, model));
}

TEST(CorrectObstacleRangesTest, AppliesWhenAskedForAndTheModelHasAmplitudes) {
  ProjectionOptions options;
  FloorModel model = Model(2, 0.6f, 100.0f);
  EXPECT_FALSE(CorrectsObstacleRanges(options, model)) << "off by default";
  options.range_correction_above = 2.0;
  EXPECT_TRUE(CorrectsObstacleRanges(options, model));
  model.amplitude_slope_m = 0.0f;  // no card pass: the offsets alone
  EXPECT_TRUE(CorrectsObstacleRanges(options, model));
  model.log_amplitude.release();  // a model kept without amplitude
  EXPECT_FALSE(CorrectsObstacleRanges(options, model));
}

TEST(CorrectObstacleRangesTest, MovesBrightObstaclePixelsToTheirCalibratedRangeLessTheMargin) {
  // Every pixel's floor reads 5 cm short of the geometry (1.00 m reference, 1.05 m geometric),
  // and this frame reads 1 cm long on top of that (the frame offset).
  constexpr int kW = 8;
  const cv::Mat_<float> floor_amplitude(1, kW, 100.0f);
  const cv::Mat_<float> geometric(1, kW, 1.05f);
  cv::Mat_<float> reference(1, kW, 1.00f);
  cv::Mat_<float> d(1, kW, 0.60f);
  cv::Mat_<float> a(1, kW, 300.0f);  // three times the floor
  cv::Mat_<uint8_t> classes(1, kW, static_cast<uint8_t>(PixelClass::kObstacle));
  a(0, 1) = 150.0f;  // 1.5 times: a cup, a bottle, a mirror: left as read
  classes(0, 2) = static_cast<uint8_t>(PixelClass::kFloor);
  classes(0, 3) = static_cast<uint8_t>(PixelClass::kNegative);  // projected at d_T anyway
  reference(0, 4) = kNaN;                                       // no reference
  d(0, 5) = kNaN;                                               // no reading
  reference(0, 6) = 1.10f;  // this pixel's floor reads long: never pulled nearer
  a(0, 7) = 1e9f;           // beyond the log ratio's clamp, with a floor 10 cm short
  reference(0, 7) = 0.95f;
  cv::Mat_<float> out;
  const float offset = 0.01f;
  EXPECT_EQ(CorrectObstacleRanges(d, a, classes, geometric, reference, offset, floor_amplitude,
                                  kSlope, 2.0, 0.005, &out),
            2);
  // Error: 5 cm of floor offset, less the frame's 1 cm, less the 2.2 cm its brightness reads
  // long (ln 3 e-folds); moved by what exceeds the 5 mm margin.
  const float error = 0.05f - offset + kSlope * std::log(3.0f);
  EXPECT_NEAR(out(0, 0), 0.60f + error - 0.005f, 1e-6);
  EXPECT_GT(out(0, 0), 0.60f);
  for (int u : {1, 2, 3, 4, 6}) EXPECT_FLOAT_EQ(out(0, u), 0.60f) << u;
  EXPECT_TRUE(std::isnan(out(0, 5)));
  EXPECT_NEAR(out(0, 7), 0.60f + 0.10f - offset + kSlope * kMaxLogRatio - 0.005f, 1e-6);
  // A margin as large as the error: nothing moves. A lower factor takes the 1.5 times pixel too.
  EXPECT_EQ(CorrectObstacleRanges(d, a, classes, geometric, reference, offset, floor_amplitude,
                                  kSlope, 2.0, 0.05, &out),
            0);
  EXPECT_FLOAT_EQ(out(0, 0), 0.60f);
  EXPECT_FLOAT_EQ(out(0, 7), 0.60f);
  EXPECT_EQ(CorrectObstacleRanges(d, a, classes, geometric, reference, offset, floor_amplitude,
                                  kSlope, 1.2, 0.0, &out),
            3);
  EXPECT_NEAR(out(0, 1), 0.60f + 0.05f - offset + kSlope * std::log(1.5f), 1e-6);
  // Without a calibrated amplitude at a pixel, as read.
  cv::Mat_<float> unknown = floor_amplitude.clone();
  unknown(0, 0) = kNaN;
  EXPECT_EQ(CorrectObstacleRanges(d, a, classes, geometric, reference, offset, unknown, kSlope, 2.0,
                                  0.005, &out),
            1);
  EXPECT_FLOAT_EQ(out(0, 0), 0.60f);
}

}  // namespace
}  // namespace tofguard::nodes
