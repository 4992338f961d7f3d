#include "nodes/ransac_floor.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot_model.h"
#include "nodes/ransac_iterations.h"
#include "nodes/smoothing.h"
#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

using Reason = RansacFloorFit::Reason;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNever = std::numeric_limits<double>::infinity();
constexpr double kDlThreshold_m = 0.25;  // set C
constexpr float kReliable_m = 0.1f;      // dL below it
constexpr float kUncertain_m = 0.3f;     // dL above it

constexpr uint8_t kNoReturn = static_cast<uint8_t>(PixelClass::kNoReturn);
constexpr uint8_t kUnreliable = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);

// The default robot's left camera (config/robots/default.yaml): portrait, mirrored, 45 deg down,
// yaw 5 deg, 0.40 m up. It sees the floor from about x = 0.37 m to 1.05 m.
PixelGeometry DefaultGeometry(int width = 64, int height = 48) {
  return test::DefaultLeftCameraGeometry(width, height);
}

// ---- A tiny analytic world: a ground plane (the floor, a table top or a slope) that may end
// in a drop at x = edge_x_m, and axis-aligned boxes standing on it.

struct Block {
  Eigen::Vector3d lo, hi;
};

struct World {
  Eigen::Vector3d ground_normal = Eigen::Vector3d::UnitZ();  // n . p + ground_offset = 0
  double ground_offset = 0.0;
  double edge_x_m = kNever;  // beyond it the ground lies drop_m lower
  double drop_m = 0.0;
  std::vector<Block> blocks;
};

enum class Truth : uint8_t { kFloor, kObstacle, kDrop, kNothing };

// Entry range of the ray into an axis-aligned box (slab method), +inf if it misses.
double CastBlock(const Block& b, const Eigen::Vector3d& o, const Eigen::Vector3d& r) {
  double t_in = 0.0;
  double t_out = kNever;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(r[k]) < 1e-12) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return kNever;
      continue;
    }
    double t0 = (b.lo[k] - o[k]) / r[k];
    double t1 = (b.hi[k] - o[k]) / r[k];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out ? t_in : kNever;
}

double Cast(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& r, Truth* truth) {
  double t = kNever;
  *truth = Truth::kNothing;
  const double nr = w.ground_normal.dot(r);
  if (nr < 0.0) {
    t = -(w.ground_normal.dot(o) + w.ground_offset) / nr;
    *truth = Truth::kFloor;
    if ((o + t * r).x() > w.edge_x_m) {  // past the edge: the lower level
      t = -(w.ground_normal.dot(o) + w.ground_offset + w.drop_m) / nr;
      *truth = Truth::kDrop;
    }
  }
  for (const Block& b : w.blocks) {
    const double tb = CastBlock(b, o, r);
    if (tb < t) {
      t = tb;
      *truth = Truth::kObstacle;
    }
  }
  return t;
}

// A 15 cm cube 25 cm in front of the robot (front at x = 0.25 m), in the camera's view.
Block CubeAhead() { return {{0.50, 0.05, 0.0}, {0.65, 0.20, 0.15}}; }

// One frame as the engine hands it to the floor step: 1 cm Gaussian range noise, 2 % of the
// pixels without a reading, 3 % unreliable ones (dL above the threshold, 3 cm noise: the
// simulator's 0.1 dL), then the default 5 x 5 mean filter over the valid pixels (SPEC §3 step 2).
struct Frame {
  cv::Mat_<float> distance_m, dl_m;
  cv::Mat_<uint8_t> truth;  // Truth per pixel
};

Frame MakeFrame(const World& w, const PixelGeometry& g, uint64_t seed, bool smooth = true) {
  Frame f;
  f.distance_m.create(g.height, g.width);
  f.dl_m.create(g.height, g.width);
  f.truth.create(g.height, g.width);
  cv::RNG rng(seed);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const cv::Vec3f& ray = g.ray(v, u);
      Truth truth;
      const double t = Cast(w, g.origin_m, Eigen::Vector3d(ray[0], ray[1], ray[2]), &truth);
      const bool unreliable = rng.uniform(0.0, 1.0) < 0.03;
      const bool invalid = rng.uniform(0.0, 1.0) < 0.02;
      f.dl_m(v, u) = unreliable ? kUncertain_m : kReliable_m;
      const double noise = rng.gaussian(unreliable ? 0.03 : 0.01);
      f.distance_m(v, u) = invalid ? kNaN : static_cast<float>(t + noise);  // +inf: no return
      f.truth(v, u) = static_cast<uint8_t>(truth);
    }
  }
  if (smooth) {
    SmoothingScratch scratch;
    SmoothDistance(f.distance_m, f.dl_m, kDlThreshold_m, SmoothingOptions{}, &scratch,
                   &f.distance_m);
  }
  return f;
}

RansacFloorFit Fit(const Frame& f, const PixelGeometry& g, const RansacFloorOptions& options = {},
                   uint64_t stream = 0) {
  RansacScratch scratch;
  return FitFloorPlane(f.distance_m, f.dl_m, g, options, kDlThreshold_m, stream, &scratch);
}

std::array<int, kPixelClassCount> Classify(const Frame& f, const PixelGeometry& g,
                                           const FloorPlane& plane, cv::Mat_<uint8_t>* classes,
                                           const RansacFloorOptions& options = {}) {
  return ClassifyFloorPlane(f.distance_m, f.dl_m, g, plane, FloorOptions{}, options,
                            UncertaintyOptions{kDlThreshold_m}, classes);
}

// Plain RANSAC as in the thesis (set C): 50 hypotheses from random samples, scored by inlier
// count, no refit. e = 0.7 makes eq. 3.5 ask for 169, capped at 50.
RansacFloorOptions PlainRansac() {
  RansacFloorOptions o;
  o.msac = false;
  o.mount_prior = false;
  o.refit = false;
  o.early_stop = false;
  o.outlier_ratio = 0.7;
  return o;
}

// The 5 x 5 mean filter mixes the readings of neighbouring pixels, so a pixel within 2 pixels
// of another surface reads in between: such a floor pixel next to an obstacle reads short and
// is an obstacle, whatever the plane ("grown", as the thesis's cube in set B).
constexpr int kMixRadius = 2;

bool NearAnotherSurface(const Frame& f, int v, int u) {
  for (int dv = -kMixRadius; dv <= kMixRadius; ++dv) {
    for (int du = -kMixRadius; du <= kMixRadius; ++du) {
      const int vv = v + dv;
      const int uu = u + du;
      if (vv < 0 || uu < 0 || vv >= f.truth.rows || uu >= f.truth.cols) continue;
      if (f.truth(vv, uu) != f.truth(v, u)) return true;
    }
  }
  return false;
}

// Share of the valid, reliable pixels of one truth that came out as class c; with interior,
// only those at least kMixRadius + 1 pixels from another surface.
double Share(const Frame& f, const cv::Mat_<uint8_t>& classes, Truth truth, uint8_t c,
             bool interior = false) {
  int of = 0;
  int hits = 0;
  for (int v = 0; v < f.truth.rows; ++v) {
    for (int u = 0; u < f.truth.cols; ++u) {
      if (f.truth(v, u) != static_cast<uint8_t>(truth)) continue;
      if (std::isnan(f.distance_m(v, u)) || !(f.dl_m(v, u) <= kDlThreshold_m)) continue;
      if (interior && NearAnotherSurface(f, v, u)) continue;
      ++of;
      hits += classes(v, u) == c;
    }
  }
  return of > 0 ? static_cast<double>(hits) / of : std::numeric_limits<double>::quiet_NaN();
}

// ---- Fit ----

TEST(RansacFloorTest, FlatFloorIsAcceptedLevelAtZeroHeight) {
  const PixelGeometry g = DefaultGeometry();
  const RansacFloorFit fit = Fit(MakeFrame(World{}, g, 1), g);
  ASSERT_TRUE(fit.accepted) << ReasonName(fit.reason);
  EXPECT_EQ(fit.reason, Reason::kAccepted);
  EXPECT_LT(fit.tilt_rad, 0.5 * kDeg);
  EXPECT_NEAR(fit.height_m, 0.0, 0.003);
  EXPECT_GT(fit.plane.normal.z(), 0.99996f);  // up, within 0.5 deg
  EXPECT_NEAR(fit.plane.offset, 0.0, 0.003);
  EXPECT_GT(fit.inliers, 0.95 * fit.points);
  EXPECT_GT(fit.points, 0.9 * 64 * 48);  // all pixels but the invalid and unreliable ones
}

TEST(RansacFloorTest, FlatFloorHasNearlyNoObstaclePixels) {
  const PixelGeometry g = DefaultGeometry();
  const Frame f = MakeFrame(World{}, g, 1);
  const RansacFloorFit fit = Fit(f, g);
  ASSERT_TRUE(fit.accepted);
  cv::Mat_<uint8_t> classes;
  const auto count = Classify(f, g, fit.plane, &classes);
  // The smoothed floor noise (about 2 mm) is well inside the 1 cm band: no pixel of 3072
  // should be an obstacle or a drop; allow 0.3 % (9 pixels) for noise tails.
  EXPECT_LE(count[kObstacle], 9);
  EXPECT_EQ(count[kNegative], 0);
  EXPECT_GT(Share(f, classes, Truth::kFloor, kFloor), 0.997);
}

TEST(RansacFloorTest, UnsmoothedNoiseAtTheOneCentimetreBandMakesFalseObstacles) {
  // Why set C needs the smoothing step: raw 1 cm range noise puts up to 0.9 cm of noise on the
  // height above the floor (more on the far, flat rays), so the 1 cm band of the thesis calls
  // several percent of the floor an obstacle; never a drop, the drop test being relative.
  const PixelGeometry g = DefaultGeometry();
  const Frame f = MakeFrame(World{}, g, 1, /*smooth=*/false);
  const RansacFloorFit fit = Fit(f, g);
  ASSERT_TRUE(fit.accepted);
  cv::Mat_<uint8_t> classes;
  const auto count = Classify(f, g, fit.plane, &classes);
  EXPECT_GT(count[kObstacle], 0.02 * 64 * 48);
  EXPECT_LT(count[kObstacle], 0.15 * 64 * 48);
  EXPECT_EQ(count[kNegative], 0);
}

TEST(RansacFloorTest, FloorAFewCentimetresOffTheMountHeightIsFollowed) {
  // The mount is measured by hand (thesis Table 4.9): the floor really lies 2 cm higher than the
  // mount says. The prior is off by 2 cm, the samples and the refit find the real floor.
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.ground_offset = -0.02;  // z = 0.02
  const Frame f = MakeFrame(w, g, 11);
  const RansacFloorFit fit = Fit(f, g);
  ASSERT_TRUE(fit.accepted) << ReasonName(fit.reason) << " it " << fit.iterations << " in "
                            << fit.inliers << " of " << fit.points << " h " << fit.height_m
                            << " tilt " << fit.tilt_rad;
  EXPECT_NEAR(fit.height_m, 0.02, 0.003);
  cv::Mat_<uint8_t> classes;
  const auto count = Classify(f, g, fit.plane, &classes);
  EXPECT_LE(count[kObstacle], 9);
  EXPECT_EQ(count[kNegative], 0);
}

TEST(RansacFloorTest, CubeAheadOfTheRobotIsObstacle) {
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.blocks.push_back(CubeAhead());
  const Frame f = MakeFrame(w, g, 2);
  const RansacFloorFit fit = Fit(f, g);
  ASSERT_TRUE(fit.accepted) << ReasonName(fit.reason);
  EXPECT_NEAR(fit.height_m, 0.0, 0.005);
  cv::Mat_<uint8_t> classes;
  Classify(f, g, fit.plane, &classes);
  // Its top and its front face down to the lowest centimetre, which lies in the band.
  EXPECT_GT(Share(f, classes, Truth::kObstacle, kObstacle), 0.95);
  // Floor pixels next to the cube read short after the mean filter and are obstacles (the cube
  // grows by 2 pixels); away from it the floor is floor.
  EXPECT_GT(Share(f, classes, Truth::kFloor, kFloor, /*interior=*/true), 0.99);
}

TEST(RansacFloorTest, PixelsPastADropEdgeAreNegative) {
  // The floor ends 20 cm in front of the robot; below lies a level 0.2 m lower that fills most
  // of the view. The mount prior keeps the robot's floor as the plane, and the lower level
  // reads beyond it: a drop (the thesis's RANSAC made no virtual obstacles for drops).
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.edge_x_m = 0.45;
  w.drop_m = 0.2;
  const Frame f = MakeFrame(w, g, 3);
  const RansacFloorFit fit = Fit(f, g);
  ASSERT_TRUE(fit.accepted) << ReasonName(fit.reason);
  EXPECT_NEAR(fit.height_m, 0.0, 0.01);
  cv::Mat_<uint8_t> classes;
  Classify(f, g, fit.plane, &classes);
  EXPECT_GT(Share(f, classes, Truth::kDrop, kNegative), 0.97);
  EXPECT_GT(Share(f, classes, Truth::kFloor, kFloor, /*interior=*/true), 0.99);
}

TEST(RansacFloorTest, PlainRansacTakesTheLowerLevelPastADropAndIsRefused) {
  // Without the prior the dominant plane is the lower level: refused, never taken for floor.
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.edge_x_m = 0.45;
  w.drop_m = 0.2;
  const RansacFloorFit fit = Fit(MakeFrame(w, g, 3), g, PlainRansac());
  EXPECT_FALSE(fit.accepted);
  EXPECT_EQ(fit.reason, Reason::kWrongHeight);
  EXPECT_NEAR(fit.height_m, -0.2, 0.02);
}

TEST(RansacFloorTest, TableTopFillingTheViewIsRefusedForItsHeight) {
  // The thesis's fatal case: a flat surface 15 cm up fills the view.
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.ground_offset = -0.15;  // z = 0.15
  for (const RansacFloorOptions& options : {RansacFloorOptions{}, PlainRansac()}) {
    const RansacFloorFit fit = Fit(MakeFrame(w, g, 4), g, options);
    EXPECT_FALSE(fit.accepted);
    EXPECT_EQ(fit.reason, Reason::kWrongHeight) << ReasonName(fit.reason);
    EXPECT_NEAR(fit.height_m, 0.15, 0.01);  // the dominant plane, reported for diagnostics
  }
}

TEST(RansacFloorTest, TiltedPlaneIsRefusedForItsTilt) {
  // A slope rising 20 deg ahead from the floor point below the camera: right height, wrong tilt.
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.ground_normal = Eigen::Vector3d(-std::sin(20.0 * kDeg), 0.0, std::cos(20.0 * kDeg));
  w.ground_offset = -w.ground_normal.dot(Eigen::Vector3d(g.origin_m.x(), g.origin_m.y(), 0.0));
  for (const RansacFloorOptions& options : {RansacFloorOptions{}, PlainRansac()}) {
    const RansacFloorFit fit = Fit(MakeFrame(w, g, 5), g, options);
    EXPECT_FALSE(fit.accepted);
    EXPECT_EQ(fit.reason, Reason::kTilted) << ReasonName(fit.reason);
    EXPECT_NEAR(fit.tilt_rad, 20.0 * kDeg, 1.0 * kDeg);
  }
}

TEST(RansacFloorTest, FrameWithoutReadingsHasTooFewPoints) {
  const PixelGeometry g = DefaultGeometry();
  Frame f = MakeFrame(World{}, g, 6);
  f.distance_m.setTo(kNaN);
  const RansacFloorFit fit = Fit(f, g);
  EXPECT_FALSE(fit.accepted);
  EXPECT_EQ(fit.reason, Reason::kTooFewPoints);
  EXPECT_EQ(fit.points, 0);
  EXPECT_EQ(fit.iterations, 0);
}

TEST(RansacFloorTest, UnreliablePixelsAreNotCandidates) {
  const PixelGeometry g = DefaultGeometry();
  Frame f = MakeFrame(World{}, g, 6);
  f.dl_m.setTo(kUncertain_m);
  f.dl_m(0, 0) = kNaN;
  EXPECT_EQ(Fit(f, g).points, 0);
}

TEST(RansacFloorTest, SameStreamGivesTheSameFit) {
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.blocks.push_back(CubeAhead());
  const Frame f = MakeFrame(w, g, 7);
  RansacFloorOptions options;
  options.mount_prior = false;  // so that every hypothesis comes from the sampler
  const RansacFloorFit a = Fit(f, g, options, 42);
  const RansacFloorFit b = Fit(f, g, options, 42);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.offset, b.plane.offset);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inliers, b.inliers);
}

TEST(RansacFloorTest, DifferentStreamsMayDifferButBothAccept) {
  const PixelGeometry g = DefaultGeometry();
  World w;
  w.blocks.push_back(CubeAhead());
  const Frame f = MakeFrame(w, g, 7);
  RansacFloorOptions options;
  options.mount_prior = false;
  options.refit = false;  // the raw hypotheses, which depend on the samples
  const RansacFloorFit a = Fit(f, g, options, 1 * 16 + 0);
  const RansacFloorFit b = Fit(f, g, options, 1 * 16 + 1);
  EXPECT_TRUE(a.accepted);
  EXPECT_TRUE(b.accepted);
  EXPECT_NE(a.plane.offset, b.plane.offset);
}

TEST(RansacFloorTest, IterationsFollowEq3_5CappedByMaxIterations) {
  const PixelGeometry g = DefaultGeometry();
  const Frame f = MakeFrame(World{}, g, 8);
  RansacFloorOptions options = PlainRansac();
  const double e[] = {0.1, 0.3, 0.5, 0.7};
  const int table_3_1[] = {4, 11, 35, 169};  // p = 0.99, s = 3
  for (int i = 0; i < 4; ++i) {
    options.outlier_ratio = e[i];
    EXPECT_EQ(Fit(f, g, options).iterations, std::min(table_3_1[i], 50)) << "e = " << e[i];
  }
  options.max_iterations = 10;
  options.outlier_ratio = 0.5;
  EXPECT_EQ(Fit(f, g, options).iterations, 10);
}

TEST(RansacFloorTest, EarlyStopEndsWhenEq3_5IsSatisfiedAtTheFoundInlierRatio) {
  // On a flat floor the mount prior has about 98 % inliers: eq. 3.5 at e = 0.02 asks for 2
  // hypotheses instead of 35.
  const PixelGeometry g = DefaultGeometry();
  const RansacFloorFit fit = Fit(MakeFrame(World{}, g, 8), g);
  ASSERT_TRUE(fit.accepted);
  EXPECT_LE(fit.iterations, 3);
  EXPECT_GE(fit.iterations, 1);
  RansacFloorOptions no_stop;
  no_stop.early_stop = false;
  EXPECT_EQ(Fit(MakeFrame(World{}, g, 8), g, no_stop).iterations, 35);
}

TEST(RansacFloorTest, LargeImagesAreSampledOnAGridOfAtMostMaxPoints) {
  const PixelGeometry g = DefaultGeometry(640, 480);
  const RansacFloorFit fit = Fit(MakeFrame(World{}, g, 9), g);
  EXPECT_TRUE(fit.accepted);
  EXPECT_LE(fit.points, 3072);
  EXPECT_GT(fit.points, 0.9 * 64 * 48);  // every 10th row and column, less the invalid ones
}

TEST(RansacFloorTest, ScratchBuffersAreReusedFromFrameToFrame) {
  // The engine counts heap allocations per cycle: after the first frame a fit must not allocate.
  const PixelGeometry g = DefaultGeometry();
  const Frame f = MakeFrame(World{}, g, 10);
  RansacScratch scratch;
  FitFloorPlane(f.distance_m, f.dl_m, g, {}, kDlThreshold_m, 0, &scratch);
  const float* buffer = scratch.x.data();
  const size_t capacity = scratch.x.capacity();
  for (uint64_t stream = 1; stream < 5; ++stream) {
    FitFloorPlane(f.distance_m, f.dl_m, g, {}, kDlThreshold_m, stream, &scratch);
  }
  EXPECT_EQ(scratch.x.data(), buffer);
  EXPECT_EQ(scratch.x.capacity(), capacity);
}

// ---- Accuracy: tuned against plain RANSAC ----

// A cluttered view: the 15 cm cube, a tall box farther left, a low flat box (a book) and a
// wall segment at the far right; about 40 % of the pixels see no floor.
World ClutteredWorld() {
  World w;
  w.blocks.push_back(CubeAhead());
  w.blocks.push_back({{0.75, 0.12, 0.0}, {0.95, 0.40, 0.30}});
  w.blocks.push_back({{0.40, -0.05, 0.0}, {0.55, 0.04, 0.04}});
  w.blocks.push_back({{0.85, -0.30, 0.0}, {1.20, 0.02, 0.50}});
  return w;
}

// Floor-inlier accuracy against the truth, as means over frames.
struct Accuracy {
  double floor_as_floor = 0.0;     // share of truly-floor pixels classified floor
  double obstacle_as_floor = 0.0;  // share of obstacle pixels classified floor
  double agreement = 0.0;          // share of pixels whose floor / not floor matches the truth
  double interior_floor_as_floor = 0.0;  // the same away from other surfaces (kMixRadius)
  double interior_obstacle_as_floor = 0.0;
  int accepted = 0;
};

// Share of the valid, reliable pixels whose "is floor" matches the truth.
double Agreement(const Frame& f, const cv::Mat_<uint8_t>& classes) {
  int of = 0;
  int hits = 0;
  for (int v = 0; v < f.truth.rows; ++v) {
    for (int u = 0; u < f.truth.cols; ++u) {
      if (std::isnan(f.distance_m(v, u)) || !(f.dl_m(v, u) <= kDlThreshold_m)) continue;
      ++of;
      hits += (f.truth(v, u) == static_cast<uint8_t>(Truth::kFloor)) == (classes(v, u) == kFloor);
    }
  }
  return static_cast<double>(hits) / of;
}

// 20 noisy frames, each fitted with its own stream; a refused fit counts as no floor at all.
Accuracy MeasureAccuracy(const RansacFloorOptions& options, bool smooth) {
  const PixelGeometry g = DefaultGeometry();
  const World w = ClutteredWorld();
  Accuracy a;
  constexpr int kFrames = 20;
  for (int i = 0; i < kFrames; ++i) {
    const Frame f = MakeFrame(w, g, 100 + i, smooth);
    const RansacFloorFit fit = Fit(f, g, options, i * 16);
    if (!fit.accepted) continue;
    ++a.accepted;
    cv::Mat_<uint8_t> classes;
    Classify(f, g, fit.plane, &classes, options);
    a.floor_as_floor += Share(f, classes, Truth::kFloor, kFloor) / kFrames;
    a.obstacle_as_floor += Share(f, classes, Truth::kObstacle, kFloor) / kFrames;
    a.agreement += Agreement(f, classes) / kFrames;
    a.interior_floor_as_floor += Share(f, classes, Truth::kFloor, kFloor, true) / kFrames;
    a.interior_obstacle_as_floor += Share(f, classes, Truth::kObstacle, kFloor, true) / kFrames;
  }
  return a;
}

void Print(const char* name, const Accuracy& a) {
  std::printf(
      "%s: floor as floor %.4f (interior %.4f), obstacle as floor %.4f (interior %.4f), "
      "agreement %.4f, accepted %d of 20\n",
      name, a.floor_as_floor, a.interior_floor_as_floor, a.obstacle_as_floor,
      a.interior_obstacle_as_floor, a.agreement, a.accepted);
}

TEST(RansacFloorTest, TunedFitIsAtLeastAsAccurateAsPlainRansacOnAClutteredView) {
  const Accuracy tuned = MeasureAccuracy(RansacFloorOptions{}, true);
  const Accuracy plain = MeasureAccuracy(PlainRansac(), true);
  Print("tuned", tuned);
  Print("plain", plain);
  Print("tuned raw", MeasureAccuracy(RansacFloorOptions{}, false));
  Print("plain raw", MeasureAccuracy(PlainRansac(), false));
  EXPECT_EQ(tuned.accepted, 20);
  EXPECT_GE(tuned.interior_floor_as_floor, plain.interior_floor_as_floor);
  EXPECT_LE(tuned.interior_obstacle_as_floor, plain.interior_obstacle_as_floor);
  EXPECT_LE(tuned.obstacle_as_floor, plain.obstacle_as_floor);
  EXPECT_GE(tuned.agreement, plain.agreement);
}

// ---- Classification, on literal pixels ----

// One pixel per ray of a 1 x n geometry from (0, 0, 0.4), the plane z = 0.
PixelGeometry Rays(std::initializer_list<Eigen::Vector3f> rays) {
  PixelGeometry g;
  g.width = static_cast<int>(rays.size());
  g.height = 1;
  g.origin_m = Eigen::Vector3d(0.0, 0.0, 0.4);
  g.ray.create(1, g.width);
  g.floor_range_m.create(1, g.width);
  int u = 0;
  for (const Eigen::Vector3f& r : rays) {
    const Eigen::Vector3f n = r.normalized();
    g.ray(0, u) = cv::Vec3f(n.x(), n.y(), n.z());
    g.floor_range_m(0, u) = n.z() < 0.0f ? 0.4f / -n.z() : kInf;
    ++u;
  }
  return g;
}

std::vector<uint8_t> ClassifyRow(const PixelGeometry& g, std::initializer_list<float> d_m,
                                 std::initializer_list<float> dl_m,
                                 std::array<int, kPixelClassCount>* count = nullptr) {
  const cv::Mat_<float> distance(1, static_cast<int>(d_m.size()), const_cast<float*>(d_m.begin()));
  const cv::Mat_<float> dl(1, static_cast<int>(dl_m.size()), const_cast<float*>(dl_m.begin()));
  cv::Mat_<uint8_t> classes;
  const auto counted =
      ClassifyFloorPlane(distance, dl, g, FloorPlane{}, FloorOptions{}, RansacFloorOptions{},
                         UncertaintyOptions{kDlThreshold_m}, &classes);
  if (count != nullptr) *count = counted;
  return std::vector<uint8_t>(classes.begin(), classes.end());
}

const Eigen::Vector3f kStraightDown(0.0f, 0.0f, -1.0f);  // meets z = 0 at 0.40 m

TEST(RansacFloorClassifyTest, NanDistanceIsNoReturn) {
  EXPECT_EQ(ClassifyRow(Rays({kStraightDown, kStraightDown}), {kNaN, kNaN}, {0.1f, kInf}),
            (std::vector<uint8_t>{kNoReturn, kNoReturn}));
}

TEST(RansacFloorClassifyTest, WithinTheBandIsFloorAboveItObstacle) {
  // Heights above the plane 0.9 cm, -0.9 cm, 2 cm and 15 cm.
  EXPECT_EQ(ClassifyRow(Rays({kStraightDown, kStraightDown, kStraightDown, kStraightDown}),
                        {0.391f, 0.409f, 0.38f, 0.25f}, {0.1f, 0.1f, 0.1f, 0.1f}),
            (std::vector<uint8_t>{kFloor, kFloor, kObstacle, kObstacle}));
}

TEST(RansacFloorClassifyTest, BelowTheBandButInsideTheDropWindowIsFloor) {
  // 2 cm beyond the plane on a 0.40 m ray is 5 %: floor noise or a dip, not a drop (7 %).
  EXPECT_EQ(ClassifyRow(Rays({kStraightDown}), {0.42f}, {0.1f}), (std::vector<uint8_t>{kFloor}));
}

TEST(RansacFloorClassifyTest, BeyondTheDropWindowIsNegativeEvenWhenUnreliable) {
  // Reliable: beyond 7 % (0.428 m); unreliable: beyond 20 % (0.48 m), else unreliable.
  EXPECT_EQ(ClassifyRow(Rays({kStraightDown, kStraightDown, kStraightDown, kStraightDown}),
                        {0.44f, 0.6f, 0.44f, kInf}, {0.1f, kUncertain_m, kUncertain_m, 0.1f}),
            (std::vector<uint8_t>{kNegative, kNegative, kUnreliable, kNegative}));
}

TEST(RansacFloorClassifyTest, UnreliableOnOrAboveThePlaneIsUnreliable) {
  EXPECT_EQ(ClassifyRow(Rays({kStraightDown, kStraightDown}), {0.4f, 0.2f}, {kUncertain_m, kNaN}),
            (std::vector<uint8_t>{kUnreliable, kUnreliable}));
}

TEST(RansacFloorClassifyTest, RayThatNeverMeetsThePlaneSeesAnObstacle) {
  const Eigen::Vector3f level(1.0f, 0.0f, 0.0f);
  const Eigen::Vector3f up(1.0f, 0.0f, 0.5f);
  EXPECT_EQ(
      ClassifyRow(Rays({level, up, up, level}), {3.0f, 3.0f, kInf, kInf}, {0.1f, 0.1f, 0.1f, 0.1f}),
      (std::vector<uint8_t>{kObstacle, kObstacle, kObstacle, kObstacle}));
}

TEST(RansacFloorClassifyTest, ObliqueRayUsesTheHeightAboveThePlane) {
  // 45 deg down: meets z = 0 at 0.566 m; 0.55 m is 1.2 cm up (obstacle), 0.56 m 0.4 cm (floor).
  const Eigen::Vector3f oblique(1.0f, 0.0f, -1.0f);
  EXPECT_EQ(ClassifyRow(Rays({oblique, oblique}), {0.55f, 0.56f}, {0.1f, 0.1f}),
            (std::vector<uint8_t>{kObstacle, kFloor}));
}

TEST(RansacFloorClassifyTest, CountsPixelsPerClass) {
  std::array<int, kPixelClassCount> count{};
  ClassifyRow(Rays({kStraightDown, kStraightDown, kStraightDown, kStraightDown, kStraightDown}),
              {kNaN, 0.4f, 0.4f, 0.2f, 0.6f}, {0.1f, kUncertain_m, 0.1f, 0.1f, 0.1f}, &count);
  EXPECT_EQ(count, (std::array<int, kPixelClassCount>{1, 1, 1, 1, 1}));
}

// ---- Options ----

TEST(RansacFloorOptionsTest, DefaultsAreValid) { EXPECT_EQ(RansacFloorOptions{}.Validate(), ""); }

TEST(RansacFloorOptionsTest, NonsenseIsRefusedNamingTheOption) {
  auto problem = [](auto change) {
    RansacFloorOptions o;
    change(o);
    return o.Validate();
  };
  EXPECT_NE(problem([](auto& o) { o.inlier_distance_m = -0.01; }).find("inlier_distance_m"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.inlier_distance_m = kNaN; }).find("inlier_distance_m"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.max_iterations = 0; }).find("max_iterations"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.success_probability = 1.0; }).find("success_probability"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.success_probability = 0.0; }).find("success_probability"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.outlier_ratio = 1.0; }).find("outlier_ratio"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.max_tilt_deg = 95.0; }).find("max_tilt_deg"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.height_tolerance_m = 0.0; }).find("height_tolerance_m"),
            std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.max_points = 2; }).find("max_points"), std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.min_inliers = 5000; }).find("min_inliers"), std::string::npos);
  EXPECT_NE(problem([](auto& o) { o.min_inlier_ratio = 1.5; }).find("min_inlier_ratio"),
            std::string::npos);
}

}  // namespace
}  // namespace tofguard::nodes
