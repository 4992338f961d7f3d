#include "hw/scene.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ParseError(const std::string& yaml) {
  try {
    ParseScene(yaml, "scene.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const Eigen::Vector3d kForward(1.0, 0.0, 0.0);
const Eigen::Vector3d kDown(0.0, 0.0, -1.0);

// ---- Parsing ----

TEST(ParseSceneTest, UnknownKeyNamesFileLineAndKey) {
  const std::string error = ParseError(
      "name: t\n"
      "boxes:\n"
      "  - x_m: 1.0\n"
      "    y_m: 0.0\n"
      "    size_x_m: 0.1\n"
      "    size_y_m: 0.1\n"
      "    height_m: 0.1\n"
      "    colour: red\n"
      "    reflectivity: 0.5\n");
  EXPECT_THAT(error, AllOf(HasSubstr("scene.yaml:8"), HasSubstr("boxes[0].colour"),
                           HasSubstr("unknown key")));
}

TEST(ParseSceneTest, UnknownTopLevelKeyIsAnError) {
  EXPECT_THAT(ParseError("name: t\nbox: []\n"), AllOf(HasSubstr("scene.yaml:2"), HasSubstr("box")));
}

TEST(ParseSceneTest, WrongTypeNamesTheKey) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: abc, y_m: 0, radius_m: 0.1, height_m: 0.1, "
                         "reflectivity: 0.5}\n"),
              AllOf(HasSubstr("scene.yaml:2"), HasSubstr("cylinders[0].x_m"),
                    HasSubstr("expected a number")));
}

TEST(ParseSceneTest, NegativeSizeNamesTheKey) {
  EXPECT_THAT(ParseError("boxes:\n  - {x_m: 1, y_m: 0, size_x_m: -0.1, size_y_m: 0.1, "
                         "height_m: 0.1, reflectivity: 0.5}\n"),
              AllOf(HasSubstr("boxes[0].size_x_m"), HasSubstr("out of range")));
}

TEST(ParseSceneTest, ReflectivityAboveOneIsAnError) {
  EXPECT_THAT(ParseError("floor: {reflectivity: 1.5}\n"), HasSubstr("floor.reflectivity"));
}

TEST(ParseSceneTest, ObjectWithoutReflectivityIsAnError) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.1, height_m: 0.1}\n"),
              AllOf(HasSubstr("cylinders[0].reflectivity"), HasSubstr("missing")));
}

TEST(ParseSceneTest, TubeInnerRadiusNotBelowOuterIsAnError) {
  EXPECT_THAT(ParseError("tubes:\n  - {x_m: 1, y_m: 0, outer_radius_m: 0.05, "
                         "inner_radius_m: 0.05, height_m: 0.05, reflectivity: 0.4}\n"),
              HasSubstr("tubes[0].inner_radius_m"));
}

TEST(ParseSceneTest, DropWithMaxBelowMinIsAnError) {
  EXPECT_THAT(ParseError("drops:\n  - {x_min_m: 1, x_max_m: 0.5, y_min_m: -1, y_max_m: 1, "
                         "depth_m: 0.2}\n"),
              HasSubstr("drops[0].x_max_m"));
}

TEST(ParseSceneTest, WedgeMustSayWhetherItIsDrivable) {
  EXPECT_THAT(ParseError("wedges:\n  - {x_m: 1, y_m: 0, length_m: 1, width_m: 0.5, "
                         "height_m: 0.1, reflectivity: 0.5}\n"),
              HasSubstr("wedges[0].drivable"));
}

TEST(ParseSceneTest, MissingFileIsAConfigError) {
  EXPECT_THROW(LoadSceneFile("/nonexistent/scene.yaml"), ConfigError);
}

TEST(ParseSceneTest, ReadsAnglesInDegreesAndNamesObjects) {
  const Scene s = ParseScene(
      "lying_cylinders:\n  - {name: pencil_case, x_m: 1, y_m: 0, radius_m: 0.03, "
      "length_m: 0.2, yaw_deg: 90, reflectivity: 0.05}\n",
      "t.yaml");
  ASSERT_EQ(s.spec().lying_cylinders.size(), 1u);
  EXPECT_NEAR(s.spec().lying_cylinders[0].yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(s.ObjectName(1), "pencil_case");
  EXPECT_EQ(s.ObjectName(kGroundId), "ground");
}

TEST(ParseSceneTest, EveryShippedSceneParses) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadSceneFile(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

// ---- Ray casting ----

TEST(SceneCastTest, HitsTheFrontFaceOfABoxAtItsRange) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.3, "
      "reflectivity: 0.9}\n");
  const RayHit hit = s->Cast({0.0, 0.0, 0.1}, kForward, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 0.9, 1e-9);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-12);
  EXPECT_EQ(hit.object_id, 1);
  EXPECT_DOUBLE_EQ(hit.surface.reflectivity, 0.9);
}

TEST(SceneCastTest, HitsAYawedBoxOnItsSlantedFace) {
  // Turned 45 deg, the box's near corner points at the robot, at x = 1 - 0.1 * sqrt(2).
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.3, "
      "yaw_deg: 45, reflectivity: 0.9}\n");
  const RayHit hit = s->Cast({0.0, 0.05, 0.1}, kForward, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.0 - 0.1 * std::sqrt(2.0) + 0.05, 1e-9);
  EXPECT_NEAR(hit.normal.x(), -std::sqrt(0.5), 1e-9);
}

TEST(SceneCastTest, PassesOverABoxLowerThanTheRay) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.15, "
      "reflectivity: 0.9}\n");
  EXPECT_FALSE(s->Cast({0.0, 0.0, 0.3}, kForward, 10.0).hit);
}

TEST(SceneCastTest, DoesNotSeeTheSolidItStartsIn) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.3, "
      "reflectivity: 0.9}\n");
  EXPECT_FALSE(s->Cast({1.0, 0.0, 0.1}, kForward, 10.0).hit);
}

TEST(SceneCastTest, ReturnsTheNearestOfTwoObjects) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.3, "
      "reflectivity: 0.9}\n"
      "walls:\n  - {x1_m: 2.0, y1_m: -1, x2_m: 2.0, y2_m: 1, height_m: 1, reflectivity: 0.6}\n");
  EXPECT_EQ(s->Cast({0.0, 0.0, 0.1}, kForward, 10.0).object_id, 1);
  EXPECT_EQ(s->Cast({0.0, 0.5, 0.1}, kForward, 10.0).object_id, 2);
}

TEST(SceneCastTest, HitsAWallOnItsNearSide) {
  const auto s = testing::SceneFromYaml(
      "walls:\n  - {x1_m: 2.0, y1_m: -1, x2_m: 2.0, y2_m: 1, height_m: 1, thickness_m: 0.1, "
      "reflectivity: 0.6}\n");
  EXPECT_NEAR(s->Cast({0.0, 0.0, 0.3}, kForward, 10.0).range_m, 1.95, 1e-9);
}

TEST(SceneCastTest, HitsTheFloorBelowAndNothingAbove) {
  const Scene s;
  const RayHit hit = s.Cast({0.3, 0.2, 0.36}, kDown, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 0.36, 1e-12);
  EXPECT_EQ(hit.object_id, kGroundId);
  EXPECT_NEAR(hit.normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(s.Cast({0.3, 0.2, 0.36}, Eigen::Vector3d(0, 0, 1), 10.0).hit);
}

TEST(SceneCastTest, RespectsTheMaximumRange) {
  const Scene s;
  EXPECT_FALSE(s.Cast({0.0, 0.0, 1.0}, kDown, 0.99).hit);
}

TEST(SceneCastTest, SeesTheLowerFloorOfADrop) {
  const auto s = testing::SceneFromYaml(
      "drops:\n  - {x_min_m: 1, x_max_m: 2, y_min_m: -1, y_max_m: 1, depth_m: 0.5}\n");
  const Eigen::Vector3d origin(0.5, 0.0, 1.0);
  const Eigen::Vector3d target(1.5, 0.0, -0.5);
  const RayHit hit = s->Cast(origin, (target - origin).normalized(), 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, (target - origin).norm(), 1e-9);
  EXPECT_NEAR(hit.point.z(), -0.5, 1e-9);
  EXPECT_NEAR(hit.normal.z(), 1.0, 1e-12);
}

TEST(SceneCastTest, HitsTheFarVerticalFaceOfADrop) {
  const auto s = testing::SceneFromYaml(
      "drops:\n  - {x_min_m: 1, x_max_m: 2, y_min_m: -1, y_max_m: 1, depth_m: 0.5}\n");
  const Eigen::Vector3d origin(0.5, 0.0, 1.0);
  const Eigen::Vector3d target(2.0, 0.0, -0.25);  // on the far face, between the two levels
  const RayHit hit = s->Cast(origin, (target - origin).normalized(), 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, (target - origin).norm(), 1e-9);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-12);
}

TEST(SceneCastTest, DeepestOfOverlappingDropsWins) {
  const auto s = testing::SceneFromYaml(
      "drops:\n"
      "  - {x_min_m: 1, x_max_m: 3, y_min_m: -1, y_max_m: 1, depth_m: 0.2}\n"
      "  - {x_min_m: 2, x_max_m: 3, y_min_m: -1, y_max_m: 1, depth_m: 0.4}\n");
  EXPECT_NEAR(s->Cast({1.5, 0.0, 1.0}, kDown, 10.0).point.z(), -0.2, 1e-12);
  EXPECT_NEAR(s->Cast({2.5, 0.0, 1.0}, kDown, 10.0).point.z(), -0.4, 1e-12);
  EXPECT_NEAR(s->Cast({3.5, 0.0, 1.0}, kDown, 10.0).point.z(), 0.0, 1e-12);
}

TEST(SceneCastTest, SeesTheInsideWallOfATube) {
  const auto s = testing::SceneFromYaml(
      "tubes:\n  - {x_m: 1, y_m: 0, outer_radius_m: 0.05, inner_radius_m: 0.04, "
      "height_m: 0.1, reflectivity: 0.4}\n");
  // From above the axis, down past the rim onto the far inner wall.
  const Eigen::Vector3d origin(1.0, 0.0, 0.3);
  const Eigen::Vector3d target(1.04, 0.0, 0.05);
  const RayHit hit = s->Cast(origin, (target - origin).normalized(), 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, (target - origin).norm(), 1e-9);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-9);  // the inner wall faces the axis
  EXPECT_EQ(hit.object_id, 1);
}

TEST(SceneCastTest, SeesTheFloorThroughATube) {
  const auto s = testing::SceneFromYaml(
      "tubes:\n  - {x_m: 1, y_m: 0, outer_radius_m: 0.05, inner_radius_m: 0.04, "
      "height_m: 0.1, reflectivity: 0.4}\n");
  const RayHit hit = s->Cast({1.0, 0.0, 0.3}, kDown, 10.0);
  EXPECT_EQ(hit.object_id, kGroundId);
  EXPECT_NEAR(hit.range_m, 0.3, 1e-12);
  EXPECT_NEAR(s->Cast({1.045, 0.0, 0.3}, kDown, 10.0).range_m, 0.2, 1e-12);    // the rim
  EXPECT_NEAR(s->Cast({0.8, 0.0, 0.02}, kForward, 10.0).range_m, 0.15, 1e-9);  // outside
}

TEST(SceneCastTest, HitsAnUprightCylinderOnItsSide) {
  const auto s = testing::SceneFromYaml(
      "cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.039, height_m: 0.08, reflectivity: 0.3}\n");
  EXPECT_NEAR(s->Cast({0.0, 0.0, 0.05}, kForward, 10.0).range_m, 1.0 - 0.039, 1e-9);
  EXPECT_NEAR(s->Cast({1.0, 0.0, 0.3}, kDown, 10.0).range_m, 0.3 - 0.08, 1e-12);
}

TEST(SceneCastTest, HitsALyingCylinderOnItsSideAndTop) {
  const auto s = testing::SceneFromYaml(
      "lying_cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.0305, length_m: 0.2, yaw_deg: 90, "
      "reflectivity: 0.05}\n");
  const RayHit side = s->Cast({0.0, 0.05, 0.0305}, kForward, 10.0);
  EXPECT_NEAR(side.range_m, 1.0 - 0.0305, 1e-9);
  EXPECT_NEAR(side.normal.x(), -1.0, 1e-9);
  EXPECT_NEAR(s->Cast({1.0, 0.0, 0.3}, kDown, 10.0).range_m, 0.3 - 0.061, 1e-9);
  // Beyond its end (|y| > 0.1) the ray reaches the floor.
  EXPECT_EQ(s->Cast({1.0, 0.12, 0.3}, kDown, 10.0).object_id, kGroundId);
}

TEST(SceneCastTest, HitsTheEndCapOfALyingCylinder) {
  const auto s = testing::SceneFromYaml(
      "lying_cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.0305, length_m: 0.2, yaw_deg: 0, "
      "reflectivity: 0.05}\n");
  const RayHit hit = s->Cast({0.0, 0.0, 0.03}, kForward, 10.0);
  EXPECT_NEAR(hit.range_m, 0.9, 1e-9);
  EXPECT_NEAR(hit.normal.x(), -1.0, 1e-12);
}

TEST(SceneCastTest, HitsTheSlopeOfAWedge) {
  const auto s = testing::SceneFromYaml(
      "wedges:\n  - {x_m: 1, y_m: 0, yaw_deg: 0, length_m: 1, width_m: 0.5, height_m: 0.2, "
      "drivable: true, reflectivity: 0.5}\n");
  const RayHit hit = s->Cast({1.5, 0.0, 1.0}, kDown, 10.0);
  EXPECT_NEAR(hit.range_m, 0.9, 1e-9);
  EXPECT_NEAR(hit.normal.x(), -0.2 / std::hypot(0.2, 1.0), 1e-9);
  // From behind, the vertical face at the high end.
  const RayHit back = s->Cast({3.0, 0.0, 0.1}, -kForward, 10.0);
  EXPECT_NEAR(back.range_m, 1.0, 1e-9);
  EXPECT_NEAR(back.normal.x(), 1.0, 1e-12);
}

// ---- Materials ----

TEST(ParseSceneTest, ReadsMaterials) {
  const Scene s = ParseScene(
      "cylinders:\n"
      "  - {name: cup, x_m: 1, y_m: 0, radius_m: 0.04, height_m: 0.08, reflectivity: 0.12,\n"
      "     material: semi_transparent, transmittance: 0.7}\n"
      "  - {name: tin, x_m: 2, y_m: 0, radius_m: 0.1, height_m: 0.1, reflectivity: 0.05,\n"
      "     material: specular, specular_reflectance: 0.8}\n"
      "  - {name: cap, x_m: 3, y_m: 0, z_m: 0.19, radius_m: 0.01, height_m: 0.02,\n"
      "     reflectivity: 0.4}\n"
      "lying_cylinders:\n"
      "  - {x_m: 1, y_m: 1, radius_m: 0.03, length_m: 0.2, material: black, reflectivity: 0.15}\n",
      "t.yaml");
  const std::vector<Cylinder>& c = s.spec().cylinders;
  EXPECT_EQ(c[0].surface.material, Material::kSemiTransparent);
  EXPECT_DOUBLE_EQ(c[0].surface.transmittance, 0.7);
  EXPECT_EQ(c[1].surface.material, Material::kSpecular);
  EXPECT_DOUBLE_EQ(c[1].surface.specular_reflectance, 0.8);
  EXPECT_EQ(c[2].surface.material, Material::kLambertian);
  EXPECT_DOUBLE_EQ(c[2].z_m, 0.19);
  EXPECT_EQ(s.spec().lying_cylinders[0].surface.material, Material::kBlack);
}

TEST(ParseSceneTest, TransmittanceOnAnOpaqueMaterialIsAnError) {
  EXPECT_THAT(ParseError("boxes:\n  - {x_m: 1, y_m: 0, size_x_m: 0.1, size_y_m: 0.1, "
                         "height_m: 0.1, reflectivity: 0.5, transmittance: 0.5}\n"),
              AllOf(HasSubstr("boxes[0].transmittance"), HasSubstr("only semi_transparent")));
}

TEST(ParseSceneTest, TransmissiveMaterialNeedsItsTransmittance) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.1, height_m: 0.1, "
                         "reflectivity: 0.05, material: transparent}\n"),
              HasSubstr("cylinders[0].transmittance"));
}

TEST(ParseSceneTest, BlackMaterialMustBeDark) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.1, height_m: 0.1, "
                         "reflectivity: 0.5, material: black}\n"),
              AllOf(HasSubstr("cylinders[0].material"), HasSubstr("at most 0.2")));
}

TEST(ParseSceneTest, TransparentMaterialPassesMostLight) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.1, height_m: 0.1, "
                         "reflectivity: 0.05, material: transparent, transmittance: 0.3}\n"),
              HasSubstr("semi_transparent"));
}

TEST(ParseSceneTest, ReflectivityAndTransmittanceCannotExceedOne) {
  EXPECT_THAT(ParseError("cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.1, height_m: 0.1, "
                         "reflectivity: 0.5, material: semi_transparent, transmittance: 0.6}\n"),
              HasSubstr("exceeds 1"));
}

TEST(ParseSceneTest, TubesCannotBeTransmissive) {
  EXPECT_THAT(ParseError("tubes:\n  - {x_m: 1, y_m: 0, outer_radius_m: 0.05, inner_radius_m: "
                         "0.04, height_m: 0.05, reflectivity: 0.1, material: semi_transparent, "
                         "transmittance: 0.5}\n"),
              HasSubstr("tubes cannot be transmissive"));
}

TEST(SceneCastTest, ReportsWhereTheRayLeavesABox) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1.0, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.3, "
      "reflectivity: 0.1, material: semi_transparent, transmittance: 0.8}\n");
  const RayHit hit = s->Cast({0.0, 0.0, 0.1}, kForward, 10.0);
  EXPECT_NEAR(hit.range_m, 0.9, 1e-9);
  EXPECT_NEAR(hit.exit_range_m, 1.1, 1e-9);
  EXPECT_NEAR(hit.exit_normal.x(), 1.0, 1e-12);
  EXPECT_EQ(hit.surface.material, Material::kSemiTransparent);
}

TEST(SceneCastTest, ReportsWhereTheRayLeavesACylinderThroughItsBottom) {
  const auto s = testing::SceneFromYaml(
      "cylinders:\n  - {x_m: 1.0, y_m: 0, radius_m: 0.1, height_m: 0.2, reflectivity: 0.03, "
      "material: transparent, transmittance: 0.9}\n");
  // Down at 45 deg through the side at z = 0.1 and out through the bottom at z = 0.
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.0, -1.0).normalized();
  const RayHit hit = s->Cast({0.0, 0.0, 1.0}, dir, 10.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 0.9 * std::sqrt(2.0), 1e-9);       // the side at x = 0.9, z = 0.1
  EXPECT_NEAR(hit.exit_range_m, 1.0 * std::sqrt(2.0), 1e-9);  // the bottom at x = 1.0
  EXPECT_NEAR(hit.exit_normal.z(), -1.0, 1e-12);
}

TEST(SceneCastTest, CylinderMayStartAboveTheFloor) {
  const auto s = testing::SceneFromYaml(
      "cylinders:\n  - {x_m: 1.0, y_m: 0, z_m: 0.2, radius_m: 0.1, height_m: 0.1, "
      "reflectivity: 0.5}\n");
  EXPECT_FALSE(s->Cast({0.0, 0.0, 0.1}, kForward, 10.0).hit);
  EXPECT_NEAR(s->Cast({0.0, 0.0, 0.25}, kForward, 10.0).range_m, 0.9, 1e-9);
  EXPECT_NEAR(s->HazardHeightAt(1.0, 0.0), 0.3, 1e-12);
}

TEST(SceneTest, PlaneFacesOfSpecularSolidsAreMirrors) {
  const auto s = testing::SceneFromYaml(
      "walls:\n  - {x1_m: 1, y1_m: -1, x2_m: 1, y2_m: 1, height_m: 1, reflectivity: 0.6, "
      "material: specular, specular_reflectance: 0.2}\n"
      "  - {x1_m: 2, y1_m: -1, x2_m: 2, y2_m: 1, height_m: 1, reflectivity: 0.6}\n");
  ASSERT_EQ(s->mirror_faces().size(), 6u);  // the six faces of the glossy wall only
  const MirrorFace* front = nullptr;
  for (const MirrorFace& f : s->mirror_faces()) {
    if (f.normal.x() < -0.5) front = &f;
  }
  ASSERT_NE(front, nullptr);
  EXPECT_NEAR(front->offset, -0.95, 1e-9);  // the face x = 0.95, outward normal -x
  EXPECT_DOUBLE_EQ(front->reflectance, 0.2);
  EXPECT_TRUE(front->Contains({0.95, 0.5, 0.5}));
  EXPECT_FALSE(front->Contains({0.95, 1.5, 0.5}));
  EXPECT_FALSE(front->Contains({0.95, 0.5, 1.5}));
}

// ---- Height map for ground truth ----

TEST(SceneHeightTest, HazardHeightIsObjectTopDropDepthOrZero) {
  const auto s = testing::SceneFromYaml(
      "boxes:\n  - {x_m: 1, y_m: 0, size_x_m: 0.2, size_y_m: 0.2, height_m: 0.15, "
      "reflectivity: 0.9}\n"
      "drops:\n  - {x_min_m: 2, x_max_m: 3, y_min_m: -1, y_max_m: 1, depth_m: 0.18}\n"
      "wedges:\n"
      "  - {x_m: 4, y_m: 0, length_m: 1, width_m: 0.5, height_m: 0.2, drivable: true, "
      "reflectivity: 0.5}\n"
      "  - {x_m: 4, y_m: 2, length_m: 1, width_m: 0.5, height_m: 0.2, drivable: false, "
      "reflectivity: 0.5}\n");
  EXPECT_DOUBLE_EQ(s->HazardHeightAt(1.0, 0.05), 0.15);
  EXPECT_DOUBLE_EQ(s->HazardHeightAt(2.5, 0.0), -0.18);
  EXPECT_DOUBLE_EQ(s->HazardHeightAt(4.5, 0.0), 0.0);    // drivable ramp
  EXPECT_NEAR(s->HazardHeightAt(4.5, 2.0), 0.1, 1e-12);  // ramp that is not
  EXPECT_DOUBLE_EQ(s->HazardHeightAt(0.5, 0.5), 0.0);    // free floor
}

TEST(SceneHeightTest, LyingCylinderIsHighestOnItsAxis) {
  const auto s = testing::SceneFromYaml(
      "lying_cylinders:\n  - {x_m: 1, y_m: 0, radius_m: 0.03, length_m: 0.2, yaw_deg: 90, "
      "reflectivity: 0.05}\n");
  EXPECT_NEAR(s->HazardHeightAt(1.0, 0.0), 0.06, 1e-12);
  EXPECT_NEAR(s->HazardHeightAt(1.015, 0.0), 0.03 + std::sqrt(0.03 * 0.03 - 0.015 * 0.015), 1e-12);
  EXPECT_DOUBLE_EQ(s->HazardHeightAt(1.04, 0.0), 0.0);
}

}  // namespace
}  // namespace tofguard::hw
