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

// ---- Outline pixels (after the classification) ----

constexpr uint8_t O = static_cast<uint8_t>(PixelClass::kObstacle);
constexpr uint8_t F = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t U = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t N = static_cast<uint8_t>(PixelClass::kNegative);

FlyingPixelOptions Outline() {
  FlyingPixelOptions o;
  o.outline_fraction = 0.06;
  return o;
}

TEST(OutlinePixelTest, TheMixedPixelsBesideALegAreUnreliableTheLegStays) {
  // A row across a thin leg (0.45 m) before the floor (0.75 m behind it): the pixels that saw
  // both read between and were classified obstacle, as far as they read short of the floor.
  cv::Mat_<float> d = (cv::Mat_<float>(1, 7) << 0.75f, 0.62f, 0.45f, 0.44f, 0.45f, 0.58f, 0.75f);
  cv::Mat_<uint8_t> c = (cv::Mat_<uint8_t>(1, 7) << F, O, O, O, O, O, F);
  std::array<int, kPixelClassCount> count{};
  count[O] = 5;
  count[F] = 2;
  EXPECT_EQ(RejectOutlinePixels(d, Outline(), &c, &count), 2);
  const cv::Mat_<uint8_t> expected = (cv::Mat_<uint8_t>(1, 7) << F, U, O, O, O, U, F);
  EXPECT_EQ(cv::countNonZero(c != expected), 0);
  EXPECT_EQ(count[O], 3);
  EXPECT_EQ(count[U], 2);
}

TEST(OutlinePixelTest, ASurfaceFacingTheCameraAGrazingFaceAndDropsStay) {
  // A box face (ranges within 2 % per pixel), then a grazing face rising 10 % per pixel that
  // ends on the floor farther behind: only its last pixel is an outline pixel; a drop
  // (kNegative) behind a nearer obstacle is never one.
  cv::Mat_<float> d = (cv::Mat_<float>(3, 6) << 0.50f, 0.51f, 0.52f, 0.53f, 0.54f, 0.80f,  //
                       0.50f, 0.55f, 0.61f, 0.67f, 0.74f, 0.90f,                           //
                       0.50f, 0.70f, 0.75f, 0.75f, 0.75f, 0.75f);
  cv::Mat_<uint8_t> c = (cv::Mat_<uint8_t>(3, 6) << O, O, O, O, O, F,  //
                         O, O, O, O, O, F,                             //
                         O, N, N, N, N, N);
  // Rows judged one at a time: the diagonals would mix the rows' different surfaces.
  for (int v = 0; v < 3; ++v) {
    cv::Mat_<float> row = d.row(v).clone();
    cv::Mat_<uint8_t> cls = c.row(v).clone();
    EXPECT_EQ(RejectOutlinePixels(row, Outline(), &cls, nullptr), v == 1 ? 1 : 0) << "row " << v;
    if (v == 1) {
      EXPECT_EQ(cls(0, 4), U);
    }
  }
}

// The near edge of a low object: the floor beside it reads about its range (the floor in front
// of it), so the pixel is not between two surfaces, whatever its noisy neighbour reads.
TEST(OutlinePixelTest, AnEdgeWithTheFloorAtItsOwnRangeStays) {
  cv::Mat_<float> d = (cv::Mat_<float>(1, 4) << 0.46f, 0.45f, 0.41f, 0.42f);
  cv::Mat_<uint8_t> c = (cv::Mat_<uint8_t>(1, 4) << F, O, O, O);
  EXPECT_EQ(RejectOutlinePixels(d, Outline(), &c, nullptr), 0);
}

TEST(OutlinePixelTest, OffByDefaultAndValidated) {
  cv::Mat_<float> d = (cv::Mat_<float>(1, 3) << 0.45f, 0.62f, 0.75f);
  cv::Mat_<uint8_t> c = (cv::Mat_<uint8_t>(1, 3) << O, O, F);
  EXPECT_EQ(RejectOutlinePixels(d, FlyingPixelOptions{}, &c, nullptr), 0);
  EXPECT_EQ(c(0, 1), O);
  FlyingPixelOptions o;
  o.outline_fraction = 0.005;
  EXPECT_NE(o.Validate().find("flying_pixels.outline_fraction"), std::string::npos);
}

TEST(FlyingPixelTest, ValidatesItsOptionsByName) {
  FlyingPixelOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.jump_fraction = 0;
  EXPECT_NE(o.Validate().find("flying_pixels.jump_fraction"), std::string::npos);
}

}  // namespace
}  // namespace tofguard::nodes
