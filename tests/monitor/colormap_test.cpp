// The monitor's colours are fixed functions of the value: the same depth, the same colour.
#include "monitor/colormap.h"

#include <limits>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

namespace tofguard::monitor {
namespace {

TEST(ColormapTest, DepthMapsOntoTurboOverTheFixedRange) {
  EXPECT_EQ(DepthColor(0.0f, 0.0, 1.5), TurboAt(0.0));
  EXPECT_EQ(DepthColor(0.75f, 0.0, 1.5), TurboAt(0.5));
  EXPECT_EQ(DepthColor(1.5f, 0.0, 1.5), TurboAt(1.0));
  EXPECT_NE(TurboAt(0.0), TurboAt(1.0));
}

TEST(ColormapTest, DepthOutsideTheRangeClampsToItsEnds) {
  EXPECT_EQ(DepthColor(-0.2f, 0.0, 1.5), TurboAt(0.0));
  EXPECT_EQ(DepthColor(7.0f, 0.0, 1.5), TurboAt(1.0));
}

TEST(ColormapTest, NoReadingIsAColourOnNeitherRamp) {
  EXPECT_EQ(DepthColor(kNaN, 0.0, 1.5), kNoReadingColor);
  EXPECT_EQ(DepthColor(kInf, 0.0, 1.5), kNoReadingColor);
  EXPECT_EQ(UncertaintyColor(kNaN, 0.4), kNoReadingColor);
  for (int i = 0; i <= 255; ++i) {
    EXPECT_NE(TurboAt(i / 255.0), kNoReadingColor) << i;
    EXPECT_NE(ViridisAt(i / 255.0), kNoReadingColor) << i;
    EXPECT_NE(ViridisAt(i / 255.0), kUnreliableColor) << i;
  }
}

TEST(ColormapTest, TheSameDepthGivesTheSameColourInAnyImage) {
  cv::Mat_<float> a(1, 3);
  a << 0.5f, 1.0f, kNaN;
  cv::Mat_<float> b(1, 3);
  b << 1.4f, 0.5f, 0.2f;
  RgbaImage ca;
  RgbaImage cb;
  ColorizeDepth(a, 0.0, 1.5, &ca);
  ColorizeDepth(b, 0.0, 1.5, &cb);
  EXPECT_EQ(ca(0, 0), cb(0, 1));  // 0.5 m in both
  const Rgba expected = DepthColor(1.0f, 0.0, 1.5);
  EXPECT_EQ(ca(0, 1), cv::Vec4b(expected.r, expected.g, expected.b, 255));
  EXPECT_EQ(ca(0, 2), cv::Vec4b(128, 128, 128, 255));
}

TEST(ColormapTest, UncertaintyAboveTheThresholdIsHighlighted) {
  EXPECT_EQ(UncertaintyColor(0.41f, 0.4), kUnreliableColor);
  EXPECT_EQ(UncertaintyColor(kInf, 0.4), kUnreliableColor);
  EXPECT_EQ(UncertaintyColor(0.5f, 0.5), ViridisAt(1.0));  // at the threshold: still reliable
  EXPECT_EQ(UncertaintyColor(0.0f, 0.4), ViridisAt(0.0));
}

TEST(ColormapTest, EveryClassHasItsOwnColour) {
  std::set<std::tuple<int, int, int>> colours;
  for (uint8_t k = 0; k < kPixelClassCount; ++k) {
    const Rgba c = ClassColor(k);
    colours.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(colours.size(), static_cast<size_t>(kPixelClassCount));
  EXPECT_EQ(ClassColor(static_cast<uint8_t>(PixelClass::kUnreliable)), kUnreliableColor);
  EXPECT_STREQ(ClassName(static_cast<uint8_t>(PixelClass::kNegative)), "drop");
}

TEST(ColormapTest, EachSourceHasItsOwnColour) {
  EXPECT_EQ(SourceColor(BeamSource::kLaser), kLaserColor);
  EXPECT_EQ(SourceColor(BeamSource::kCamera0), CameraColor(0));
  EXPECT_EQ(SourceColor(CameraSource(1)), CameraColor(1));
  EXPECT_NE(CameraColor(0), CameraColor(1));
  EXPECT_NE(CameraColor(0), kLaserColor);
}

// Amplitude in grey on a log scale between fixed ends: a decade is the same step of grey
// wherever it lies, and no reading keeps its own grey.
TEST(ColormapTest, AmplitudeIsGreyOnALogScale) {
  EXPECT_EQ(AmplitudeColor(1.0f, 1.0, 1000.0), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(AmplitudeColor(5000.0f, 1.0, 1000.0), (Rgba{255, 255, 255, 255}));
  const Rgba ten = AmplitudeColor(10.0f, 1.0, 1000.0);
  const Rgba hundred = AmplitudeColor(100.0f, 1.0, 1000.0);
  EXPECT_EQ(ten.r, 85);
  EXPECT_EQ(hundred.r, 170);
  EXPECT_EQ(ten.r, ten.g);
  for (float none : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
    EXPECT_EQ(AmplitudeColor(none, 1.0, 1000.0), kNoReadingColor);
  }
  for (int i = 0; i <= 1000; ++i) {
    EXPECT_NE(AmplitudeColor(1.0f + i, 1.0, 1000.0), kNoReadingColor) << i;
    EXPECT_NE(RampAt(Ramp::kGrey, i / 1000.0), kNoReadingColor) << i;
  }
}

// Every depth ramp runs from its first colour at min to its last at max.
TEST(ColormapTest, EachDepthRampSpansTheFixedRange) {
  for (const Ramp ramp : {Ramp::kTurbo, Ramp::kViridis, Ramp::kGrey}) {
    EXPECT_EQ(DepthColor(0.0f, 0.0, 1.5, ramp), RampAt(ramp, 0.0));
    EXPECT_EQ(DepthColor(3.0f, 0.0, 1.5, ramp), RampAt(ramp, 1.0));
    EXPECT_NE(RampAt(ramp, 0.0), RampAt(ramp, 1.0));
  }
  EXPECT_EQ(DepthColor(0.75f, 0.0, 1.5, Ramp::kViridis), ViridisAt(0.5));
}

}  // namespace
}  // namespace tofguard::monitor
