#include "nodes/flying_pixels.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

FlyingPixelOptions On() {
  FlyingPixelOptions o;
  o.enabled = true;
  return o;
}

TEST(FlyingPixelTest, APixelBetweenABoxEdgeAndTheFloorBehindIsRemoved) {
  // A row across a box's top edge: box at 0.45 m, floor behind it at 0.75 m, and between them
  // the pixel that saw both and reads 0.60 m.
  cv::Mat_<float> d = (cv::Mat_<float>(3, 5) << 0.45f, 0.45f, 0.60f, 0.75f, 0.75f,  //
                       0.45f, 0.45f, 0.60f, 0.75f, 0.75f,                           //
                       0.45f, 0.45f, 0.60f, 0.75f, 0.75f);
  cv::Mat_<float> dl(d.size(), 0.1f);
  EXPECT_EQ(RejectFlyingPixels(d, On(), &dl), 1);
  EXPECT_EQ(dl(1, 2), kInf);
  EXPECT_EQ(dl(1, 1), 0.1f);
  EXPECT_EQ(dl(1, 3), 0.1f);
}

TEST(FlyingPixelTest, TheFloorsRangeGradientAndTheEdgeItselfStay) {
  // Along the floor the range grows 2 % per pixel; at a plain step (no pixel in between) both
  // sides are real surfaces.
  cv::Mat_<float> d = (cv::Mat_<float>(3, 5) << 1.00f, 1.02f, 1.04f, 1.06f, 1.08f,  //
                       0.45f, 0.45f, 0.45f, 0.75f, 0.75f,                           //
                       1.00f, 1.02f, 1.04f, 1.06f, 1.08f);
  cv::Mat_<float> dl(d.size(), 0.1f);
  EXPECT_EQ(RejectFlyingPixels(d, On(), &dl), 0);
}

TEST(FlyingPixelTest, WorksAlongColumnsToo) {
  cv::Mat_<float> d = (cv::Mat_<float>(3, 3) << 0.5f, 0.5f, 0.5f,  //
                       0.5f, 0.7f, 0.5f,                           //
                       0.5f, 0.9f, 0.5f);
  d(0, 1) = 0.5f;
  cv::Mat_<float> dl(d.size(), 0.1f);
  EXPECT_EQ(RejectFlyingPixels(d, On(), &dl), 1);
  EXPECT_EQ(dl(1, 1), kInf);
}

TEST(FlyingPixelTest, OffByDefaultAndNextToHolesNever) {
  cv::Mat_<float> d = (cv::Mat_<float>(3, 3) << 0.5f, 0.5f, 0.5f,  //
                       0.45f, 0.6f, 0.75f,                         //
                       0.5f, 0.5f, 0.5f);
  cv::Mat_<float> dl(d.size(), 0.1f);
  EXPECT_EQ(RejectFlyingPixels(d, FlyingPixelOptions{}, &dl), 0);
  d(1, 0) = kNaN;
  EXPECT_EQ(RejectFlyingPixels(d, On(), &dl), 0);
  EXPECT_EQ(dl(1, 1), 0.1f);
}

TEST(FlyingPixelTest, ValidatesItsOptionsByName) {
  FlyingPixelOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.jump_fraction = 0;
  EXPECT_NE(o.Validate().find("flying_pixels.jump_fraction"), std::string::npos);
}

}  // namespace
}  // namespace tofguard::nodes
