// The controls' preset comparison: which options differ from the selected preset, and resetting
// them gives back exactly the preset's values.
#include "monitor/preset_options.h"

#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/config_file.h"

namespace tofguard::monitor {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const engine::RobotConfig& Robot() {
  static const engine::RobotConfig robot = robot::LoadRobotConfig("");
  return robot;
}

TEST(PresetOptionsTest, APresetGivesTheThesisSetsOptions) {
  const engine::ProcessingOptions b = PresetRobot(Robot(), "B").processing;
  EXPECT_DOUBLE_EQ(b.floor.threshold, 0.03);
  EXPECT_DOUBLE_EQ(b.uncertainty.threshold_m, 0.4);
  EXPECT_EQ(b.floor_method[0], nodes::FloorMethod::kCalibrated);
  const engine::ProcessingOptions c = PresetRobot(Robot(), "C").processing;
  EXPECT_EQ(c.floor_method[1], nodes::FloorMethod::kRansac);
  EXPECT_DOUBLE_EQ(c.ransac.inlier_distance_m, 0.01);
  EXPECT_EQ(c.ransac.max_iterations, 50);
  EXPECT_DOUBLE_EQ(c.uncertainty.threshold_m, 0.25);
}

TEST(PresetOptionsTest, TheRobotsOwnProcessingOptionsDoNotLeakIntoThePreset) {
  engine::RobotConfig robot = Robot();
  robot.processing.floor.threshold = 0.2;
  robot.processing.speed.detection_distance_m = 0.6;
  const engine::ProcessingOptions a = PresetRobot(robot, "A").processing;
  EXPECT_DOUBLE_EQ(a.floor.threshold, 0.07);
  EXPECT_DOUBLE_EQ(a.speed.detection_distance_m,
                   nodes::SpeedGovernorOptions{}.detection_distance_m);
}

TEST(PresetOptionsTest, OnlyTheChangedOptionsDiffer) {
  const engine::ProcessingOptions preset = PresetRobot(Robot(), "B").processing;
  engine::ProcessingOptions edit = preset;
  EXPECT_THAT(DifferingOptions(edit, preset), IsEmpty());
  edit.floor.threshold = 0.05;
  edit.floor_method[1] = nodes::FloorMethod::kRansac;
  EXPECT_THAT(DifferingOptions(edit, preset), ElementsAre("floor.method[1]", "floor.threshold"));
  EXPECT_TRUE(Differs("floor.threshold", edit, preset));
  EXPECT_FALSE(Differs("floor.method[0]", edit, preset));
}

TEST(PresetOptionsTest, PresetsAAndBDifferInTheFloorWindowOnlyAmongTheLiveOptions) {
  EXPECT_THAT(
      DifferingOptions(PresetRobot(Robot(), "A").processing, PresetRobot(Robot(), "B").processing),
      ElementsAre("floor.threshold"));
}

TEST(PresetOptionsTest, ResetRestoresExactlyThePresetsValue) {
  const engine::ProcessingOptions preset = PresetRobot(Robot(), "C").processing;
  engine::ProcessingOptions edit = preset;
  edit.ransac.inlier_distance_m = 0.0123456;
  edit.uncertainty.threshold_m = 0.31;
  ResetOption("floor.ransac.inlier_distance_m", preset, &edit);
  EXPECT_EQ(edit.ransac.inlier_distance_m, preset.ransac.inlier_distance_m);
  EXPECT_THAT(DifferingOptions(edit, preset), ElementsAre("uncertainty.threshold_m"));
  edit.merge.laser_blocked_range_m = 0.01;  // not a live option: reset all restores it too
  ResetAll(preset, &edit);
  EXPECT_THAT(DifferingOptions(edit, preset), IsEmpty());
  EXPECT_EQ(edit.merge.laser_blocked_range_m, preset.merge.laser_blocked_range_m);
  EXPECT_EQ(edit.uncertainty.threshold_m, preset.uncertainty.threshold_m);
}

TEST(PresetOptionsTest, EveryLiveOptionCanBeReset) {
  const engine::ProcessingOptions preset = PresetRobot(Robot(), "A").processing;
  for (const std::string& key : LiveOptionKeys()) {
    engine::ProcessingOptions edit = preset;
    EXPECT_NO_THROW(ResetOption(key, preset, &edit)) << key;
  }
  engine::ProcessingOptions edit = preset;
  EXPECT_THROW(ResetOption("floor.nonsense", preset, &edit), std::invalid_argument);
}

TEST(PresetOptionsTest, TheControlsShowEveryProcessingOptionWithItsHelpAndRange) {
  engine::RobotConfig robot = Robot();
  const std::vector<OptionField> fields = ListOptions(robot.processing);
  const std::vector<OptionControl> controls = ProcessingControls(robot, &robot.processing);
  ASSERT_EQ(controls.size(), fields.size());
  EXPECT_EQ(LiveOptionKeys().size(), fields.size());
  for (size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(controls[i].field.key, fields[i].key);
    EXPECT_EQ(controls[i].field.key, LiveOptionKeys()[i]);
    EXPECT_THAT(controls[i].tooltip, HasSubstr(fields[i].help));
  }
  const auto find = [&](const std::string& key) {
    for (const OptionControl& c : controls) {
      if (c.field.key == key) return c;
    }
    ADD_FAILURE() << key;
    return OptionControl{};
  };
  EXPECT_EQ(find("floor.method[1]").label, "method " + robot.cameras[1].name);
  EXPECT_EQ(find("floor.ransac.max_tilt_deg").section, "floor");
  EXPECT_THAT(find("merge.laser_blocked_range_m").tooltip, HasSubstr("[0.01, 1] m"));
  // A control changes the options it was made from.
  find("uncertainty.threshold_m").field.Set(0.3);
  EXPECT_DOUBLE_EQ(robot.processing.uncertainty.threshold_m, 0.3);
}

TEST(PresetOptionsTest, AnUnknownPresetIsAnErrorNamingTheKnownOnes) {
  try {
    PresetRobot(Robot(), "Z");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'Z'"));
    EXPECT_THAT(e.what(), HasSubstr("A, B, C"));
  }
}

}  // namespace
}  // namespace tofguard::monitor
