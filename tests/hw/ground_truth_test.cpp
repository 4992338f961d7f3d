#include "hw/ground_truth.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultCamera;
using testing::DefaultLaser;
using testing::SceneFromYaml;

// Beam index of a laser-frame angle for the default 361-beam laser.
int Beam(double deg) { return static_cast<int>(std::lround((deg + 90.0) * 2.0)); }

SceneTruth Truth(std::shared_ptr<const Scene> scene) {
  return SceneTruth(std::move(scene), {DefaultCamera(true), DefaultCamera(false)}, DefaultLaser());
}

TEST(SceneTruthTest, BoxInFrontOfTheLeftCameraIsAHazardAtItsFrontFace) {
  // Front face at x = 0.50 (25 cm ahead of the robot), y 0.085 .. 0.235; the laser at x 0.18.
  const SceneTruth truth = Truth(SceneFromYaml(
      "boxes:\n  - {x_m: 0.575, y_m: 0.16, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15, "
      "reflectivity: 0.9}\n"));
  for (double deg : {20.0, 25.0, 30.0}) {
    EXPECT_NEAR(truth.hazard_range_m()[Beam(deg)], 0.32 / std::cos(deg * M_PI / 180), 0.002)
        << deg << " deg";
  }
  EXPECT_EQ(truth.hazard_range_m()[Beam(0.0)], kInf);
  EXPECT_EQ(truth.hazard_range_m()[Beam(-25.0)], kInf);
  EXPECT_EQ(truth.hazard_range_m()[Beam(50.0)], kInf);
}

TEST(SceneTruthTest, FlatFloorWithoutWallsHasNoHazardOnAnyBeam) {
  const SceneTruth truth = Truth(std::make_shared<const Scene>());
  for (float r : truth.hazard_range_m()) EXPECT_EQ(r, kInf);
}

TEST(SceneTruthTest, StairsEdgeIsTheHazardNotTheStepsBelow) {
  // The first edge at x = 0.45, 27 cm ahead of the laser.
  const SceneTruth truth = Truth(SceneFromYaml(
      "drops:\n  - {x_min_m: 0.45, x_max_m: 0.73, y_min_m: -3, y_max_m: 3, depth_m: 0.18}\n"
      "  - {x_min_m: 0.73, x_max_m: 4.0, y_min_m: -3, y_max_m: 3, depth_m: 0.36}\n"));
  for (double deg : {-30.0, -15.0, 15.0, 30.0}) {
    EXPECT_NEAR(truth.hazard_range_m()[Beam(deg)], 0.27 / std::cos(deg * M_PI / 180), 0.002)
        << deg << " deg";
  }
}

TEST(SceneTruthTest, ShallowStepIsNoHazard) {
  const SceneTruth truth = Truth(SceneFromYaml(
      "drops:\n  - {x_min_m: 0.45, x_max_m: 4.0, y_min_m: -3, y_max_m: 3, depth_m: 0.02}\n"));
  EXPECT_EQ(truth.hazard_range_m()[Beam(20.0)], kInf);
}

TEST(SceneTruthTest, DrivableRampIsNoHazardButAnUndrivableOneIs) {
  const char* ramp =
      "wedges:\n  - {x_m: 0.45, y_m: 0.2, length_m: 1, width_m: 0.4, height_m: 0.2, "
      "drivable: %s, reflectivity: 0.5}\n";
  char yaml[256];
  std::snprintf(yaml, sizeof yaml, ramp, "true");
  EXPECT_EQ(Truth(SceneFromYaml(yaml)).hazard_range_m()[Beam(25.0)], kInf);
  std::snprintf(yaml, sizeof yaml, ramp, "false");
  // The ramp rises 0.2 m over 1 m, so it is 3 cm high 15 cm up the slope, at x = 0.60.
  const double x = 0.45 + 0.15;
  EXPECT_NEAR(Truth(SceneFromYaml(yaml)).hazard_range_m()[Beam(25.0)],
              (x - 0.18) / std::cos(25.0 * M_PI / 180), 0.002);
}

TEST(SceneTruthTest, ObstacleOutsideTheCameraViewsCountsOnlyIfTheLaserSeesIt) {
  const char* box =
      "boxes:\n  - {x_m: 2.05, y_m: 0, size_x_m: 0.1, size_y_m: 1, height_m: %s, "
      "reflectivity: 0.9}\n";
  char yaml[256];
  std::snprintf(yaml, sizeof yaml, box, "0.15");
  EXPECT_EQ(Truth(SceneFromYaml(yaml)).hazard_range_m()[Beam(0.0)], kInf);
  std::snprintf(yaml, sizeof yaml, box, "0.8");
  EXPECT_NEAR(Truth(SceneFromYaml(yaml)).hazard_range_m()[Beam(0.0)], 2.0 - 0.18, 1e-5);
}

TEST(SceneTruthTest, FloorViewIsTheThesisTrapezoidAhead) {
  const SceneTruth truth = Truth(std::make_shared<const Scene>());
  EXPECT_TRUE(truth.InCameraFloorView(0.50, 0.15));   // left camera
  EXPECT_TRUE(truth.InCameraFloorView(0.50, -0.15));  // right camera
  EXPECT_FALSE(truth.InCameraFloorView(0.30, 0.15));  // blind spot before the robot front
  EXPECT_FALSE(truth.InCameraFloorView(1.20, 0.15));  // beyond the far edge
}

TEST(SceneTruthTest, FillCopiesTheTruthAndMarksItValid) {
  SceneTruth truth = Truth(std::make_shared<const Scene>());
  GroundTruth out;
  truth.Fill(0, &out);
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(out.hazard_range_m.size(), 361u);
  const float* data = out.hazard_range_m.data();
  truth.Fill(1, &out);
  EXPECT_EQ(out.hazard_range_m.data(), data);
}

}  // namespace
}  // namespace tofguard::hw
