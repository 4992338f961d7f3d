#include "nodes/floor_slope.h"

#include <cmath>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "nodes/floor_classifier.h"
#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);
constexpr double kDeg = std::numbers::pi / 180.0;

// A height field z = height(x, y) in the base frame (vertical faces where it jumps).
using HeightField = std::function<double(double x, double y)>;

// The range along every ray of the default left camera to the height field, by marching in
// 0.5 mm steps: an ideal camera, no noise, no mixed pixels.
cv::Mat_<float> RenderRange(const PixelGeometry& g, const HeightField& height) {
  cv::Mat_<float> range(g.height, g.width, kInf);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const cv::Vec3f r = g.ray(v, u);
      for (double d = 0.05; d < 3.0; d += 0.0005) {
        const double x = g.origin_m.x() + r[0] * d;
        const double y = g.origin_m.y() + r[1] * d;
        const double z = g.origin_m.z() + r[2] * d;
        if (z <= height(x, y)) {
          range(v, u) = static_cast<float>(d);
          break;
        }
      }
    }
  }
  return range;
}

struct Classified {
  cv::Mat_<uint8_t> classes;
  std::array<int, kPixelClassCount> count{};
  InclineFit incline;
};

// The slope test with the calibrated reference = the geometric floor (an ideal calibration).
Classified ClassifySlope(const PixelGeometry& g, const cv::Mat_<float>& range,
                         SlopeFloorOptions slope = {}) {
  const cv::Mat_<float> dl(range.size(), 0.1f);
  const FloorReference reference{&g, &g.floor_range_m, {}};
  Classified out;
  RansacScratch scratch;
  const FloorOutcome outcome = ClassifyFloor(FloorMethod::kSlope, range, dl, reference, {}, {},
                                             slope, {}, 0, &scratch, &out.classes);
  out.count = outcome.class_count;
  out.incline = outcome.incline;
  return out;
}

int Count(const Classified& c, uint8_t cls) { return c.count[cls]; }

// The pixels whose base-frame point (at the measured range) satisfies `where`, and of those
// how many are obstacles.
std::pair<int, int> ObstaclesWhere(const PixelGeometry& g, const cv::Mat_<float>& range,
                                   const Classified& c,
                                   const std::function<bool(const cv::Vec3f&)>& where) {
  int pixels = 0, obstacles = 0;
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      if (!std::isfinite(range(v, u))) continue;
      const cv::Vec3f p =
          cv::Vec3f(static_cast<float>(g.origin_m.x()), static_cast<float>(g.origin_m.y()),
                    static_cast<float>(g.origin_m.z())) +
          g.ray(v, u) * range(v, u);
      if (!where(p)) continue;
      ++pixels;
      obstacles += c.classes(v, u) == kObstacle;
    }
  }
  return {pixels, obstacles};
}

// The ramp scene's incline: rising at 10 deg from 25 cm ahead of the robot front (x = 0.50 m).
double Ramp10(double x, double) { return x < 0.5 ? 0.0 : (x - 0.5) * std::tan(10 * kDeg); }

TEST(SlopeFloorTest, ATenDegreeRampIsFloor) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range = RenderRange(g, Ramp10);
  // The calibrated window test alone reads most of the ramp as an obstacle (thesis sets A, B)...
  cv::Mat_<uint8_t> window;
  const auto window_count = ClassifyFloorSimple(range, cv::Mat_<float>(range.size(), 0.1f),
                                                g.floor_range_m, {}, {}, &window);
  EXPECT_GT(window_count[kObstacle], 64 * 48 / 4);
  // ... the slope test none of it.
  const Classified c = ClassifySlope(g, range);
  EXPECT_TRUE(c.incline.accepted);
  EXPECT_NEAR(c.incline.tilt_deg, 10.0, 0.5);
  EXPECT_GT(c.incline.width_m, 0.25);
  EXPECT_EQ(Count(c, kObstacle), 0);
  EXPECT_EQ(Count(c, kFloor), 64 * 48);
}

TEST(SlopeFloorTest, ARampSteeperThanTheLimitStaysAnObstacleWhereItRisesAboveTheIncline) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range = RenderRange(
      g, [](double x, double) { return x < 0.5 ? 0.0 : (x - 0.5) * std::tan(25 * kDeg); });
  const Classified c = ClassifySlope(g, range);
  const auto [pixels, obstacles] =
      ObstaclesWhere(g, range, c, [](const cv::Vec3f& p) { return p[0] > 0.56f; });
  ASSERT_GT(pixels, 200);
  EXPECT_GT(obstacles, pixels * 9 / 10);
}

TEST(SlopeFloorTest, AThreeCentimetreStepIsAnObstacleAtItsEdge) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range =
      RenderRange(g, [](double x, double) { return x < 0.6 ? 0.0 : 0.03; });
  const Classified c = ClassifySlope(g, range);
  // Every image line along the floor (portrait: u runs along it) that crosses the step has an
  // obstacle pixel within 2 cm of its edge.
  int columns = 0, found = 0;
  for (int v = 0; v < g.height; ++v) {
    bool crosses = false, obstacle = false;
    for (int u = 0; u < g.width; ++u) {
      const cv::Vec3f p = g.ray(v, u) * range(v, u);
      const double x = g.origin_m.x() + p[0];
      if (std::abs(x - 0.6) < 0.02) {
        crosses = true;
        obstacle = obstacle || c.classes(v, u) == kObstacle;
      }
    }
    columns += crosses;
    found += crosses && obstacle;
  }
  ASSERT_GT(columns, 10);
  EXPECT_EQ(found, columns);
}

TEST(SlopeFloorTest, AFlatBoxTopNearTheRobotIsNotFloor) {
  // A 15 cm box 25 cm ahead, wide enough to fill the view's middle: its top is level, but no
  // drivable incline from under the robot reaches 15 cm that soon.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const auto box = [](double x, double y) {
    return (x >= 0.5 && x <= 0.8 && std::abs(y) < 0.5) ? 0.15 : 0.0;
  };
  const cv::Mat_<float> range = RenderRange(g, box);
  const Classified c = ClassifySlope(g, range);
  // Its top, and its front face above the lowest few cm (where the fitted surface bends
  // round the foot of the face onto the floor; the face above stands in the same beams).
  const auto [pixels, obstacles] =
      ObstaclesWhere(g, range, c, [](const cv::Vec3f& p) { return p[2] > 0.05f; });
  ASSERT_GT(pixels, 300);
  EXPECT_EQ(obstacles, pixels);
}

TEST(SlopeFloorTest, OtherClassesAreLeftAlone) {
  // Drops stay drops; floor stays floor; a flat floor is untouched.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range =
      RenderRange(g, [](double x, double) { return x < 0.6 ? 0.0 : -0.18; });
  const Classified c = ClassifySlope(g, range);
  EXPECT_GT(Count(c, kNegative), 100);
  EXPECT_EQ(Count(c, kObstacle), 0);
}

TEST(SlopeFloorTest, AnObjectOnTheRampStaysAnObstacle) {
  // A 10 cm box standing on the ramp 20-30 cm up it: the ramp is floor, the box is not.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const auto scene = [](double x, double y) {
    const double ramp = Ramp10(x, y);
    return (x >= 0.70 && x <= 0.80 && std::abs(y) < 0.3) ? ramp + 0.10 : ramp;
  };
  const cv::Mat_<float> range = RenderRange(g, scene);
  const Classified c = ClassifySlope(g, range);
  // Above its lowest 5 cm, which the 7 % window cannot tell from the surface it stands on (on
  // the flat floor as on the ramp).
  const auto [box_pixels, box_obstacles] = ObstaclesWhere(
      g, range, c, [&](const cv::Vec3f& p) { return p[2] > Ramp10(p[0], p[1]) + 0.05; });
  ASSERT_GT(box_pixels, 30);
  EXPECT_EQ(box_obstacles, box_pixels);
  const auto [ramp_pixels, ramp_obstacles] = ObstaclesWhere(g, range, c, [&](const cv::Vec3f& p) {
    return p[0] < 0.68 && std::abs(p[2] - Ramp10(p[0], p[1])) < 0.005;
  });
  ASSERT_GT(ramp_pixels, 300);
  EXPECT_EQ(ramp_obstacles, 0);
}

TEST(SlopeFloorTest, ANoisyRampIsStillFloor) {
  // 1 cm of range noise, about the far edge's after the 5 x 5 mean: the fitted plane is one
  // for the whole ramp, so the noise of single pixels does not tilt it.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  cv::Mat_<float> range = RenderRange(g, Ramp10);
  cv::Mat_<float> noise(range.size());
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 0.01);
  range += noise;
  const Classified c = ClassifySlope(g, range);
  EXPECT_LT(Count(c, kObstacle), 64 * 48 / 100);
}

// The window around an accepted plane widens to the pixel's floor noise as the floor's does
// (a far-edge pixel the calibrated window knows to be noisy).
TEST(SlopeFloorTest, ThePlanesWindowWidensToTheFloorNoiseAsTheFloorsDoes) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  cv::Mat_<float> range = RenderRange(g, Ramp10);
  int pv = -1, pu = -1;  // a pixel high on the ramp: 15 % nearer than the floor
  for (int v = 0; v < g.height && pv < 0; ++v) {
    for (int u = g.width - 1; u >= 0; --u) {
      if (range(v, u) < 0.85f * g.floor_range_m(v, u)) {
        pv = v;
        pu = u;
        break;
      }
    }
  }
  ASSERT_GE(pv, 0);
  range(pv, pu) *= 0.9f;  // 10 % nearer than the ramp: beyond the 7 % window
  cv::Mat_<float> sd(range.size(), kNaN);
  sd(pv, pu) = 0.015f;  // 6 sd = 9 cm, more than 10 % of its range to the ramp
  const cv::Mat_<float> dl(range.size(), 0.1f);
  const FloorReference reference{&g, &g.floor_range_m, {&sd}};
  FloorOptions floor;
  floor.noise_sigmas = 6.0;
  RansacScratch scratch;
  cv::Mat_<uint8_t> classes;
  const FloorOutcome noisy = ClassifyFloor(FloorMethod::kSlope, range, dl, reference, floor, {}, {},
                                           {}, 0, &scratch, &classes);
  ASSERT_TRUE(noisy.incline.accepted);
  EXPECT_EQ(classes(pv, pu), kFloor);
  floor.noise_sigmas = 0.0;
  const FloorOutcome plain = ClassifyFloor(FloorMethod::kSlope, range, dl, reference, floor, {}, {},
                                           {}, 0, &scratch, &classes);
  ASSERT_TRUE(plain.incline.accepted);
  EXPECT_EQ(classes(pv, pu), kObstacle);
}

TEST(SlopeFloorTest, AnInclineThatDoesNotRiseFromTheFloorIsNotFloor) {
  // A plate tilted by 8 deg, 12 cm up at its near edge 25 cm ahead and falling away from the
  // robot: drivable in tilt, but nothing leads onto it from the floor (a tilted table top).
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const auto plate = [](double x, double) {
    return (x >= 0.5 && x <= 1.2) ? 0.12 - (x - 0.5) * std::tan(8 * kDeg) : 0.0;
  };
  const cv::Mat_<float> range = RenderRange(g, plate);
  const Classified c = ClassifySlope(g, range);
  EXPECT_FALSE(c.incline.accepted);
  const auto [pixels, obstacles] =
      ObstaclesWhere(g, range, c, [](const cv::Vec3f& p) { return p[2] > 0.04f; });
  ASSERT_GT(pixels, 300);
  EXPECT_EQ(obstacles, pixels);
}

TEST(SlopeFloorTest, LowObjectsWhoseTopsFitAnInclineAreNotARampWhenTheFloorShowsBetweenThem) {
  // Slats 3 cm deep every 12 cm, their tops on a 10 deg incline from 25 cm ahead: the tops fit
  // a drivable plane, but the camera sees the floor between them, beneath that plane.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const auto slats = [](double x, double y) {
    return (x >= 0.5 && std::fmod(x - 0.5, 0.12) < 0.03) ? Ramp10(x, y) : 0.0;
  };
  const cv::Mat_<float> range = RenderRange(g, slats);
  const Classified c = ClassifySlope(g, range);
  EXPECT_GT(c.incline.contradictions, 0);
  EXPECT_FALSE(c.incline.accepted);
  const auto [pixels, obstacles] =
      ObstaclesWhere(g, range, c, [](const cv::Vec3f& p) { return p[2] > 0.05f; });
  ASSERT_GT(pixels, 50);
  EXPECT_EQ(obstacles, pixels);
}

TEST(SlopeFloorTest, AnInclineNarrowerThanARampIsNotFloor) {
  // A 12 cm wide strip rising at 10 deg between two black blocks that return no light (no
  // floor seen beside it, as the cup's face, which mixed pixels smear into a slope, hides the
  // floor behind it): enough pixels for min_support and nothing seen beneath it, but too
  // narrow to drive onto.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const auto on_strip = [](double y) { return std::abs(y - 0.14) < 0.06; };
  const auto blocks = [&](double x, double y) {
    return on_strip(y) ? Ramp10(x, y) : (x < 0.3 ? 0.0 : 0.3);
  };
  cv::Mat_<float> range = RenderRange(g, blocks);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const cv::Vec3f p = g.ray(v, u) * range(v, u);
      const double x = g.origin_m.x() + p[0], y = g.origin_m.y() + p[1];
      if (x >= 0.3 - 1e-3 && !on_strip(y)) range(v, u) = kNaN;
    }
  }
  SlopeFloorOptions any_width;
  any_width.min_width_m = 0.0;
  const Classified fooled = ClassifySlope(g, range, any_width);
  ASSERT_TRUE(fooled.incline.accepted);
  EXPECT_NEAR(fooled.incline.width_m, 0.12, 0.02);
  const Classified c = ClassifySlope(g, range);
  EXPECT_FALSE(c.incline.accepted);
  const auto [pixels, obstacles] =
      ObstaclesWhere(g, range, c, [](const cv::Vec3f& p) { return p[0] > 0.6f && p[2] > 0.03f; });
  ASSERT_GT(pixels, 50);
  EXPECT_EQ(obstacles, pixels);
}

// The ramp with its foot 51 cm ahead of the robot front: only its far part rises out of the
// 7 % window, 132 pixels, between min_support (3 %: 92) and support_to_carry (5 %: 154).
double FarRamp(double x, double) { return x < 0.76 ? 0.0 : (x - 0.76) * std::tan(10 * kDeg); }

TEST(SlopeFloorTest, AFarRampSeenOnlyWhereItRisesOutOfTheWindowIsFloorWhenBare) {
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range = RenderRange(g, FarRamp);
  const Classified c = ClassifySlope(g, range);
  EXPECT_GT(c.incline.inliers, 92);
  EXPECT_LT(c.incline.inliers, 154);
  EXPECT_EQ(c.incline.above, 0);
  EXPECT_TRUE(c.incline.accepted);
  EXPECT_EQ(Count(c, kObstacle), 0);
  SlopeFloorOptions five_percent;
  five_percent.min_support = 0.05;
  EXPECT_FALSE(ClassifySlope(g, range, five_percent).incline.accepted);
}

TEST(SlopeFloorTest, ASmallPlaneWithAnObjectStandingAboveItIsNotFloor) {
  // The far ramp with an object standing in front of it: a 6 x 6 pixel blob reading 30 % short
  // of the floor (12 cm up, too high for an incline to reach). The ramp's plane, of under 5 %
  // support, has those 36 pixels above it, more than a tenth of its inliers, as the foot of an
  // object (its lowest pixels smeared into the floor by mixed pixels and the 5 x 5 mean) has the
  // object above it. A plane that small must be bare; with support_to_carry at min_support it
  // is accepted.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  cv::Mat_<float> range = RenderRange(g, FarRamp);
  int blob = 0;
  for (int v = 20; v < 26; ++v) {
    for (int u = 20; u < 26; ++u) {
      range(v, u) = 0.7f * g.floor_range_m(v, u);
      ++blob;
    }
  }
  const Classified c = ClassifySlope(g, range);
  EXPECT_EQ(c.incline.above, blob);
  EXPECT_GT(c.incline.inliers, 92);
  EXPECT_LT(c.incline.inliers, 154);
  EXPECT_FALSE(c.incline.accepted);
  EXPECT_GT(Count(c, kObstacle), blob + 100);
  SlopeFloorOptions carry_any;
  carry_any.support_to_carry = 0.03;
  const Classified carried = ClassifySlope(g, range, carry_any);
  EXPECT_TRUE(carried.incline.accepted);
  EXPECT_EQ(Count(carried, kObstacle), blob);
}

TEST(SlopeFloorTest, TheFloorBeforeARampFillingTheViewIsNotADrop) {
  // The ramp with its foot 15 cm ahead of the robot front, in a frame that reads 2.5 cm long
  // (the camera's jitter). Most of the window's floor-like pixels are the ramp's lower part,
  // reading short of the floor: their median puts the frame's offset 2 cm short of the jitter,
  // and the floor between the robot and the ramp's foot then reads beyond the shifted window,
  // a drop (a row of phantom obstacles in front of the ramp). Estimated again without the
  // accepted incline's pixels the offset is near the jitter, and no pixel is a drop.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  cv::Mat_<float> range = RenderRange(
      g, [](double x, double) { return x < 0.40 ? 0.0 : (x - 0.40) * std::tan(10 * kDeg); });
  range += 0.025f;
  const cv::Mat_<float> dl(range.size(), 0.1f);
  FloorOptions floor;
  floor.threshold = 0.05;
  floor.frame_offset_max_m = 0.03;
  const float biased = FrameFloorOffset(range, dl, g.floor_range_m, floor, {});
  EXPECT_LT(biased, 0.005f);

  const FloorReference reference{&g, &g.floor_range_m, {}};
  const SlopeFloorOptions slope;
  // The incline test on the first estimate alone: the floor before the ramp is a drop.
  {
    cv::Mat_<uint8_t> classes;
    auto count = ClassifyFloorSimple(range, dl, g.floor_range_m, floor, {}, &classes);
    RansacScratch scratch;
    const InclineFit fit = AcceptDrivableInclines(range, dl, g, g.floor_range_m, slope, floor, {},
                                                  0.4, 0, &scratch, &classes, &count, biased);
    EXPECT_TRUE(fit.accepted);
    EXPECT_GT(count[kNegative], 20);
  }
  cv::Mat_<uint8_t> classes;
  RansacScratch scratch;
  const FloorOutcome out = ClassifyFloor(FloorMethod::kSlope, range, dl, reference, floor, {},
                                         slope, {}, 0, &scratch, &classes);
  EXPECT_TRUE(out.incline.accepted);
  EXPECT_TRUE(out.offset_reestimated);
  EXPECT_NEAR(out.frame_offset_m, 0.025, 0.01);
  EXPECT_EQ(out.class_count[kNegative], 0);
  EXPECT_EQ(out.class_count[kObstacle], 0);
}

TEST(SlopeFloorTest, WithoutAnInclineTheResultIsTheCalibratedWindowTest) {
  // A 15 cm cube on the flat floor: no incline, so not one pixel differs from set A's test.
  const PixelGeometry g = test::DefaultLeftCameraGeometry();
  const cv::Mat_<float> range = RenderRange(g, [](double x, double y) {
    return (x >= 0.5 && x <= 0.65 && std::abs(y) < 0.075) ? 0.15 : 0.0;
  });
  cv::Mat_<uint8_t> window;
  ClassifyFloorSimple(range, cv::Mat_<float>(range.size(), 0.1f), g.floor_range_m, {}, {}, &window);
  ASSERT_GT(cv::countNonZero(window == kObstacle), 50);
  const Classified c = ClassifySlope(g, range);
  EXPECT_EQ(cv::countNonZero(c.classes != window), 0);
}

TEST(SlopeFloorTest, ValidatesItsOptionsByName) {
  SlopeFloorOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.max_incline_deg = 60;
  EXPECT_NE(o.Validate().find("floor.slope.max_incline_deg"), std::string::npos);
  o = {};
  o.height_tolerance_m = -1;
  EXPECT_NE(o.Validate().find("floor.slope.height_tolerance_m"), std::string::npos);
  o = {};
  o.inlier_distance_m = 0;
  EXPECT_NE(o.Validate().find("floor.slope.inlier_distance_m"), std::string::npos);
  o = {};
  o.min_support = 0;
  EXPECT_NE(o.Validate().find("floor.slope.min_support"), std::string::npos);
  o = {};
  o.min_width_m = -0.1;
  EXPECT_NE(o.Validate().find("floor.slope.min_width_m"), std::string::npos);
  o = {};
  o.support_to_carry = 0;
  EXPECT_NE(o.Validate().find("floor.slope.support_to_carry"), std::string::npos);
  o = {};
  o.max_above_share = -1;
  EXPECT_NE(o.Validate().find("floor.slope.max_above_share"), std::string::npos);
  o = {};
  o.iterations = 0;
  EXPECT_NE(o.Validate().find("floor.slope.iterations"), std::string::npos);
  o = {};
  o.max_points = 2;
  EXPECT_NE(o.Validate().find("floor.slope.max_points"), std::string::npos);
}

TEST(SlopeFloorTest, NeedsAFloorModel) {
  EXPECT_TRUE(NeedsFloorModel(FloorMethod::kSlope));
  EXPECT_TRUE(NeedsFloorModel(FloorMethod::kCalibrated));
  EXPECT_FALSE(NeedsFloorModel(FloorMethod::kSimple));
  EXPECT_FALSE(NeedsFloorModel(FloorMethod::kRansac));
}

}  // namespace
}  // namespace tofguard::nodes
