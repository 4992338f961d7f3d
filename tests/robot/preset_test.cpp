// Presets: the thesis's parameter sets under the robot config, overridable in the config and
// with --set.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "robot/config_file.h"
#include "robot/embedded_config.h"
#include "tests/error_of.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

using nodes::FloorMethod;

TEST(PresetTest, TheThesisSetsAreBuiltIn) {
  EXPECT_THAT(PresetNames(), testing::IsSupersetOf({"A", "B", "C", "drive"}));
}

TEST(PresetTest, TheDefaultRobotRunsTheSafePresetOnSlope) {
  const RobotConfig c = LoadRobotConfig("");
  EXPECT_EQ(c.preset, "safe");
  // Everything `slope` sets, through safe's `base`, and what safe adds on top of it.
  const RobotConfig slope = LoadRobotConfig("", {"preset=slope"});
  for (FloorMethod m : c.processing.floor_method) EXPECT_EQ(m, FloorMethod::kSlope);
  EXPECT_DOUBLE_EQ(c.processing.floor.threshold, slope.processing.floor.threshold);
  EXPECT_EQ(c.processing.temporal.confirm_cycles, 2);
  EXPECT_FALSE(slope.processing.hidden_obstacles.enabled());
  EXPECT_DOUBLE_EQ(c.processing.hidden_obstacles.amplitude_below, 0.8);
  EXPECT_DOUBLE_EQ(c.processing.hidden_obstacles.unreliable_short, 0.2);
  EXPECT_DOUBLE_EQ(c.processing.uncertainty.threshold_m, 0.4);
  EXPECT_EQ(c.floor_calibration.frames, 15);
  for (const CameraConfig& cam : c.cameras) EXPECT_DOUBLE_EQ(cam.integration_s, 450e-6);
}

TEST(PresetTest, APresetStandsOnItsBaseAndALoopIsRefused) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "tofguard_preset_test_base.yaml").string();
  std::ofstream(path) << "description: B's window on A\nbase: A\nprocessing:\n"
                         "  floor: {threshold: 0.03}\n";
  const RobotConfig c = LoadRobotConfig("", {"preset=" + path});
  EXPECT_DOUBLE_EQ(c.processing.floor.threshold, 0.03) << "the preset over its base";
  for (FloorMethod m : c.processing.floor_method) EXPECT_EQ(m, FloorMethod::kCalibrated);
  for (const CameraConfig& cam : c.cameras) EXPECT_DOUBLE_EQ(cam.integration_s, 450e-6);
  EXPECT_DOUBLE_EQ(
      LoadRobotConfig("", {"preset=" + path, "floor.threshold=0.04"}).processing.floor.threshold,
      0.04)
      << "--set over both";
  std::ofstream(path) << "description: loop\nbase: " << path << "\n";
  EXPECT_THAT(ErrorOf([&] { LoadRobotConfig("", {"preset=" + path}); }),
              AllOf(HasSubstr(path + ": base preset"), HasSubstr("(a loop?)")));
  std::ofstream(path) << "description: typo\nbase: Z\n";
  EXPECT_THAT(ErrorOf([&] { LoadRobotConfig("", {"preset=" + path}); }),
              HasSubstr("preset 'Z' is not known"));
  std::filesystem::remove(path);
}

TEST(PresetTest, SetBSetsTheLongIntegrationAndTheNarrowWindow) {
  const RobotConfig c = LoadRobotConfig("", {"preset=B"});
  EXPECT_EQ(c.preset, "B");
  for (const CameraConfig& cam : c.cameras) EXPECT_DOUBLE_EQ(cam.integration_s, 1500e-6);
  EXPECT_DOUBLE_EQ(c.processing.floor.threshold, 0.03);
  for (FloorMethod m : c.processing.floor_method) EXPECT_EQ(m, FloorMethod::kCalibrated);
  // What the preset does not set keeps the robot's value.
  EXPECT_DOUBLE_EQ(c.processing.merge.laser_blocked_range_m, 0.05);
}

TEST(PresetTest, SetCIsTheRansacPlaneWithTheThesisBand) {
  const RobotConfig c = LoadRobotConfig("", {"preset=C"});
  for (FloorMethod m : c.processing.floor_method) EXPECT_EQ(m, FloorMethod::kRansac);
  for (const CameraConfig& cam : c.cameras) EXPECT_DOUBLE_EQ(cam.integration_s, 1500e-6);
  EXPECT_DOUBLE_EQ(c.processing.uncertainty.threshold_m, 0.25);
  EXPECT_DOUBLE_EQ(c.processing.ransac.inlier_distance_m, 0.01);
  EXPECT_EQ(c.processing.ransac.max_iterations, 50);
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.ransac.max_iterations=0"}); }),
              HasSubstr("processing.floor.ransac.max_iterations: value 0 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.ransac.msac=maybe"}); }),
              HasSubstr("processing.floor.ransac.msac"));
}

TEST(PresetTest, TheSlopePresetIsSetAWithTheSlopeTestAndTwoCycleConfirmation) {
  const RobotConfig c = LoadRobotConfig("", {"preset=slope"});
  for (FloorMethod m : c.processing.floor_method) EXPECT_EQ(m, FloorMethod::kSlope);
  // A 5 % window widened to 6 sd of the floor noise, after the frame's offset (up to 3 cm).
  EXPECT_DOUBLE_EQ(c.processing.floor.threshold, 0.05);
  EXPECT_DOUBLE_EQ(c.processing.floor.noise_sigmas, 6.0);
  EXPECT_DOUBLE_EQ(c.processing.floor.frame_offset_max_m, 0.03);
  EXPECT_DOUBLE_EQ(c.processing.floor.unreliable_negative_threshold, 0.25);
  EXPECT_TRUE(c.processing.floor.extrapolate_reference);
  // Pixels darker than 0.6 or brighter than 3 times their floor's amplitude corrected beyond
  // that; the card is there.
  EXPECT_DOUBLE_EQ(c.processing.floor.amplitude_correction_below, 0.6);
  EXPECT_DOUBLE_EQ(c.processing.floor.amplitude_correction_above, 3.0);
  EXPECT_GT(c.floor_calibration.card_reflectivity, 0.0);
  // Obstacle pixels twice as bright as their floor projected at their calibrated range, less
  // 4 cm.
  EXPECT_DOUBLE_EQ(c.processing.projection.range_correction_above, 2.0);
  EXPECT_DOUBLE_EQ(c.processing.projection.range_correction_margin_m, 0.04);
  EXPECT_DOUBLE_EQ(c.processing.slope.max_incline_deg, 12.0);
  EXPECT_DOUBLE_EQ(c.processing.slope.plane_threshold, 0.08);
  // Planes of 3 % support, bare below 5 %, at least 15 cm across.
  EXPECT_DOUBLE_EQ(c.processing.slope.min_support, 0.03);
  EXPECT_DOUBLE_EQ(c.processing.slope.support_to_carry, 0.05);
  EXPECT_DOUBLE_EQ(c.processing.slope.max_above_share, 0.1);
  EXPECT_DOUBLE_EQ(c.processing.slope.min_width_m, 0.15);
  // The flying-pixel filter is there, off (the preset says why); obstacles need 2 cycles.
  EXPECT_FALSE(c.processing.flying_pixels.enabled);
  EXPECT_EQ(c.processing.temporal.confirm_cycles, 2);
  for (const CameraConfig& cam : c.cameras) EXPECT_DOUBLE_EQ(cam.integration_s, 450e-6);
  // The thesis's sets keep the memoryless chain of the thesis.
  for (const char* thesis : {"A", "B", "C", "drive"}) {
    const RobotConfig t = LoadRobotConfig("", {std::string("preset=") + thesis});
    EXPECT_FALSE(t.processing.flying_pixels.enabled) << thesis;
    EXPECT_EQ(t.processing.temporal.confirm_cycles, 1) << thesis;
    EXPECT_EQ(t.processing.floor.noise_sigmas, 0.0) << thesis;
    EXPECT_EQ(t.processing.floor.frame_offset_max_m, 0.0) << thesis;
    EXPECT_DOUBLE_EQ(t.processing.floor.unreliable_negative_threshold, 0.2) << thesis;
    EXPECT_FALSE(t.processing.floor.extrapolate_reference) << thesis;
    EXPECT_EQ(t.processing.floor.amplitude_correction_below, 0.0) << thesis;
    EXPECT_EQ(t.processing.floor.amplitude_correction_above, 0.0) << thesis;
    EXPECT_EQ(t.processing.projection.range_correction_above, 0.0) << thesis;
  }
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.noise_sigmas=-1"}); }),
              HasSubstr("processing.floor.noise_sigmas"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.frame_offset_max_m=1"}); }),
              HasSubstr("processing.floor.frame_offset_max_m"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.extrapolate_reference=2"}); }),
              HasSubstr("processing.floor.extrapolate_reference"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.amplitude_correction_below=1.5"}); }),
              HasSubstr("processing.floor.amplitude_correction_below: value 1.5 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.amplitude_correction_above=0.5"}); }),
              HasSubstr("processing.floor.amplitude_correction_above: must be 0 (off)"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"projection.range_correction_above=0.5"}); }),
              HasSubstr("processing.projection.range_correction_above: must be 0 (off)"));
  EXPECT_THAT(
      ErrorOf([] { LoadRobotConfig("", {"projection.range_correction_margin_m=-0.01"}); }),
      HasSubstr("processing.projection.range_correction_margin_m: value -0.01 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor_calibration.card_reflectivity=-0.1"}); }),
              HasSubstr("floor_calibration.card_reflectivity"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.slope.max_incline_deg=80"}); }),
              HasSubstr("processing.floor.slope.max_incline_deg: value 80 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.slope.min_width_m=-1"}); }),
              HasSubstr("processing.floor.slope.min_width_m: value -1 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.slope.support_to_carry=0"}); }),
              HasSubstr("processing.floor.slope.support_to_carry: value 0 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.slope.max_above_share=-0.5"}); }),
              HasSubstr("processing.floor.slope.max_above_share: value -0.5 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"temporal.confirm_cycles=9"}); }),
              HasSubstr("processing.temporal.confirm_cycles: value 9 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"flying_pixels.jump_fraction=0"}); }),
              HasSubstr("processing.flying_pixels.jump_fraction: value 0 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.slope.incline=5"}); }),
              HasSubstr("incline"));
}

TEST(PresetTest, HiddenObstaclesAreOffInEveryPresetAndTheirKeysAreChecked) {
  for (const char* preset : {"A", "B", "C", "drive", "slope"}) {
    const RobotConfig c = LoadRobotConfig("", {std::string("preset=") + preset});
    EXPECT_FALSE(c.processing.hidden_obstacles.enabled()) << preset;
  }
  const RobotConfig on =
      LoadRobotConfig("", {"preset=slope", "hidden_obstacles.amplitude_below=0.8",
                           "hidden_obstacles.unreliable_short=0.15"});
  EXPECT_DOUBLE_EQ(on.processing.hidden_obstacles.amplitude_below, 0.8);
  EXPECT_DOUBLE_EQ(on.processing.hidden_obstacles.unreliable_short, 0.15);
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"hidden_obstacles.amplitude_below=1"}); }),
              HasSubstr("processing.hidden_obstacles.amplitude_below: value 1 is out of range"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"hidden_obstacles.unreliable_short=0.9"}); }),
              HasSubstr("processing.hidden_obstacles.unreliable_short: value 0.9 is out of range"));
}

TEST(PresetTest, TheRobotConfigAndSetOverrideThePreset) {
  const std::string robot =
      std::string(kDefaultRobotYaml) + "\n# appended\n";  // default robot, preset A
  std::string text = robot;
  const std::string processing = "processing:";
  text.replace(text.find(processing), processing.size(),
               "processing:\n  uncertainty: {threshold_m: 0.3}");
  const RobotConfig in_file = ParseRobotConfig(text, "robot.yaml", {"preset=B"});
  EXPECT_DOUBLE_EQ(in_file.processing.uncertainty.threshold_m, 0.3) << "the file wins";
  EXPECT_DOUBLE_EQ(in_file.processing.floor.threshold, 0.03) << "the preset fills the rest";
  const RobotConfig with_set =
      ParseRobotConfig(text, "robot.yaml", {"preset=B", "floor.threshold=0.05"});
  EXPECT_DOUBLE_EQ(with_set.processing.floor.threshold, 0.05) << "--set wins over both";
  const RobotConfig camera_set =
      ParseRobotConfig(text, "robot.yaml", {"preset=B", "cameras[0].integration_us=800"});
  EXPECT_DOUBLE_EQ(camera_set.cameras[0].integration_s, 800e-6);
  EXPECT_DOUBLE_EQ(camera_set.cameras[1].integration_s, 1500e-6);
}

TEST(PresetTest, AFloorMethodPerCamera) {
  const RobotConfig c = LoadRobotConfig("", {"floor.method=[simple, calibrated]"});
  EXPECT_EQ(c.processing.floor_method[0], FloorMethod::kSimple);
  EXPECT_EQ(c.processing.floor_method[1], FloorMethod::kCalibrated);
  const RobotConfig back = ParseRobotConfig(RobotConfigYaml(c), "printed.yaml");
  EXPECT_EQ(back.processing.floor_method, c.processing.floor_method);
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.method=[simple]"}); }),
              HasSubstr("processing.floor.method: expected one name or a list of 2"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"floor.method=magic"}); }),
              HasSubstr("'magic' is not one of: simple, calibrated, ransac, slope"));
}

// The minimum object height is a camera's: set per camera, and refused where the window it
// makes is not one floor.threshold allows (0.5 % to 50 % of the camera's height).
TEST(PresetTest, TheMinimumObjectHeightIsPerCameraWithinItsHeight) {
  const RobotConfig c = LoadRobotConfig("", {"cameras[1].min_object_height_m=0.05"});
  EXPECT_DOUBLE_EQ(c.cameras[0].min_object_height_m, 0.0) << "none: the floor window";
  EXPECT_DOUBLE_EQ(c.cameras[1].min_object_height_m, 0.05);
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"cameras[0].min_object_height_m=0.3"}); }),
              HasSubstr("cameras[0].min_object_height_m: must lie within 0.5 % and 50 % of the "
                        "camera's mount height"));
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"cameras[1].min_object_height_m=-0.01"}); }),
              HasSubstr("cameras[1].min_object_height_m: value -0.01 is out of range"));
}

TEST(PresetTest, AnUnknownPresetListsTheKnownOnes) {
  EXPECT_THAT(ErrorOf([] { LoadRobotConfig("", {"preset=Z"}); }),
              AllOf(HasSubstr("preset 'Z' is not known"), HasSubstr("A, B")));
}

TEST(PresetTest, AMistakeInAPresetFileIsReportedAgainstThatFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "tofguard_preset_test_bad.yaml").string();
  std::ofstream(path) << "description: bad\nprocessing:\n  floor: {treshold: 0.05}\n";
  EXPECT_THAT(ErrorOf([&] { LoadRobotConfig("", {"preset=" + path}); }),
              AllOf(HasSubstr(path + ":3"), HasSubstr("processing.floor.treshold"),
                    HasSubstr("unknown key")));
  std::ofstream(path) << "description: good\nintegration_us: 900\n";
  const RobotConfig c = LoadRobotConfig("", {"preset=" + path});
  EXPECT_DOUBLE_EQ(c.cameras[0].integration_s, 900e-6);
  std::filesystem::remove(path);
}

TEST(PresetTest, ThePrintedConfigOfAPresetLoadsBackToTheSameOptions) {
  for (const std::string& preset : PresetNames()) {
    const RobotConfig c = LoadRobotConfig("", {"preset=" + preset});
    const std::string text = RobotConfigYaml(c);
    EXPECT_EQ(RobotConfigYaml(ParseRobotConfig(text, "printed.yaml")), text) << preset;
  }
}

}  // namespace
}  // namespace tofguard::robot
