// The shipped scenes put their objects where the default robot's sensors can see them.
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "engine/robot_model.h"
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
  EXPECT_GT(right_below, 20);  // the right camera looks down the stairs
  EXPECT_EQ(left_below, 0);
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

TEST(ShippedScenesTest, StairsEdgeIsInBothCameraViews) {
  const Scene scene = LoadSceneFile(SceneFile("stairs.yaml"));
  int left_below = 0;
  int right_below = 0;
  SeenBy(scene, DefaultCamera(true), &left_below);
  SeenBy(scene, DefaultCamera(false), &right_below);
  EXPECT_GT(left_below, 100);
  EXPECT_GT(right_below, 100);
}

}  // namespace
}  // namespace tofguard::hw
