#include "nodes/uncertainty.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

constexpr double kL_m = 7.49;  // unambiguous range at 20 MHz

TEST(UncertaintyTest, UnambiguousRangeAt20MHzIs749cm) {
  EXPECT_NEAR(UnambiguousRange(20e6), 7.49, 0.005);  // eq. 3.2, SPEC §2
}

TEST(UncertaintyTest, RangeUncertaintyFollowsEquation42) {
  // dL = L / sqrt(8) * sqrt(I) / (2 A) = 7.49 / 2.8284 * 20 / 200 = 0.2648 m.
  EXPECT_NEAR(RangeUncertainty(100.0f, 400.0f, kL_m), 0.2648, 1e-4);
  // Four times the intensity doubles dL; twice the amplitude halves it.
  EXPECT_NEAR(RangeUncertainty(100.0f, 1600.0f, kL_m), 0.5296, 1e-4);
  EXPECT_NEAR(RangeUncertainty(200.0f, 400.0f, kL_m), 0.1324, 1e-4);
}

TEST(UncertaintyTest, ZeroIntensityIsPerfectlyCertain) {
  EXPECT_EQ(RangeUncertainty(100.0f, 0.0f, kL_m), 0.0f);
}

TEST(UncertaintyTest, ZeroOrNegativeAmplitudeIsInfinitelyUncertain) {
  EXPECT_EQ(RangeUncertainty(0.0f, 400.0f, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(-0.0f, 400.0f, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(-5.0f, 400.0f, kL_m), kInf);
}

TEST(UncertaintyTest, NegativeIntensityIsInfinitelyUncertain) {
  EXPECT_EQ(RangeUncertainty(100.0f, -1.0f, kL_m), kInf);
}

TEST(UncertaintyTest, NonFiniteInputsAreInfinitelyUncertain) {
  EXPECT_EQ(RangeUncertainty(kNaN, 400.0f, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(100.0f, kNaN, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(kInf, 400.0f, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(100.0f, kInf, kL_m), kInf);
  EXPECT_EQ(RangeUncertainty(-kInf, 400.0f, kL_m), kInf);
}

TEST(UncertaintyTest, ImageGetsEquation42PerPixel) {
  const cv::Mat_<float> amplitude = (cv::Mat_<float>(1, 3) << 100.0f, 0.0f, 200.0f);
  const cv::Mat_<float> intensity = (cv::Mat_<float>(1, 3) << 400.0f, 400.0f, kNaN);
  cv::Mat_<float> dl_m;
  ComputeUncertainty(amplitude, intensity, kL_m, &dl_m);
  ASSERT_EQ(dl_m.size(), cv::Size(3, 1));
  EXPECT_NEAR(dl_m(0, 0), 0.2648, 1e-4);
  EXPECT_EQ(dl_m(0, 1), kInf);
  EXPECT_EQ(dl_m(0, 2), kInf);
}

TEST(UncertaintyTest, ImageMatchesSinglePixelFunctionExactly) {
  const cv::Mat_<float> amplitude = (cv::Mat_<float>(2, 3) << 1, 7, 50, 333, 1e-3f, 4096);
  const cv::Mat_<float> intensity = (cv::Mat_<float>(2, 3) << 2, 0, 9, 1e5f, 3, -2);
  cv::Mat_<float> dl_m;
  ComputeUncertainty(amplitude, intensity, kL_m, &dl_m);
  for (int v = 0; v < 2; ++v) {
    for (int u = 0; u < 3; ++u) {
      EXPECT_FLOAT_EQ(dl_m(v, u), RangeUncertainty(amplitude(v, u), intensity(v, u), kL_m))
          << "pixel " << u << "," << v;
    }
  }
}

TEST(UncertaintyTest, ImageRegionsThatAreNotContinuousWork) {
  cv::Mat_<float> amplitude(3, 4, 100.0f);
  cv::Mat_<float> intensity(3, 4, 400.0f);
  amplitude(1, 2) = 0.0f;
  cv::Mat_<float> dl_m;
  ComputeUncertainty(amplitude(cv::Rect(1, 0, 2, 3)), intensity(cv::Rect(1, 0, 2, 3)), kL_m, &dl_m);
  ASSERT_EQ(dl_m.size(), cv::Size(2, 3));
  EXPECT_NEAR(dl_m(0, 0), 0.2648, 1e-4);
  EXPECT_EQ(dl_m(1, 1), kInf);
  EXPECT_NEAR(dl_m(2, 1), 0.2648, 1e-4);
}

TEST(UncertaintyTest, ImageReusesTheOutputBuffer) {
  const cv::Mat_<float> amplitude(48, 64, 100.0f);
  const cv::Mat_<float> intensity(48, 64, 400.0f);
  cv::Mat_<float> dl_m;
  ComputeUncertainty(amplitude, intensity, kL_m, &dl_m);
  const uchar* buffer = dl_m.data;
  ComputeUncertainty(amplitude, intensity, kL_m, &dl_m);
  EXPECT_EQ(dl_m.data, buffer);
}

TEST(UncertaintyTest, ImagesOfDifferentSizesAreRejected) {
  cv::Mat_<float> dl_m;
  EXPECT_THROW(
      ComputeUncertainty(cv::Mat_<float>(1, 3, 1.0f), cv::Mat_<float>(1, 2, 1.0f), kL_m, &dl_m),
      cv::Exception);
}

TEST(UncertaintyTest, OutputSharingAnInputIsRejected) {
  cv::Mat_<float> amplitude(1, 3, 100.0f);
  const cv::Mat_<float> intensity(1, 3, 400.0f);
  EXPECT_THROW(ComputeUncertainty(amplitude, intensity, kL_m, &amplitude), cv::Exception);
}

TEST(UncertaintyTest, DefaultOptionsAreValid) { EXPECT_EQ(UncertaintyOptions{}.Validate(), ""); }

TEST(UncertaintyTest, ThresholdOutOfRangeIsNamedInTheError) {
  UncertaintyOptions options;
  options.threshold_m = 7.0;
  EXPECT_EQ(options.Validate(), "uncertainty.threshold_m must be in [0.01, 5], got 7");
  options.threshold_m = 0.0;
  EXPECT_NE(options.Validate(), "");
  options.threshold_m = std::nan("");
  EXPECT_NE(options.Validate(), "");
}

}  // namespace
}  // namespace tofguard::nodes
