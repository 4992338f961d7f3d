#include "nodes/floor_simple.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/robot_model.h"

namespace tofguard::nodes {
namespace {

constexpr uint8_t kNoReturn = static_cast<uint8_t>(PixelClass::kNoReturn);
constexpr uint8_t kUnreliable = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);

constexpr float kReliable_m = 0.1f;   // dL well below the default 0.4 threshold
constexpr float kUncertain_m = 0.5f;  // dL above it
constexpr double kDeg = std::numbers::pi / 180.0;

// Classifies one row of pixels with the default options (7 %, dL 0.4) unless given others.
cv::Mat_<uint8_t> Classify(std::initializer_list<float> d_m, std::initializer_list<float> dl_m,
                           std::initializer_list<float> d_t_m, FloorOptions floor = {},
                           std::array<int, kPixelClassCount>* count = nullptr) {
  const cv::Mat_<float> distance(1, static_cast<int>(d_m.size()), const_cast<float*>(d_m.begin()));
  const cv::Mat_<float> dl(1, static_cast<int>(dl_m.size()), const_cast<float*>(dl_m.begin()));
  const cv::Mat_<float> d_t(1, static_cast<int>(d_t_m.size()), const_cast<float*>(d_t_m.begin()));
  cv::Mat_<uint8_t> classes;
  const auto counted =
      ClassifyFloorSimple(distance, dl, d_t, floor, UncertaintyOptions{}, &classes);
  if (count != nullptr) *count = counted;
  return classes;
}

std::vector<uint8_t> Row(const cv::Mat_<uint8_t>& classes) {
  return std::vector<uint8_t>(classes.begin(), classes.end());
}

TEST(FloorSimpleTest, NanDistanceIsNoReturn) {
  EXPECT_EQ(Row(Classify({kNaN, kNaN}, {kReliable_m, kInf}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kNoReturn, kNoReturn}));
}

TEST(FloorSimpleTest, ReadingsWithinSevenPercentOfTheFloorAreFloor) {
  EXPECT_EQ(Row(Classify({0.94f, 1.0f, 1.06f}, {kReliable_m, kReliable_m, kReliable_m},
                         {1.0f, 1.0f, 1.0f})),
            (std::vector<uint8_t>{kFloor, kFloor, kFloor}));
}

TEST(FloorSimpleTest, TheWindowEdgeIsStillFloor) {
  // dd = |d_T - d_M| / d_T = 0.25 exactly (binary-exact numbers), and dd <= threshold is floor.
  FloorOptions floor;
  floor.threshold = 0.25;
  EXPECT_EQ(Row(Classify({0.75f, 1.25f}, {kReliable_m, kReliable_m}, {1.0f, 1.0f}, floor)),
            (std::vector<uint8_t>{kFloor, kFloor}));
}

TEST(FloorSimpleTest, NearerThanTheFloorIsObstacle) {
  EXPECT_EQ(Row(Classify({0.92f, 0.3f}, {kReliable_m, kReliable_m}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kObstacle, kObstacle}));
}

TEST(FloorSimpleTest, FartherThanTheFloorIsNegative) {
  EXPECT_EQ(Row(Classify({1.08f, 3.0f}, {kReliable_m, kReliable_m}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kNegative, kNegative}));
}

TEST(FloorSimpleTest, ThesisDropExampleFirstDeepPixelIsNegative) {
  // Fig. 4.18: the edge is 11 cm from the sensor, the first pixel past it reads 20 cm.
  EXPECT_EQ(Row(Classify({0.20f}, {kReliable_m}, {0.12f})), (std::vector<uint8_t>{kNegative}));
}

TEST(FloorSimpleTest, UnreliablePixelBeyondTheFloorIsStillNegative) {
  // The safety exception of thesis 5.1.1 (stairs): a drop is never filtered away as noise.
  EXPECT_EQ(Row(Classify({1.5f, 1.5f}, {kUncertain_m, kInf}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kNegative, kNegative}));
}

TEST(FloorSimpleTest, UnreliablePixelOnOrAboveTheFloorIsUnreliable) {
  EXPECT_EQ(Row(Classify({1.0f, 0.5f}, {kUncertain_m, kInf}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kUnreliable, kUnreliable}));
}

TEST(FloorSimpleTest, NanUncertaintyIsUnreliable) {
  EXPECT_EQ(Row(Classify({1.0f, 0.5f}, {kNaN, kNaN}, {1.0f, 1.0f})),
            (std::vector<uint8_t>{kUnreliable, kUnreliable}));
}

TEST(FloorSimpleTest, RayThatNeverMeetsTheFloorSeesAnObstacle) {
  // d_T = +inf: the pixel looks at or above the horizon, so whatever it sees stands above the
  // floor; it is never negative, and still subject to the dL test.
  EXPECT_EQ(Row(Classify({3.0f, 3.0f, kInf}, {kReliable_m, kUncertain_m, kReliable_m},
                         {kInf, kInf, kInf})),
            (std::vector<uint8_t>{kObstacle, kUnreliable, kObstacle}));
}

TEST(FloorSimpleTest, TheWindowGrowsWithDistance) {
  // 5 cm too far is a drop at 0.5 m (10 %) but floor at 1 m (5 %).
  EXPECT_EQ(Row(Classify({0.55f, 1.05f}, {kReliable_m, kReliable_m}, {0.5f, 1.0f})),
            (std::vector<uint8_t>{kNegative, kFloor}));
}

TEST(FloorSimpleTest, CountsPixelsPerClass) {
  std::array<int, kPixelClassCount> count{};
  Classify({kNaN, 1.0f, 1.0f, 0.5f, 1.5f, 1.0f}, {0.1f, kUncertain_m, 0.1f, 0.1f, 0.1f, 0.1f},
           {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f}, {}, &count);
  EXPECT_EQ(count, (std::array<int, kPixelClassCount>{1, 1, 2, 1, 1}));
}

TEST(FloorSimpleTest, ReusesTheOutputBuffer) {
  const cv::Mat_<float> distance(48, 64, 1.0f);
  const cv::Mat_<float> dl(48, 64, 0.1f);
  const cv::Mat_<float> d_t(48, 64, 1.0f);
  cv::Mat_<uint8_t> classes;
  ClassifyFloorSimple(distance, dl, d_t, {}, {}, &classes);
  const uchar* buffer = classes.data;
  const auto count = ClassifyFloorSimple(distance, dl, d_t, {}, {}, &classes);
  EXPECT_EQ(classes.data, buffer);
  EXPECT_EQ(count[static_cast<int>(PixelClass::kFloor)], 64 * 48);
}

TEST(FloorSimpleTest, ImagesOfDifferentSizesAreRejected) {
  cv::Mat_<uint8_t> classes;
  EXPECT_THROW(ClassifyFloorSimple(cv::Mat_<float>(1, 3, 1.0f), cv::Mat_<float>(1, 3, 0.1f),
                                   cv::Mat_<float>(1, 2, 1.0f), {}, {}, &classes),
               cv::Exception);
}

// Eq. 4.4 on the optical axis: a 3 x 3 camera has its centre pixel on the axis.
TEST(FloorSimpleTest, FloorRangeOnTheOpticalAxisIsEquation44) {
  CameraIntrinsics in;
  in.width = 3;
  in.height = 3;
  Mount mount;
  mount.z_m = 0.36;
  mount.pitch_rad = 45.0 * kDeg;
  const PixelGeometry g = ComputePixelGeometry(in, mount);
  // h / cos(90 deg - 45 deg) = 0.36 / sin(45 deg) = 0.5091 m.
  EXPECT_NEAR(g.floor_range_m(1, 1), 0.5091, 1e-4);
  EXPECT_NEAR(g.floor_range_m(1, 1), ThesisFloorDistance(0.36, 45.0 * kDeg, 0.0, 0.0), 1e-6);
  // The pixel below the centre tilts down by atan(1 / fy) more; eq. 4.4 is exact on that column.
  EXPECT_NEAR(g.floor_range_m(2, 1),
              ThesisFloorDistance(0.36, 45.0 * kDeg, std::atan(1.0 / in.fy()), 0.0), 1e-6);
}

TEST(FloorSimpleTest, PixelReadingItsGeometricFloorDistanceIsFloor) {
  CameraIntrinsics in;
  in.width = 3;
  in.height = 3;
  Mount mount;
  mount.z_m = 0.36;
  mount.pitch_rad = 45.0 * kDeg;
  const PixelGeometry g = ComputePixelGeometry(in, mount);
  cv::Mat_<float> distance = g.floor_range_m.clone();
  distance(1, 1) = 0.40f;  // something 11 cm in front of the floor on the optical axis
  cv::Mat_<uint8_t> classes;
  const auto count =
      ClassifyFloorSimple(distance, cv::Mat_<float>(3, 3, 0.1f), g.floor_range_m, {}, {}, &classes);
  EXPECT_EQ(classes(1, 1), kObstacle);
  EXPECT_EQ(count[static_cast<int>(PixelClass::kFloor)], 8);
}

TEST(FloorSimpleTest, DefaultOptionsAreValid) { EXPECT_EQ(FloorOptions{}.Validate(), ""); }

TEST(FloorSimpleTest, ThresholdOutOfRangeIsNamedInTheError) {
  FloorOptions options;
  options.threshold = 7.0;  // percent given where a fraction is expected
  EXPECT_EQ(options.Validate(), "floor.threshold must be in [0.005, 0.5], got 7");
  options.threshold = std::nan("");
  EXPECT_NE(options.Validate(), "");
}

TEST(FloorSimpleUnreliableDropTest, UnreliablePixelNeedsTheLargerMarginToCountAsADrop) {
  // d_T = 1 m for all three; dL 1.0 is above the 0.4 threshold: unreliable.
  const cv::Mat_<float> distance = (cv::Mat_<float>(1, 3) << 1.10f, 1.25f, 1.10f);
  const cv::Mat_<float> dl = (cv::Mat_<float>(1, 3) << 1.0f, 1.0f, 0.1f);
  const cv::Mat_<float> floor_range = (cv::Mat_<float>(1, 3) << 1.0f, 1.0f, 1.0f);
  FloorOptions floor;
  floor.threshold = 0.07;
  floor.unreliable_negative_threshold = 0.2;
  UncertaintyOptions uncertainty;
  uncertainty.threshold_m = 0.4;
  cv::Mat_<uint8_t> classes;
  ClassifyFloorSimple(distance, dl, floor_range, floor, uncertainty, &classes);
  EXPECT_EQ(classes(0, 0), static_cast<uint8_t>(PixelClass::kUnreliable)) << "noise, not a drop";
  EXPECT_EQ(classes(0, 1), static_cast<uint8_t>(PixelClass::kNegative)) << "a real drop";
  EXPECT_EQ(classes(0, 2), static_cast<uint8_t>(PixelClass::kNegative))
      << "reliable: 7 % is enough";
}

TEST(FloorSimpleUnreliableDropTest, ValidateNamesTheOption) {
  FloorOptions floor;
  floor.unreliable_negative_threshold = 2.0;
  EXPECT_NE(floor.Validate().find("floor.unreliable_negative_threshold"), std::string::npos);
}

// A 10 x 10 floor at 1 m read `offset_m` long (the frame's jitter), plus `obstacles` pixels of
// the first rows 20 cm short.
struct OffsetFrame {
  cv::Mat_<float> distance = cv::Mat_<float>(10, 10, 1.0f);
  cv::Mat_<float> dl = cv::Mat_<float>(10, 10, 0.1f);
  cv::Mat_<float> floor = cv::Mat_<float>(10, 10, 1.0f);
  OffsetFrame(float offset_m, int obstacles) {
    distance += offset_m;
    for (int i = 0; i < obstacles; ++i) distance(i / 10, i % 10) = 0.8f;
  }
};

TEST(FrameFloorOffsetTest, IsTheMedianOffsetOfTheFloorLikePixels) {
  FloorOptions floor;
  floor.frame_offset_max_m = 0.03;
  const OffsetFrame f(0.02f, 30);  // 30 obstacle pixels do not move the median
  EXPECT_NEAR(FrameFloorOffset(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}), 0.02,
              0.0006);
  floor.frame_offset_max_m = 0.0;
  EXPECT_EQ(FrameFloorOffset(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}), 0.0f)
      << "off";
  // Rays that never meet the floor, and unreliable pixels, do not count.
  floor.frame_offset_max_m = 0.03;
  OffsetFrame sky(0.02f, 0);
  for (int i = 0; i < 40; ++i) sky.floor(i / 10, i % 10) = kInf;
  for (int i = 40; i < 60; ++i) {
    sky.distance(i / 10, i % 10) = 1.0f;
    sky.dl(i / 10, i % 10) = 0.9f;
  }
  EXPECT_NEAR(FrameFloorOffset(sky.distance, sky.dl, sky.floor, floor, UncertaintyOptions{}), 0.02,
              0.0006);
}

TEST(FrameFloorOffsetTest, IsClampedAndNeedsAFifthOfTheImageToBeFloor) {
  FloorOptions floor;
  floor.frame_offset_max_m = 0.01;
  const OffsetFrame jitter(0.03f, 0);
  EXPECT_NEAR(
      FrameFloorOffset(jitter.distance, jitter.dl, jitter.floor, floor, UncertaintyOptions{}), 0.01,
      1e-6);
  const OffsetFrame wall(0.01f, 81);  // 19 floor-like pixels of 100
  EXPECT_EQ(FrameFloorOffset(wall.distance, wall.dl, wall.floor, floor, UncertaintyOptions{}),
            0.0f);
}

TEST(FrameFloorOffsetTest, PixelsMarkedAsSomethingElseDoNotCount) {
  // 60 pixels of a surface reading 2 cm short (within the window: it counts) outvote the 40 of
  // the floor reading 1 cm long, until the mask names them.
  FloorOptions floor;
  floor.frame_offset_max_m = 0.03;
  OffsetFrame f(0.01f, 0);
  cv::Mat_<uint8_t> exclude(f.distance.size(), uint8_t{0});
  for (int i = 0; i < 60; ++i) {
    f.distance(i / 10, i % 10) = 0.98f;
    exclude(i / 10, i % 10) = 1;
  }
  EXPECT_NEAR(FrameFloorOffset(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}), -0.02,
              0.0006);
  EXPECT_NEAR(FrameFloorOffset(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}, exclude),
              0.01, 0.0006);
  // The 40 left are a fifth of the image or more; 19 are not.
  for (int i = 60; i < 81; ++i) exclude(i / 10, i % 10) = 1;
  EXPECT_EQ(FrameFloorOffset(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}, exclude),
            0.0f);
}

// The jitter moves the near floor (where 7 % is 2.8 cm at 40 cm) out of the window; with the
// offset taken out it is floor again, and an object stays an object.
TEST(FrameFloorOffsetTest, AFrameReadingLongIsStillFloorAndObjectsStayObjects) {
  OffsetFrame f(0.0f, 10);
  f.floor = 0.40f;
  f.distance = 0.43f;                                             // 3 cm long: beyond 7 %
  for (int u = 0; u < 10; ++u) f.distance(0, u) = 0.39f + 0.03f;  // 1 cm short + jitter
  for (int u = 0; u < 3; ++u) f.distance(1, u) = 0.34f + 0.03f;   // 6 cm short + jitter
  FloorOptions floor;
  cv::Mat_<uint8_t> classes;
  ClassifyFloorSimple(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}, &classes);
  EXPECT_EQ(classes(5, 5), kNegative) << "without the offset the whole floor is a drop";
  floor.frame_offset_max_m = 0.05;
  float offset = 0.0f;
  ClassifyFloorSimple(f.distance, f.dl, f.floor, floor, UncertaintyOptions{}, &classes, {},
                      &offset);
  EXPECT_NEAR(offset, 0.03, 0.0006);
  EXPECT_EQ(classes(5, 5), kFloor);
  EXPECT_EQ(classes(0, 5), kFloor);
  EXPECT_EQ(classes(1, 1), kObstacle);
}

TEST(NoiseAwareWindowTest, ANoisyPixelGetsAWindowOfItsNoiseAQuietOneKeepsTheRelativeOne) {
  // Both read 9 cm short of a 1 m floor; one is known to be noisy (2.5 cm sd), one quiet.
  const cv::Mat_<float> distance = (cv::Mat_<float>(1, 3) << 0.91f, 0.91f, 0.91f);
  const cv::Mat_<float> dl(1, 3, 0.1f);
  const cv::Mat_<float> d_t(1, 3, 1.0f);
  const cv::Mat_<float> sd = (cv::Mat_<float>(1, 3) << 0.025f, 0.002f, kNaN);
  FloorOptions floor;
  floor.noise_sigmas = 4.0;
  cv::Mat_<uint8_t> classes;
  ClassifyFloorSimple(distance, dl, d_t, floor, UncertaintyOptions{}, &classes, FloorNoise{&sd});
  EXPECT_EQ(Row(classes), (std::vector<uint8_t>{kFloor, kObstacle, kObstacle}))
      << "4 x 2.5 cm = 10 cm > 9 cm; 4 x 0.2 cm < 7 cm; unknown noise: 7 %";
  floor.noise_sigmas = 0.0;
  ClassifyFloorSimple(distance, dl, d_t, floor, UncertaintyOptions{}, &classes, FloorNoise{&sd});
  EXPECT_EQ(classes(0, 0), kObstacle) << "off";
}

// A reliable pixel the model knows no noise for gets per_dl times its dL; an unreliable one
// keeps its own drop rule.
TEST(NoiseAwareWindowTest, APixelOfUnknownNoiseTakesItFromItsDl) {
  // 9 cm short and 9 cm long of a 1 m floor, noise unknown.
  const cv::Mat_<float> distance = (cv::Mat_<float>(1, 4) << 0.91f, 0.91f, 1.09f, 1.09f);
  const cv::Mat_<float> dl = (cv::Mat_<float>(1, 4) << 0.35f, 0.1f, 0.35f, 0.6f);
  const cv::Mat_<float> d_t(1, 4, 1.0f);
  const cv::Mat_<float> sd(1, 4, kNaN);
  FloorOptions floor;
  floor.noise_sigmas = 6.0;
  cv::Mat_<uint8_t> classes;
  ClassifyFloorSimple(distance, dl, d_t, floor, UncertaintyOptions{}, &classes,
                      FloorNoise{&sd, 0.05f});
  EXPECT_EQ(Row(classes), (std::vector<uint8_t>{kFloor, kObstacle, kFloor, kUnreliable}))
      << "6 x 0.05 x 0.35 m = 10.5 cm > 9 cm; 6 x 0.05 x 0.1 m = 3 cm < 7 cm; "
         "unreliable: 9 % is below the unreliable drop rule's 20 %";
  ClassifyFloorSimple(distance, dl, d_t, floor, UncertaintyOptions{}, &classes, FloorNoise{&sd});
  EXPECT_EQ(Row(classes), (std::vector<uint8_t>{kObstacle, kObstacle, kNegative, kUnreliable}))
      << "without per_dl: the relative 7 %";
}

TEST(NoiseAwareWindowTest, ValidateNamesTheOptions) {
  FloorOptions floor;
  floor.noise_sigmas = -1.0;
  EXPECT_NE(floor.Validate().find("floor.noise_sigmas"), std::string::npos);
  floor.noise_sigmas = 0.0;
  floor.frame_offset_max_m = 0.5;
  EXPECT_NE(floor.Validate().find("floor.frame_offset_max_m"), std::string::npos);
}

}  // namespace
}  // namespace tofguard::nodes
