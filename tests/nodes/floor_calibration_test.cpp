#include "nodes/floor_calibration.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "nodes/floor_classifier.h"

namespace tofguard::nodes {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

CameraConfig Camera() {
  CameraConfig c;
  c.name = "left";
  c.sensor_id = 0;
  c.intrinsics.width = 64;
  c.intrinsics.height = 48;
  c.intrinsics.rotation_deg = 90;
  c.intrinsics.mirror = true;
  c.mount = {0.18, 0.08, 0.40, 5 * kDeg, 45 * kDeg, 0.0};
  c.integration_s = 450e-6;
  return c;
}

TEST(FloorCalibratorTest, AveragesEachPixelOverTheFramesAndKeepsItsSpread) {
  FloorModelKey key = FloorModelKey::Of(Camera());
  key.width = 2;
  key.height = 1;
  FloorCalibrator calibrator(key);
  for (float d : {0.60f, 0.62f, 0.64f, 0.62f}) {
    cv::Mat_<float> frame(1, 2);
    frame(0, 0) = d;
    frame(0, 1) = 2 * d;
    calibrator.Add(frame);
  }
  const FloorModel m = calibrator.Finish();
  EXPECT_EQ(m.frames, 4);
  EXPECT_NEAR(m.range_m(0, 0), 0.62, 1e-6);
  EXPECT_NEAR(m.range_m(0, 1), 1.24, 1e-6);
  EXPECT_NEAR(m.sd_m(0, 0), std::sqrt(0.0002), 1e-5);  // population sd of +-0.02, 0, 0
  EXPECT_EQ(m.InvalidPixels(), 0);
}

TEST(FloorCalibratorTest, APixelRarelyValidIsMarkedAndFallsBackToTheGeometry) {
  FloorModelKey key = FloorModelKey::Of(Camera());
  key.width = 3;
  key.height = 1;
  FloorCalibrator calibrator(key);
  for (int k = 0; k < 15; ++k) {
    cv::Mat_<float> frame(1, 3);
    frame(0, 0) = 0.6f;
    frame(0, 1) = k < 7 ? 0.6f : kNaN;  // valid in 7 of 15: less than half
    frame(0, 2) = k < 8 ? 0.6f : kNaN;  // 8 of 15: enough
    calibrator.Add(frame);
  }
  const FloorModel m = calibrator.Finish();
  EXPECT_FALSE(std::isnan(m.range_m(0, 0)));
  EXPECT_TRUE(std::isnan(m.range_m(0, 1)));
  EXPECT_FALSE(std::isnan(m.range_m(0, 2)));
  EXPECT_EQ(m.InvalidPixels(), 1);

  const cv::Mat_<float> geometry(1, 3, 0.7f);
  const cv::Mat_<float> expected = CalibratedFloorRange(m, geometry);
  EXPECT_FLOAT_EQ(expected(0, 0), 0.6f);
  EXPECT_FLOAT_EQ(expected(0, 1), 0.7f) << "never valid: the mount geometry's d_T";
  EXPECT_FLOAT_EQ(expected(0, 2), 0.6f);
}

TEST(FloorModelKeyTest, MatchesTheSameCameraWithinTheMountTolerance) {
  const FloorModelKey model = FloorModelKey::Of(Camera());
  CameraConfig c = Camera();
  c.mount.pitch_rad += 0.1 * kDeg;
  c.mount.z_m += 0.003;
  EXPECT_EQ(model.Mismatch(FloorModelKey::Of(c)), "");
}

TEST(FloorModelKeyTest, NamesWhatDiffers) {
  const FloorModelKey model = FloorModelKey::Of(Camera());
  auto mismatch = [&](auto change) {
    CameraConfig c = Camera();
    change(c);
    return model.Mismatch(FloorModelKey::Of(c));
  };
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.mount.pitch_rad = 40 * kDeg; }),
              HasSubstr("mount pitch 45 deg in the model, 40 deg configured"));
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.mount.z_m = 0.35; }), HasSubstr("mount z"));
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.integration_s = 1500e-6; }),
              HasSubstr("integration time 450 us in the model, 1500 us configured"));
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.intrinsics.width = 640; }),
              HasSubstr("resolution 64x48 in the model, 640x48 configured"));
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.name = "right"; }),
              HasSubstr("made for camera 'left', not 'right'"));
  EXPECT_THAT(mismatch([](CameraConfig& c) { c.sensor_id = 1; }), HasSubstr("sensor id"));
}

// A camera whose every floor reading is 8 % short (a systematic error, like the thesis's
// uncalibrated 6-13 %): the simple test at 7 % calls the floor an obstacle, the calibrated test
// learns the error and sees floor, and still finds an object and a drop.
TEST(CalibratedFloorTest, RemovesASystematicErrorTheSimpleTestTakesForObstacles) {
  const CameraConfig cam = Camera();
  const PixelGeometry geometry = ComputePixelGeometry(cam.intrinsics, cam.mount);
  const cv::Mat_<float> reads = geometry.floor_range_m * 0.92;
  FloorCalibrator calibrator(FloorModelKey::Of(cam));
  for (int k = 0; k < 15; ++k) calibrator.Add(reads);
  const FloorModel model = calibrator.Finish();
  const cv::Mat_<float> calibrated = CalibratedFloorRange(model, geometry.floor_range_m);

  cv::Mat_<float> frame = reads.clone();
  frame(10, 10) *= 0.8f;  // something 20 % nearer than the floor
  frame(40, 30) *= 1.3f;  // a drop: 30 % beyond
  const cv::Mat_<float> dl(frame.size(), 0.1f);
  FloorReference reference{&geometry, &calibrated, {}};
  cv::Mat_<uint8_t> classes;
  RansacScratch scratch;
  const FloorOutcome simple = ClassifyFloor(FloorMethod::kSimple, frame, dl, reference, {}, {}, {},
                                            {}, 0, &scratch, &classes);
  EXPECT_GT(simple.class_count[static_cast<int>(PixelClass::kObstacle)], 64 * 48 * 9 / 10);
  const FloorOutcome calib = ClassifyFloor(FloorMethod::kCalibrated, frame, dl, reference, {}, {},
                                           {}, {}, 0, &scratch, &classes);
  EXPECT_EQ(calib.used, FloorMethod::kCalibrated);
  EXPECT_EQ(calib.class_count[static_cast<int>(PixelClass::kObstacle)], 1);
  EXPECT_EQ(calib.class_count[static_cast<int>(PixelClass::kNegative)], 1);
  EXPECT_EQ(classes(10, 10), static_cast<uint8_t>(PixelClass::kObstacle));
  EXPECT_EQ(classes(40, 30), static_cast<uint8_t>(PixelClass::kNegative));

  const RelativeFloorError uncalibrated_error =
      MeasureRelativeFloorError(reads, geometry.floor_range_m);
  EXPECT_NEAR(uncalibrated_error.mean_signed, -0.08, 1e-4);
  EXPECT_NEAR(MeasureRelativeFloorError(reads, calibrated).max_abs, 0.0, 1e-6);
}

TEST(CalibratedFloorTest, RefusesToClassifyWithoutAModel) {
  const CameraConfig cam = Camera();
  const PixelGeometry geometry = ComputePixelGeometry(cam.intrinsics, cam.mount);
  const cv::Mat_<float> frame = geometry.floor_range_m.clone();
  const cv::Mat_<float> dl(frame.size(), 0.1f);
  cv::Mat_<uint8_t> classes;
  RansacScratch scratch;
  EXPECT_THROW(
      ClassifyFloor(FloorMethod::kCalibrated, frame, dl, FloorReference{&geometry, nullptr, {}}, {},
                    {}, {}, {}, 0, &scratch, &classes),
      std::invalid_argument);
}

TEST(FloorMethodTest, NamesRoundTrip) {
  for (FloorMethod m : {FloorMethod::kSimple, FloorMethod::kCalibrated, FloorMethod::kRansac}) {
    FloorMethod back = FloorMethod::kSimple;
    ASSERT_TRUE(ParseFloorMethod(FloorMethodName(m), &back));
    EXPECT_EQ(back, m);
  }
  FloorMethod unchanged = FloorMethod::kCalibrated;
  EXPECT_FALSE(ParseFloorMethod("Simple", &unchanged));
  EXPECT_EQ(unchanged, FloorMethod::kCalibrated);
}

// The noise the floor test faces: the reliable readings' spread, the frame's common jitter
// taken out; unreliable (raw) readings and frames given without dL do not count.
TEST(FloorCalibratorTest, KeepsTheReliableReadingsSpreadWithoutTheFramesJitter) {
  FloorModelKey key = FloorModelKey::Of(Camera());
  key.width = 10;
  key.height = 10;
  FloorCalibrator calibrator(key);
  const float jitter[] = {0.0f, 0.02f, -0.01f, 0.03f};
  for (int k = 0; k < 4; ++k) {
    cv::Mat_<float> frame(10, 10, 0.6f + jitter[k]);
    frame(0, 0) += k % 2 == 0 ? 0.005f : -0.005f;  // this pixel's own noise: sd 5 mm
    cv::Mat_<float> dl(10, 10, 0.1f);
    dl(0, 0) = 0.2f + 0.1f * (k % 2);  // reliable, mean dL 0.25
    dl(9, 9) = 0.9f;                   // unreliable in every frame
    calibrator.Add(frame, dl, 0.4);
  }
  const FloorModel m = calibrator.Finish();
  ASSERT_FALSE(m.reliable_sd_m.empty());
  EXPECT_NEAR(m.reliable_sd_m(0, 0), 0.005, 0.0006);
  EXPECT_NEAR(m.reliable_sd_m(5, 5), 0.0, 0.0006);
  EXPECT_TRUE(std::isnan(m.reliable_sd_m(9, 9)));
  EXPECT_GT(m.sd_m(5, 5), 0.01) << "the plain sd keeps the jitter";
  ASSERT_EQ(m.reliable_dl_m.size(), m.reliable_sd_m.size());
  EXPECT_NEAR(m.reliable_dl_m(0, 0), 0.25, 1e-6);
  EXPECT_NEAR(m.reliable_dl_m(5, 5), 0.1, 1e-6);
  EXPECT_TRUE(std::isnan(m.reliable_dl_m(9, 9)));

  FloorCalibrator without_dl(key);
  without_dl.Add(cv::Mat_<float>(10, 10, 0.6f));
  EXPECT_TRUE(without_dl.Finish().reliable_sd_m.empty());
  EXPECT_TRUE(without_dl.Finish().reliable_dl_m.empty());
  EXPECT_TRUE(PooledFloorNoise(without_dl.Finish()).empty());
  EXPECT_EQ(FloorNoisePerDl(without_dl.Finish()), 0.0f);
}

// The noise per metre of dL is taken where the known pixels' is highest (the cut windows of
// the border): the 95th percentile, so that one odd pixel does not set it.
TEST(FloorNoisePerDlTest, IsTheHighRatioOfTheKnownPixels) {
  FloorModel m;
  m.reliable_sd_m = cv::Mat_<float>(10, 10, 0.002f);  // 0.02 per metre of dL inside
  m.reliable_dl_m = cv::Mat_<float>(10, 10, 0.1f);
  for (int u = 0; u < 10; ++u) m.reliable_sd_m(0, u) = 0.004f;  // the border row: 0.04
  m.reliable_sd_m(5, 5) = 0.05f;                                // one odd pixel: 0.5
  m.reliable_sd_m(9, 9) = kNaN;                                 // unknown: not counted
  EXPECT_NEAR(FloorNoisePerDl(m), 0.04, 1e-6);
  m.reliable_dl_m = cv::Mat_<float>();
  EXPECT_EQ(FloorNoisePerDl(m), 0.0f) << "without the dL a ratio is not known";
}

// A pixel the calibration saw mostly unreliable takes the calibrated / geometric ratio of the
// reliably calibrated pixels nearest to it, not its mean of raw readings.
TEST(ExtrapolatedFloorRangeTest, APixelWithoutReliableReadingsTakesItsNeighboursRatio) {
  const cv::Mat_<float> geometry(6, 8, 1.0f);
  FloorModel m;
  m.range_m = cv::Mat_<float>(6, 8, 0.9f);  // the calibrated floor reads 10 % short
  m.reliable_sd_m = cv::Mat_<float>(6, 8, 0.003f);
  m.range_m(3, 5) = 0.88f;  // one odd ratio among the neighbours: the median ignores it
  for (int v = 0; v < 6; ++v) {
    for (int u = 6; u < 8; ++u) {
      m.reliable_sd_m(v, u) = kNaN;  // the far columns: mostly unreliable,
      m.range_m(v, u) = 0.98f;       // raw readings reading only 2 % short
    }
  }
  m.range_m(0, 7) = kNaN;  // never a valid reading
  const cv::Mat_<float> calibrated = CalibratedFloorRange(m, geometry);
  const cv::Mat_<float> extrapolated = ExtrapolatedFloorRange(m, geometry);
  EXPECT_FLOAT_EQ(calibrated(3, 7), 0.98f) << "the thesis's model: the mean reading";
  EXPECT_FLOAT_EQ(extrapolated(3, 7), 0.9f) << "nearest known pixels: columns 5 (radius 2)";
  EXPECT_FLOAT_EQ(extrapolated(3, 6), 0.9f);
  EXPECT_FLOAT_EQ(calibrated(0, 7), 1.0f) << "never valid: the geometry";
  EXPECT_FLOAT_EQ(extrapolated(0, 7), 0.9f);
  EXPECT_FLOAT_EQ(extrapolated(3, 5), 0.88f) << "a calibrated pixel keeps its own";
  EXPECT_FLOAT_EQ(extrapolated(4, 3), 0.9f);

  // However far the nearest calibrated pixels are (a large image's wide far corner).
  FloorModel wide;
  wide.range_m = cv::Mat_<float>(20, 40, 0.95f);
  wide.reliable_sd_m = cv::Mat_<float>(20, 40, kNaN);
  for (int v = 0; v < 3; ++v) {
    wide.range_m(v, 0) = 0.9f;
    wide.reliable_sd_m(v, 0) = 0.003f;
  }
  EXPECT_FLOAT_EQ(ExtrapolatedFloorRange(wide, cv::Mat_<float>(20, 40, 1.0f))(19, 39), 0.9f);

  FloorModel without_dl = m;
  without_dl.reliable_sd_m = cv::Mat_<float>();
  const cv::Mat_<float> same = ExtrapolatedFloorRange(without_dl, geometry);
  EXPECT_EQ(cv::norm(same, calibrated, cv::NORM_INF), 0.0) << "nothing known: the model's";
}

TEST(PooledFloorNoiseTest, IsTheNeighbourhoodsRmsButNeverBelowThePixelsOwn) {
  FloorModel m;
  m.reliable_sd_m = cv::Mat_<float>(5, 5, 0.003f);
  m.reliable_sd_m(2, 2) = 0.009f;
  m.reliable_sd_m(0, 0) = kNaN;
  const cv::Mat_<float> pooled = PooledFloorNoise(m, 1);
  EXPECT_NEAR(pooled(2, 2), 0.009, 1e-6) << "its own sd is the larger";
  EXPECT_NEAR(pooled(2, 1), std::sqrt((8 * 9e-6 + 81e-6) / 9), 1e-6);
  EXPECT_NEAR(pooled(0, 0), 0.003, 1e-6) << "no sd of its own: its neighbours'";
  EXPECT_NEAR(pooled(4, 4), 0.003, 1e-6);
}

}  // namespace
}  // namespace tofguard::nodes
