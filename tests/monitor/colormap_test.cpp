// The monitor's colours are fixed functions of the value: the same depth, the same colour.
#include "monitor/colormap.h"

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

}  // namespace
}  // namespace tofguard::monitor
