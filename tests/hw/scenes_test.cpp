// The shipped scenes put their objects where the default robot's sensors can see them.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot_model.h"
#include "hw/ground_truth.h"
#include "hw/scene.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultCamera;
using testing::SceneFile;

// Names of the objects the pixel centres of a camera see.
std::set<std::string> SeenBy(const Scene& scene, const CameraConfig& camera, int* below_floor) {
  const PixelGeometry g = ComputePixelGeometry(camera.intrinsics, camera.mount);
  std::set<std::string> seen;
  *below_floor = 0;
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const cv::Vec3f r = g.ray(v, u);
      const RayHit hit = scene.Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0);
      if (!hit.hit) continue;
      seen.insert(scene.ObjectName(hit.object_id));
      if (hit.object_id == kGroundId && hit.point.z() < -0.01) ++*below_floor;
    }
  }
  return seen;
}

TEST(ShippedScenesTest, DefaultSceneObjectsAreInTheCamerasViews) {
  const Scene scene = LoadSceneFile(SceneFile("default.yaml"));
  int left_below = 0;
  int right_below = 0;
  const std::set<std::string> left = SeenBy(scene, DefaultCamera(true), &left_below);
  const std::set<std::string> right = SeenBy(scene, DefaultCamera(false), &right_below);
  EXPECT_TRUE(left.count("styrofoam_cube"));
  EXPECT_TRUE(right.count("tape_roll"));
  EXPECT_TRUE(right.count("pencil_case"));
  EXPECT_GT(right_below, 20);  // the right camera looks down the stairs, the left one at its edge
  EXPECT_GT(right_below, 4 * left_below);
}

TEST(ShippedScenesTest, DefaultSceneLaserSeesTheWallsAndTruthHasNearHazards) {
  const auto scene = std::make_shared<const Scene>(LoadSceneFile(SceneFile("default.yaml")));
  const SceneTruth truth(scene, {DefaultCamera(true), DefaultCamera(false)},
                         testing::DefaultLaser());
  int near = 0;
  for (float r : truth.hazard_range_m()) near += r < 1.0f;
  EXPECT_GT(near, 30);
  EXPECT_NEAR(truth.hazard_range_m()[180], 2.95 - 0.18, 1e-4);  // front wall, straight ahead
}

TEST(ShippedScenesTest, BoxLeftCubeIsSeenByTheLeftCameraOnly) {
  const Scene scene = LoadSceneFile(SceneFile("box_left.yaml"));
  int below = 0;
  EXPECT_TRUE(SeenBy(scene, DefaultCamera(true), &below).count("styrofoam_cube"));
  EXPECT_FALSE(SeenBy(scene, DefaultCamera(false), &below).count("styrofoam_cube"));
}

// Each camera's part of the truth holds the hazards in its own view: box_left's cube is the
// left camera's alone, and the whole truth is, beam by beam, the nearer of the two parts and
// what the laser's plane hits.
TEST(ShippedScenesTest, EachCamerasTruthHoldsOnlyTheHazardsInItsView) {
  const auto scene = std::make_shared<const Scene>(LoadSceneFile(SceneFile("box_left.yaml")));
  const SceneTruth truth(scene, {DefaultCamera(true), DefaultCamera(false)},
                         testing::DefaultLaser());
  const std::vector<float>& left = truth.camera_hazard_range_m(0);
  const std::vector<float>& right = truth.camera_hazard_range_m(1);
  ASSERT_EQ(left.size(), truth.hazard_range_m().size());
  ASSERT_EQ(right.size(), truth.hazard_range_m().size());
  int left_beams = 0;
  for (size_t i = 0; i < left.size(); ++i) {
    left_beams += std::isfinite(left[i]) ? 1 : 0;
    EXPECT_TRUE(std::isinf(right[i])) << "beam " << i;
    EXPECT_LE(truth.hazard_range_m()[i], std::min(left[i], right[i])) << "beam " << i;
  }
  EXPECT_GT(left_beams, 10);
  GroundTruth filled;
  SceneTruth served = truth;
  served.Fill(0, &filled);
  ASSERT_EQ(filled.camera_hazard_range_m.size(), 2u);
  EXPECT_EQ(filled.camera_hazard_range_m[0], left);
  EXPECT_EQ(filled.camera_hazard_range_m[1], right);
}

TEST(ShippedScenesTest, StairsEdgeIsInBothCameraViews) {
  const Scene scene = LoadSceneFile(SceneFile("stairs.yaml"));
  int left_below = 0;
  int right_below = 0;
  SeenBy(scene, DefaultCamera(true), &left_below);
  SeenBy(scene, DefaultCamera(false), &right_below);
  EXPECT_GT(left_below, 100);
  EXPECT_GT(right_below, 100);
}

// The thesis's chapter 5 scenes (SPEC §6): every object stands where the cameras see it.
TEST(ShippedScenesTest, ThesisSceneObjectsAreSeenByBothCameras) {
  const std::vector<std::pair<std::string, std::string>> objects = {
      {"cube.yaml", "styrofoam_cube"},
      {"tape.yaml", "tape_roll"},
      {"pencil_case.yaml", "pencil_case"},
      {"cup.yaml", "cup"},
      {"ramp.yaml", "ramp"},
      {"corner.yaml", "left_wall"},
      {"corner.yaml", "right_wall"},
      {"tin.yaml", "cookie_tin"},
      {"bottle.yaml", "bottle"},
      {"range_cube_50.yaml", "styrofoam_cube"},
      {"range_tape_50.yaml", "tape_roll"}};
  for (const auto& [file, object] : objects) {
    const Scene scene = LoadSceneFile(SceneFile(file));
    int below = 0;
    EXPECT_TRUE(SeenBy(scene, DefaultCamera(true), &below).count(object)) << file << " " << object;
    EXPECT_TRUE(SeenBy(scene, DefaultCamera(false), &below).count(object)) << file << " " << object;
  }
}

TEST(ShippedScenesTest, BottleCapAndFarCubeAreAtTheEdgeOfTheView) {
  int below = 0;
  const Scene bottle = LoadSceneFile(SceneFile("bottle.yaml"));
  EXPECT_TRUE(SeenBy(bottle, DefaultCamera(true), &below).count("cap"));
  // 80 cm ahead the cube's front is just past the floor view's far edge (79 cm, docs/robot.md):
  // with the default mount it is out of view, lost as in the thesis.
  const Scene far = LoadSceneFile(SceneFile("range_cube_80.yaml"));
  EXPECT_FALSE(SeenBy(far, DefaultCamera(true), &below).count("styrofoam_cube"));
  EXPECT_FALSE(SeenBy(far, DefaultCamera(false), &below).count("styrofoam_cube"));
}

TEST(ShippedScenesTest, PlacementSceneShowsAllButTheFarCube) {
  const Scene scene = LoadSceneFile(SceneFile("placement.yaml"));
  int below = 0;
  std::set<std::string> seen = SeenBy(scene, DefaultCamera(true), &below);
  for (const std::string& name : SeenBy(scene, DefaultCamera(false), &below)) seen.insert(name);
  for (const char* name : {"red_cube", "blue_cup", "tape_roll", "red_cylinder"}) {
    EXPECT_TRUE(seen.count(name)) << name;
  }
  EXPECT_FALSE(seen.count("blue_cube"));  // thesis 4.3: all objects but the one at 120 cm
}

TEST(ShippedScenesTest, RampIsDrivableInTheGroundTruthButTheCubeIsAHazard) {
  const std::vector<CameraConfig> cameras = {DefaultCamera(true), DefaultCamera(false)};
  const SceneTruth ramp(std::make_shared<const Scene>(LoadSceneFile(SceneFile("ramp.yaml"))),
                        cameras, testing::DefaultLaser());
  for (float r : ramp.hazard_range_m()) EXPECT_TRUE(std::isinf(r));
  const SceneTruth cube(std::make_shared<const Scene>(LoadSceneFile(SceneFile("cube.yaml"))),
                        cameras, testing::DefaultLaser());
  EXPECT_NEAR(cube.hazard_range_m()[180], 0.50 - 0.18, 0.002);  // front face, from the laser
}

TEST(ShippedScenesTest, FloorCoveringDiffersFromTheCalibrationFloorOnlyInReflectivity) {
  const Scene flat = LoadSceneFile(SceneFile("flat_floor.yaml"));
  const Scene other = LoadSceneFile(SceneFile("floor_covering.yaml"));
  EXPECT_NE(flat.spec().floor.reflectivity, other.spec().floor.reflectivity);
  EXPECT_EQ(other.object_count(), 0);
  EXPECT_TRUE(other.spec().drops.empty());
}

}  // namespace
}  // namespace tofguard::hw
