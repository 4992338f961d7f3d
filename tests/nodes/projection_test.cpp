#include "nodes/projection.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr uint8_t kNoReturn = static_cast<uint8_t>(PixelClass::kNoReturn);
constexpr uint8_t kUnreliable = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);
const float kS = static_cast<float>(std::sqrt(0.5));  // cos 45 deg = sin 45 deg

// The thesis's SICK laser in REP-103 form: 361 beams from -90 deg (right) to +90 deg, 0.5 deg
// apart, at (0.18, 0) in the base frame. Beam 180 looks straight ahead.
BeamGeometry Sick() {
  BeamGeometry b;
  b.origin_x_m = 0.18;
  b.origin_y_m = 0.0;
  b.angle_min_rad = -90.0 * kDeg;
  b.angle_increment_rad = 0.5 * kDeg;
  b.beams = 361;
  b.range_max_m = 8.0;
  return b;
}

// A hand-made camera of one row: optical centre `origin` (base frame), per pixel a unit ray
// (base frame) and the range at which it meets the floor.
PixelGeometry Row(const Eigen::Vector3d& origin, std::initializer_list<cv::Vec3f> rays,
                  std::initializer_list<float> floor_range_m) {
  PixelGeometry g;
  g.width = static_cast<int>(rays.size());
  g.height = 1;
  g.origin_m = origin;
  g.ray.create(1, g.width);
  g.floor_range_m.create(1, g.width);
  int u = 0;
  for (const cv::Vec3f& r : rays) g.ray(0, u++) = r;
  u = 0;
  for (float d : floor_range_m) g.floor_range_m(0, u++) = d;
  return g;
}

cv::Mat_<float> Distances(std::initializer_list<float> d_m) {
  cv::Mat_<float> m(1, static_cast<int>(d_m.size()));
  int u = 0;
  for (float d : d_m) m(0, u++) = d;
  return m;
}

cv::Mat_<uint8_t> Classes(std::initializer_list<uint8_t> c) {
  cv::Mat_<uint8_t> m(1, static_cast<int>(c.size()));
  int u = 0;
  for (uint8_t x : c) m(0, u++) = x;
  return m;
}

// Indices and values of the beams that got a point.
std::vector<std::pair<int, float>> Hits(const std::vector<float>& beam_range_m) {
  std::vector<std::pair<int, float>> hits;
  for (size_t i = 0; i < beam_range_m.size(); ++i) {
    if (beam_range_m[i] < kInf) hits.emplace_back(static_cast<int>(i), beam_range_m[i]);
  }
  return hits;
}

TEST(BeamGeometryTest, FromLaserTakesTheMountAndTheScanLayout) {
  LaserConfig laser;
  laser.mount.x_m = 0.18;
  laser.mount.y_m = -0.02;
  laser.mount.z_m = 0.30;
  laser.mount.yaw_rad = 0.1;
  laser.first_angle_rad = -1.5;
  laser.angle_step_rad = 0.01;
  laser.beams = 301;
  laser.max_range_m = 5.5;
  const BeamGeometry b = BeamGeometry::FromLaser(laser);
  EXPECT_EQ(b.origin_x_m, 0.18);
  EXPECT_EQ(b.origin_y_m, -0.02);
  EXPECT_EQ(b.yaw_rad, 0.1);
  EXPECT_EQ(b.angle_min_rad, -1.5);
  EXPECT_EQ(b.angle_increment_rad, 0.01);
  EXPECT_EQ(b.beams, 301);
  EXPECT_EQ(b.range_max_m, 5.5);
}

TEST(BeamGeometryTest, DefaultLaserIsValid) {
  EXPECT_EQ(BeamGeometry::FromLaser(LaserConfig{}).Validate(), "");
}

TEST(BeamGeometryTest, UnusableLayoutsAreNamedInTheError) {
  BeamGeometry b = Sick();
  b.beams = 0;
  EXPECT_EQ(b.Validate(), "laser.beams must be at least 1, got 0");
  b = Sick();
  b.angle_increment_rad = -0.5 * kDeg;
  EXPECT_NE(b.Validate(), "");
  b = Sick();
  b.beams = 721;  // 360.5 deg
  EXPECT_NE(b.Validate(), "");
  b = Sick();
  b.range_max_m = kInf;
  EXPECT_NE(b.Validate(), "");
}

TEST(BeamGeometryTest, BeamZeroIsOnTheRightAndTheLastOnTheLeft) {
  const BeamGeometry b = Sick();
  EXPECT_EQ(b.BeamIndex(-90.0 * kDeg), 0);
  EXPECT_EQ(b.BeamIndex(0.0), 180);
  EXPECT_EQ(b.BeamIndex(90.0 * kDeg), 360);
}

TEST(BeamGeometryTest, AnAngleGoesToTheNearestBeam) {
  const BeamGeometry b = Sick();
  EXPECT_EQ(b.BeamIndex(0.2 * kDeg), 180);
  EXPECT_EQ(b.BeamIndex(0.3 * kDeg), 181);
  EXPECT_EQ(b.BeamIndex(-0.3 * kDeg), 179);
  EXPECT_EQ(b.BeamIndex(26.54 * kDeg), 233);
}

TEST(BeamGeometryTest, AnglesOutsideHalfABeamOfTheScanHaveNoBeam) {
  const BeamGeometry b = Sick();
  EXPECT_EQ(b.BeamIndex(-90.2 * kDeg), 0);
  EXPECT_EQ(b.BeamIndex(90.2 * kDeg), 360);
  EXPECT_EQ(b.BeamIndex(-90.3 * kDeg), -1);
  EXPECT_EQ(b.BeamIndex(90.3 * kDeg), -1);
  EXPECT_EQ(b.BeamIndex(180.0 * kDeg), -1);  // straight behind
  EXPECT_EQ(b.BeamIndex(std::nan("")), -1);
}

TEST(BeamGeometryTest, AnglesOfAnotherTurnAreWrapped) {
  BeamGeometry b = Sick();
  EXPECT_EQ(b.BeamIndex(360.0 * kDeg), 180);
  // A full-circle scan from -180 deg: just below +180 deg is beam 0 (at -180 deg), not outside.
  b.angle_min_rad = -180.0 * kDeg;
  b.beams = 720;
  EXPECT_EQ(b.BeamIndex(179.9 * kDeg), 0);
  EXPECT_EQ(b.BeamIndex(179.6 * kDeg), 719);
}

TEST(ProjectionTest, ObstaclePixelLandsOnTheBeamOfItsMeasuredPoint) {
  // Camera at (0.18, 0.20, 0.30), pixel ray 45 deg down straight ahead, d_M = 0.2 sqrt(2):
  // the point is (0.38, 0.20, 0.10), in the laser frame (0.20, 0.20): 45 deg left, beam 270,
  // range 0.2 sqrt(2) = 0.2828 m.
  const PixelGeometry g = Row({0.18, 0.20, 0.30}, {{kS, 0, -kS}}, {0.3f / kS});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f / kS}), Classes({kObstacle}), g, Sick(), {}, &beams);
  ASSERT_EQ(beams.size(), 361u);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].first, 270);
  EXPECT_NEAR(hits[0].second, 0.2828, 1e-4);
}

TEST(ProjectionTest, LaserYawTurnsPointsIntoTheLaserFrame) {
  // The same point seen by a laser turned 45 deg to the left is straight ahead of it.
  BeamGeometry laser = Sick();
  laser.yaw_rad = 45.0 * kDeg;
  const PixelGeometry g = Row({0.18, 0.20, 0.30}, {{kS, 0, -kS}}, {0.3f / kS});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f / kS}), Classes({kObstacle}), g, laser, {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].first, 180);
  EXPECT_NEAR(hits[0].second, 0.2828, 1e-4);
}

TEST(ProjectionTest, MountedCameraCentrePixelLandsOnTheExpectedBeam) {
  // The default left camera's mount: (0.20, 0.10, 0.36), yaw 10 deg, pitch 45 deg down; a 3 x 3
  // camera so that pixel (1, 1) is on the optical axis. At d_M = 0.4 m the point is
  // (0.4785, 0.1491, 0.0772) in the base frame, (0.2985, 0.1491) in the laser frame:
  // r = 0.3337 m at 26.54 deg, beam 233. A pixel of a 3 x 3 camera with 40 deg fov is
  // 2 atan(tan(20 deg) / 3) = 13.83 deg wide, so the point spans 0.5 * 13.83 * 0.4 / 0.3337 =
  // 8.29 deg either side, [18.25, 34.83] deg: beams 217 (18.5 deg) to 249 (34.5 deg).
  CameraIntrinsics in;
  in.width = 3;
  in.height = 3;
  Mount mount;
  mount.x_m = 0.20;
  mount.y_m = 0.10;
  mount.z_m = 0.36;
  mount.yaw_rad = 10.0 * kDeg;
  mount.pitch_rad = 45.0 * kDeg;
  const PixelGeometry g = ComputePixelGeometry(in, mount);
  EXPECT_NEAR(g.pixel_pitch_rad, 13.83 * kDeg, 0.01 * kDeg);
  cv::Mat_<uint8_t> classes(3, 3, kFloor);
  classes(1, 1) = kObstacle;
  std::vector<float> beams;
  ProjectToBeams(cv::Mat_<float>(3, 3, 0.4f), classes, g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 249u - 217u + 1u);
  EXPECT_EQ(hits.front().first, 217);
  EXPECT_EQ(hits.back().first, 249);
  for (const auto& [beam, range_m] : hits) EXPECT_NEAR(range_m, 0.3337, 1e-4) << beam;
  // The bearing alone, without the footprint: the nearest beam only.
  PixelGeometry point = g;
  point.pixel_pitch_rad = 0.0f;
  ProjectToBeams(cv::Mat_<float>(3, 3, 0.4f), classes, point, Sick(), {}, &beams);
  const auto point_hits = Hits(beams);
  ASSERT_EQ(point_hits.size(), 1u);
  EXPECT_EQ(point_hits[0].first, 233);
  EXPECT_NEAR(point_hits[0].second, 0.3337, 1e-4);
}

TEST(ProjectionTest, NegativePixelLandsAtTheDropEdgeNotAtTheMeasuredPoint) {
  // Thesis Fig. 4.18: the edge of the drop is 11 cm from the sensor; the first pixel past it
  // reads 20 cm. Its ray (45 deg down, straight ahead, camera above the laser origin) meets the
  // floor plane at d_T = 12 cm, so the virtual obstacle is at 0.12 cos 45 = 8.5 cm from the
  // laser, near the edge's 7.8 cm, not at the measured point's 14.1 cm.
  const float d_t = 0.12f;
  const PixelGeometry g = Row({0.18, 0.0, d_t * kS}, {{kS, 0, -kS}}, {d_t});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.20f}), Classes({kNegative}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].first, 180);
  EXPECT_NEAR(hits[0].second, 0.12 * kS, 1e-5);
  EXPECT_NEAR(hits[0].second, 0.11 * kS, 0.01);
  EXPECT_LT(hits[0].second, 0.20 * kS - 0.05);
}

// A camera 8 cm right of the laser and 40 cm up, looking along a line of floor points that
// runs obliquely past the laser's beams (as at the side edge of its view): x = 0.50, 0.60,
// 0.70, 0.80 m, y = -0.08 + 0.25 (x - 0.18). Pixel u looks at point u.
Eigen::Vector3d ObliqueFloorPoint(int u) {
  const double x = 0.50 + 0.10 * u;
  return {x, -0.08 + 0.25 * (x - 0.18), 0.0};
}

PixelGeometry ObliqueRow() {
  const Eigen::Vector3d origin(0.18, -0.08, 0.40);
  std::vector<cv::Vec3f> rays;
  std::vector<float> floor;
  for (int u = 0; u < 4; ++u) {
    const Eigen::Vector3d to = ObliqueFloorPoint(u) - origin;
    const Eigen::Vector3d r = to.normalized();
    rays.emplace_back(static_cast<float>(r.x()), static_cast<float>(r.y()),
                      static_cast<float>(r.z()));
    floor.push_back(static_cast<float>(to.norm()));
  }
  return Row(origin, {rays[0], rays[1], rays[2], rays[3]},
             {floor[0], floor[1], floor[2], floor[3]});
}

double LaserRangeOf(const Eigen::Vector3d& p) { return std::hypot(p.x() - 0.18, p.y()); }
// The depth of floor point `edge` along the laser's bearing to floor point `p`.
double DepthAlong(const Eigen::Vector3d& edge, const Eigen::Vector3d& p) {
  const Eigen::Vector2d e(edge.x() - 0.18, edge.y());
  const Eigen::Vector2d q(p.x() - 0.18, p.y());
  return e.dot(q.normalized());
}
int BeamOf(const Eigen::Vector3d& p) { return Sick().BeamIndex(std::atan2(p.y(), p.x() - 0.18)); }

TEST(ProjectionTest, ADropIsPlacedWhereItBeginsOnTheBearingsOfItsFarPixelsToo) {
  // The floor ends past point 0: pixels 1-3 look into the drop. Each virtual obstacle stays on
  // its own beam, at the depth along it of where the drop begins on the camera's line of sight
  // (point 1), not at its own floor point up to 20 cm farther on.
  const PixelGeometry g = ObliqueRow();
  std::vector<float> beams;
  ProjectToBeams(Distances({0.7f, 1.2f, 1.3f, 1.4f}),
                 Classes({kFloor, kNegative, kNegative, kNegative}), g, Sick(), {}, &beams);
  const Eigen::Vector3d edge = ObliqueFloorPoint(1);
  for (int u = 1; u < 4; ++u) {
    const int beam = BeamOf(ObliqueFloorPoint(u));
    EXPECT_NEAR(beams[beam], DepthAlong(edge, ObliqueFloorPoint(u)), 1e-5) << u;
    EXPECT_NEAR(beams[beam], LaserRangeOf(edge), 0.005) << u;  // the bearings are close
  }
  EXPECT_EQ(Hits(beams).size(), 3u);  // three distinct beams
  EXPECT_LT(beams[BeamOf(ObliqueFloorPoint(3))], LaserRangeOf(ObliqueFloorPoint(3)) - 0.15);
}

TEST(ProjectionTest, ADropsEdgeIsTheNearestPixelOfItsOwnRun) {
  // Point 1 is floor between two drops: pixel 3's obstacle is at the edge of its own drop
  // (point 2), and pixel 0 stays at its own floor point.
  const PixelGeometry g = ObliqueRow();
  std::vector<float> beams;
  ProjectToBeams(Distances({1.0f, 0.8f, 1.3f, 1.4f}),
                 Classes({kNegative, kFloor, kNegative, kNegative}), g, Sick(), {}, &beams);
  EXPECT_NEAR(beams[BeamOf(ObliqueFloorPoint(0))], LaserRangeOf(ObliqueFloorPoint(0)), 1e-5);
  EXPECT_NEAR(beams[BeamOf(ObliqueFloorPoint(3))],
              DepthAlong(ObliqueFloorPoint(2), ObliqueFloorPoint(3)), 1e-5);
}

TEST(ProjectionTest, FloorUnreliableAndMissingPixelsAreNotProjected) {
  const cv::Vec3f ahead(kS, 0, -kS);
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {ahead, ahead, ahead}, {0.42f, 0.42f, 0.42f});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f, 0.2f, 0.2f}), Classes({kNoReturn, kUnreliable, kFloor}), g,
                 Sick(), {}, &beams);
  EXPECT_TRUE(Hits(beams).empty());
}

TEST(ProjectionTest, EachBeamKeepsItsNearestPoint) {
  // Three pixels on one ray at 0.3, 0.2 and 0.25 m: the beam keeps 0.2 cos 45 = 0.1414 m.
  const cv::Vec3f ahead(kS, 0, -kS);
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {ahead, ahead, ahead}, {0.42f, 0.42f, 0.42f});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.3f, 0.2f, 0.25f}), Classes({kObstacle, kObstacle, kObstacle}), g,
                 Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].first, 180);
  EXPECT_NEAR(hits[0].second, 0.1414, 1e-4);
}

TEST(ProjectionTest, PointsAboveMaxHeightAreDropped) {
  // Rays 30 deg up from 0.30 m: at 1 m the point is 0.80 m high, at 0.5 m 0.55 m high.
  const float c = static_cast<float>(std::cos(30.0 * kDeg));
  const cv::Vec3f up(c, 0, 0.5f);
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {up, up}, {kInf, kInf});
  std::vector<float> beams;
  ProjectToBeams(Distances({1.0f, 0.5f}), Classes({kObstacle, kObstacle}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].second, 0.5 * c, 1e-5);
}

TEST(ProjectionTest, PointsBeyondMaxRangeAreDropped) {
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {{1, 0, 0}}, {kInf});
  BeamGeometry laser = Sick();
  laser.range_max_m = 2.0;
  std::vector<float> beams;
  ProjectToBeams(Distances({2.5f}), Classes({kObstacle}), g, laser, {}, &beams);
  EXPECT_TRUE(Hits(beams).empty());
}

TEST(ProjectionTest, PointsBehindTheLaserAreOutsideTheScan) {
  // A camera 10 cm behind the laser looking straight down sees a point behind the scan line.
  const PixelGeometry g = Row({0.08, 0.0, 0.30}, {{0, 0, -1}}, {0.30f});
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  EXPECT_TRUE(Hits(beams).empty());
}

TEST(ProjectionTest, NonFinitePointsAreDropped) {
  // A NaN obstacle distance, and a negative pixel whose ray never meets the floor (from a
  // classifier with another floor model), must not become obstacles at made-up places.
  const cv::Vec3f ahead(1, 0, 0);
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {ahead, ahead}, {kInf, kInf});
  std::vector<float> beams;
  ProjectToBeams(Distances({kNaN, 1.0f}), Classes({kObstacle, kNegative}), g, Sick(), {}, &beams);
  EXPECT_TRUE(Hits(beams).empty());
}

TEST(ProjectionTest, PointsAllAroundAFullCircleScanLandOnTheirBeams) {
  // A 360 deg laser (beam 0 at -180 deg, 0.5 deg apart) under a camera that looks straight
  // down: points 0.5 m away at 0, 30, 120, 180, -150 and -60 deg from the laser's x axis
  // exercise every quadrant of the angle computation.
  BeamGeometry laser = Sick();
  laser.angle_min_rad = -180.0 * kDeg;
  laser.beams = 720;
  for (const double deg : {0.0, 30.0, 120.0, 180.0, -150.0, -60.0}) {
    const double a = deg * kDeg;
    const PixelGeometry g =
        Row({0.18 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0.30}, {{0, 0, -1}}, {0.30f});
    std::vector<float> beams;
    ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, laser, {}, &beams);
    const auto hits = Hits(beams);
    ASSERT_EQ(hits.size(), 1u) << deg << " deg";
    EXPECT_EQ(hits[0].first, (static_cast<int>(std::lround((deg + 180.0) / 0.5))) % 720)
        << deg << " deg";
    EXPECT_NEAR(hits[0].second, 0.5, 1e-5) << deg << " deg";
  }
}

TEST(ProjectionTest, BinsAgreeWithBeamIndexOfTheExactAngle) {
  // ProjectToBeams bins with a float polynomial atan2; away from the beam edges (1e-5 rad) it
  // must pick the same beam as BeamIndex(std::atan2) on the same point.
  const BeamGeometry laser = Sick();
  cv::RNG rng(7);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = rng.uniform(-0.5, 3.0);
    const double y = rng.uniform(-3.0, 3.0);
    const double angle = std::atan2(y, x);
    const double edge = (angle - laser.angle_min_rad) / laser.angle_increment_rad + 0.5;
    if (std::abs(edge - std::round(edge)) * laser.angle_increment_rad < 1e-5) continue;
    const PixelGeometry g = Row({0.18 + x, y, 0.30}, {{0, 0, -1}}, {0.30f});
    std::vector<float> beams;
    ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, laser, {}, &beams);
    const auto hits = Hits(beams);
    const int expected = laser.BeamIndex(angle);
    if (expected < 0) {
      EXPECT_TRUE(hits.empty()) << x << ", " << y;
    } else {
      ASSERT_EQ(hits.size(), 1u) << x << ", " << y;
      EXPECT_EQ(hits[0].first, expected) << x << ", " << y;
      EXPECT_NEAR(hits[0].second, std::hypot(x, y), 1e-5) << x << ", " << y;
    }
    ++compared;
  }
  EXPECT_GT(compared, 1900);
}

TEST(ProjectionTest, WideRowsAreProjectedAcrossTheirWholeWidth) {
  // 640 pixels, more than one internal chunk of 256. Rays fan from -60 deg (u = 0) to +60 deg
  // 45 deg down, 0.19 deg apart, so obstacles 3 or more columns apart are on different beams:
  // first, last and chunk-edge columns, between floor pixels.
  constexpr int kWidth = 640;
  PixelGeometry g;
  g.width = kWidth;
  g.height = 1;
  g.origin_m = {0.18, 0.0, 0.30};
  g.ray.create(1, kWidth);
  g.floor_range_m.create(1, kWidth);
  for (int u = 0; u < kWidth; ++u) {
    const double a = (-60.0 + 120.0 * u / (kWidth - 1)) * kDeg;
    g.ray(0, u) = cv::Vec3f(kS * std::cos(a), kS * std::sin(a), -kS);
    g.floor_range_m(0, u) = 0.30f / kS;
  }
  const cv::Mat_<float> distance(1, kWidth, 0.2f);
  for (const std::vector<int>& columns :
       {std::vector<int>{0, 255, 259, 511, 515, 639}, std::vector<int>{3, 252, 256, 508, 512}}) {
    cv::Mat_<uint8_t> classes(1, kWidth, kFloor);
    for (int u : columns) classes(0, u) = kObstacle;
    std::vector<float> beams;
    ProjectToBeams(distance, classes, g, Sick(), {}, &beams);
    const auto hits = Hits(beams);
    ASSERT_EQ(hits.size(), columns.size());
    for (size_t i = 0; i < columns.size(); ++i) {
      const double deg = -60.0 + 120.0 * columns[i] / (kWidth - 1);
      EXPECT_EQ(hits[i].first, static_cast<int>(std::lround((deg + 90.0) / 0.5))) << columns[i];
      EXPECT_NEAR(hits[i].second, 0.2 * kS, 1e-5) << columns[i];
    }
  }
}

TEST(ProjectionFootprintTest, APixelCoversTheBeamsWithinHalfItsWidthSeenFromTheLaser) {
  // Camera 0.5 m above the laser origin, ray 60 deg down straight ahead, d = 0.4 m: the point is
  // r = 0.2 m ahead of the laser, so a 1.1 deg pixel spans 0.5 * 1.1 * 0.4 / 0.2 = 1.1 deg
  // either side of 0 deg: the beams at -1, -0.5, 0, 0.5 and 1 deg, not those at +-1.5 deg.
  const float s60 = static_cast<float>(std::sin(60.0 * kDeg));
  PixelGeometry g = Row({0.18, 0.0, 0.5}, {{0.5f, 0, -s60}}, {0.5f / s60});
  g.pixel_pitch_rad = static_cast<float>(1.1 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({0.4f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 5u);
  for (size_t i = 0; i < hits.size(); ++i) {
    EXPECT_EQ(hits[i].first, 178 + static_cast<int>(i));
    EXPECT_NEAR(hits[i].second, 0.2, 1e-5);
  }
}

TEST(ProjectionFootprintTest, AnOffCentreFootprintCoversTheBeamCentresInsideIt) {
  // A camera looking straight down at a point 0.5 m from the laser at 10.2 deg, d = 0.2 m: a
  // 3 deg pixel spans 0.5 * 3 * 0.2 / 0.5 = 0.6 deg either side, [9.6, 10.8] deg, which holds
  // the centres of beams 200 (10 deg, also the nearest) and 201 (10.5 deg).
  const double a = 10.2 * kDeg;
  PixelGeometry g = Row({0.18 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0.30}, {{0, 0, -1}}, {0.30f});
  g.pixel_pitch_rad = static_cast<float>(3.0 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[0].first, 200);
  EXPECT_EQ(hits[1].first, 201);
  EXPECT_NEAR(hits[0].second, 0.5, 1e-5);
  EXPECT_NEAR(hits[1].second, 0.5, 1e-5);
}

TEST(ProjectionFootprintTest, AFootprintBetweenTwoBeamCentresStillCoversTheNearestBeam) {
  // As above with a 0.1 deg pixel: [10.18, 10.22] deg holds no beam centre.
  const double a = 10.2 * kDeg;
  PixelGeometry g = Row({0.18 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0.30}, {{0, 0, -1}}, {0.30f});
  g.pixel_pitch_rad = static_cast<float>(0.1 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].first, 200);
}

TEST(ProjectionFootprintTest, ANegativePixelsFootprintUsesItsFloorRange) {
  // A drop pixel reads 1 m, but its virtual obstacle is at d_T = 0.4 m along the ray, as the
  // obstacle of the first test: the same five beams at 0.2 m, not the wider span of d = 1 m.
  const float s60 = static_cast<float>(std::sin(60.0 * kDeg));
  PixelGeometry g = Row({0.18, 0.0, 0.4 * s60}, {{0.5f, 0, -s60}}, {0.4f});
  g.pixel_pitch_rad = static_cast<float>(1.1 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({1.0f}), Classes({kNegative}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 5u);
  EXPECT_EQ(hits.front().first, 178);
  EXPECT_EQ(hits.back().first, 182);
  EXPECT_NEAR(hits.front().second, 0.2, 1e-5);
}

TEST(ProjectionFootprintTest, FootprintsAreCutAtTheEndsOfTheScan) {
  // A point at -89.8 deg with a 1 deg half width reaches past beam 0 (-90 deg): beams 0 to 2
  // (-89 deg) are covered and nothing wraps to the other end of the scan.
  const double a = -89.8 * kDeg;
  PixelGeometry g = Row({0.18 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0.30}, {{0, 0, -1}}, {0.30f});
  g.pixel_pitch_rad = static_cast<float>(5.0 * kDeg);  // 0.5 * 5 * 0.2 / 0.5 = 1 deg
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 3u);
  EXPECT_EQ(hits[0].first, 0);
  EXPECT_EQ(hits[2].first, 2);
}

TEST(ProjectionFootprintTest, AFullCircleScanWrapsFootprintsAcrossItsSeam) {
  // 720 beams from -180 deg: a point at 179.9 deg is on beam 0 (-180 deg); with a 1 deg half
  // width it covers 179, 179.5, 180 and 180.5 deg: beams 718, 719, 0 and 1.
  BeamGeometry laser = Sick();
  laser.angle_min_rad = -180.0 * kDeg;
  laser.beams = 720;
  const double a = 179.9 * kDeg;
  PixelGeometry g = Row({0.18 + 0.5 * std::cos(a), 0.5 * std::sin(a), 0.30}, {{0, 0, -1}}, {0.30f});
  g.pixel_pitch_rad = static_cast<float>(5.0 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, laser, {}, &beams);
  const auto hits = Hits(beams);
  ASSERT_EQ(hits.size(), 4u);
  EXPECT_EQ(hits[0].first, 0);
  EXPECT_EQ(hits[1].first, 1);
  EXPECT_EQ(hits[2].first, 718);
  EXPECT_EQ(hits[3].first, 719);
}

TEST(ProjectionFootprintTest, APointAtTheLaserOriginCoversAtMostHalfTheScan) {
  // r almost 0 makes the half width huge; it is capped at half the scan (90 deg here).
  PixelGeometry g = Row({0.18 + 1e-4, 0.0, 0.30}, {{0, 0, -1}}, {0.30f});
  g.pixel_pitch_rad = static_cast<float>(0.6 * kDeg);
  std::vector<float> beams;
  ProjectToBeams(Distances({0.2f}), Classes({kObstacle}), g, Sick(), {}, &beams);
  EXPECT_EQ(Hits(beams).size(), 361u);  // 0 deg +- 90 deg: the whole 180 deg scan
}

// The default robot's left camera (portrait, mirrored, 45 deg down, yaw 5 deg, 0.40 m high)
// looking at a floor that ends at x = 0.7 m in the base frame: the pixels right past the edge,
// those whose floor point is beyond it while a 4-neighbour's is not, are a thin line of
// negatives, as a classifier sees a stair edge whose deeper pixels give no return.
struct DropEdge {
  PixelGeometry geometry;
  cv::Mat_<float> distance_m;
  cv::Mat_<uint8_t> classes;
};

DropEdge DropEdgeAt(double edge_x_m) {
  DropEdge e;
  e.geometry = test::DefaultLeftCameraGeometry();
  const PixelGeometry& g = e.geometry;
  cv::Mat_<uint8_t> beyond(g.height, g.width);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      beyond(v, u) = g.origin_m.x() + g.ray(v, u)[0] * g.floor_range_m(v, u) >= edge_x_m;
    }
  }
  e.distance_m = g.floor_range_m * 1.5f;  // reads past the edge; projected at d_T anyway
  e.classes.create(g.height, g.width);
  e.classes.setTo(kNoReturn);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      if (!beyond(v, u)) {
        e.classes(v, u) = kFloor;
        continue;
      }
      const bool edge = (u > 0 && !beyond(v, u - 1)) || (u + 1 < g.width && !beyond(v, u + 1)) ||
                        (v > 0 && !beyond(v - 1, u)) || (v + 1 < g.height && !beyond(v + 1, u));
      if (edge) e.classes(v, u) = kNegative;
    }
  }
  return e;
}

// Beams without a point between the first and the last covered beam.
int GapsBetweenEnds(const std::vector<float>& beam_range_m) {
  const auto hits = Hits(beam_range_m);
  if (hits.empty()) return 0;
  return hits.back().first - hits.front().first + 1 - static_cast<int>(hits.size());
}

TEST(ProjectionFootprintTest, ARowOfPixelsAlongADropEdgeLeavesNoFreeBeamBetweenItsEnds) {
  const DropEdge e = DropEdgeAt(0.7);
  std::vector<float> beams;
  ProjectToBeams(e.distance_m, e.classes, e.geometry, Sick(), {}, &beams);
  const auto hits = Hits(beams);
  // The edge crosses the camera's 30 deg horizontal view about 0.52 m from the laser: some
  // 40 degrees of bearing, 80 beams.
  ASSERT_GT(hits.size(), 60u);
  EXPECT_EQ(GapsBetweenEnds(beams), 0);
  for (const auto& [beam, range_m] : hits) {
    EXPECT_GT(range_m, 0.50f) << beam;
    EXPECT_LT(range_m, 0.62f) << beam;
  }
  // The same line projected as points, as before the footprint, does leave free beams.
  PixelGeometry points = e.geometry;
  points.pixel_pitch_rad = 0.0f;
  ProjectToBeams(e.distance_m, e.classes, points, Sick(), {}, &beams);
  EXPECT_GT(GapsBetweenEnds(beams), 0);
}

TEST(ProjectionTest, OutputIsResizedAndResetEveryCall) {
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {{kS, 0, -kS}}, {0.42f});
  std::vector<float> beams(5, 0.01f);  // stale data of the wrong size
  ProjectToBeams(Distances({0.2f}), Classes({kFloor}), g, Sick(), {}, &beams);
  EXPECT_EQ(beams.size(), 361u);
  EXPECT_TRUE(Hits(beams).empty());
  const float* buffer = beams.data();
  ProjectToBeams(Distances({0.2f}), Classes({kFloor}), g, Sick(), {}, &beams);
  EXPECT_EQ(beams.data(), buffer);
}

TEST(ProjectionTest, ImagesOfDifferentSizesAreRejected) {
  const PixelGeometry g = Row({0.18, 0.0, 0.30}, {{kS, 0, -kS}}, {0.42f});
  std::vector<float> beams;
  EXPECT_THROW(
      ProjectToBeams(Distances({0.2f, 0.2f}), Classes({kFloor, kFloor}), g, Sick(), {}, &beams),
      cv::Exception);
}

TEST(ProjectionTest, DefaultOptionsAreValid) { EXPECT_EQ(ProjectionOptions{}.Validate(), ""); }

TEST(ProjectionTest, MaxHeightOutOfRangeIsNamedInTheError) {
  ProjectionOptions options;
  options.max_height_m = -1.0;
  EXPECT_EQ(options.Validate(), "projection.max_height_m must be in [0.05, 5], got -1");
}

}  // namespace
}  // namespace tofguard::nodes
