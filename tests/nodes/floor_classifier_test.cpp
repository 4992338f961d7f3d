// The minimum object height (CameraConfig::min_object_height_m) through every floor method.
#include "nodes/floor_classifier.h"

#include <gtest/gtest.h>

#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr int kFloor = static_cast<int>(PixelClass::kFloor);
constexpr int kObstacle = static_cast<int>(PixelClass::kObstacle);
constexpr int kNegative = static_cast<int>(PixelClass::kNegative);

constexpr FloorMethod kEveryMethod[] = {FloorMethod::kSimple, FloorMethod::kCalibrated,
                                        FloorMethod::kSlope, FloorMethod::kRansac};

// The class counts of a frame of the default left camera (0.40 m up) in which a 12 x 12 block of
// pixels sees a level surface `height_m` above the floor (negative: below it, a drop) and the
// rest sees the floor. Every reading is `scale` of the true range, as a camera's systematic
// error (the thesis's uncalibrated 6-13 % short); the calibrated methods' floor reference has
// the same error, the geometric one (simple, RANSAC) none.
std::array<int, kPixelClassCount> Classified(FloorMethod method, double height_m,
                                             double min_object_height_m) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const bool calibrated = NeedsFloorModel(method);
  const float scale = calibrated ? 0.92f : 1.0f;
  const cv::Mat_<float> reference_m = g.floor_range_m * scale;
  cv::Mat_<float> range = reference_m.clone();
  const float h_c = static_cast<float>(g.origin_m.z());
  // A point z above the floor on a ray meets it at d_T (1 - z / h_C).
  range(cv::Rect(26, 18, 12, 12)) *= 1.0f - static_cast<float>(height_m) / h_c;
  const cv::Mat_<float> dl(range.size(), 0.05f);
  const FloorReference reference{&g, calibrated ? &reference_m : nullptr, {}, min_object_height_m};
  cv::Mat_<uint8_t> classes;
  RansacScratch scratch;
  return ClassifyFloor(method, range, dl, reference, {}, {}, {}, {}, 0, &scratch, &classes)
      .class_count;
}

TEST(MinObjectHeightTest, EveryFloorMethodReportsWhatIsAboveItAndNothingBelow) {
  for (FloorMethod method : kEveryMethod) {
    SCOPED_TRACE(FloorMethodName(method));
    EXPECT_EQ(Classified(method, 0.045, 0.05)[kObstacle], 0) << "4.5 cm under a 5 cm minimum";
    EXPECT_EQ(Classified(method, 0.055, 0.05)[kObstacle], 144) << "5.5 cm";
    EXPECT_EQ(Classified(method, -0.045, 0.05)[kNegative], 0) << "a drop 4.5 cm deep";
    EXPECT_EQ(Classified(method, -0.055, 0.05)[kNegative], 144);
    EXPECT_EQ(Classified(method, 0.045, 0.05)[kFloor], 64 * 48);
  }
}

TEST(MinObjectHeightTest, WithoutItTheRelativeWindowIsTheHeight) {
  // floor.threshold 7 % of the camera's 0.40 m: 2.8 cm; the RANSAC plane's band 1 cm.
  for (FloorMethod method : {FloorMethod::kSimple, FloorMethod::kCalibrated}) {
    SCOPED_TRACE(FloorMethodName(method));
    EXPECT_EQ(Classified(method, 0.026, 0.0)[kObstacle], 0);
    EXPECT_EQ(Classified(method, 0.030, 0.0)[kObstacle], 144);
    EXPECT_EQ(Classified(method, 0.045, 0.0)[kObstacle], 144) << "reported without the minimum";
  }
  EXPECT_EQ(Classified(FloorMethod::kRansac, 0.015, 0.0)[kObstacle], 144);
}

TEST(MinObjectHeightTest, MakesTheRelativeWindowOfTheCamerasHeight) {
  FloorOptions floor;
  floor.threshold = 0.07;
  EXPECT_DOUBLE_EQ(WindowForHeight(floor, 0.04, 0.40).threshold, 0.1);
  EXPECT_DOUBLE_EQ(WindowForHeight(floor, 0.0, 0.40).threshold, 0.07) << "none: as configured";
  EXPECT_DOUBLE_EQ(WindowForHeight(floor, 0.04, 0.0).threshold, 0.07);
  EXPECT_DOUBLE_EQ(WindowForHeight(floor, 0.5, 0.40).threshold, FloorOptions::kMaxThreshold);
}

}  // namespace
}  // namespace tofguard::nodes
