#include "engine/config.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/config_file.h"
#include "robot/embedded_config.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseRobotConfig(yaml, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The embedded default with one line replaced.
std::string DefaultWith(const std::string& from, const std::string& to) {
  std::string text = kDefaultRobotYaml;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ConfigTest, EmbeddedDefaultReproducesTheThesisMount) {
  const RobotConfig c = LoadRobotConfig("");
  EXPECT_DOUBLE_EQ(c.rate_hz, 10.0);
  ASSERT_EQ(c.cameras.size(), 2u);
  for (const CameraConfig& cam : c.cameras) {
    EXPECT_EQ(cam.intrinsics.width, 64);
    EXPECT_EQ(cam.intrinsics.height, 48);
    EXPECT_EQ(cam.intrinsics.rotation_deg, 90);
    EXPECT_NEAR(cam.mount.pitch_rad, 45.0 * M_PI / 180.0, 1e-12);
  }
  EXPECT_GT(c.cameras[0].mount.y_m, 0.0) << "camera A on the left";
  EXPECT_GT(c.cameras[0].mount.yaw_rad, 0.0) << "turned outwards";
  EXPECT_LT(c.cameras[1].mount.yaw_rad, 0.0);
  EXPECT_EQ(c.laser.beams, 361);
  EXPECT_NEAR(c.laser.BeamAngle(0), -M_PI / 2, 1e-12);
  EXPECT_NEAR(c.laser.BeamAngle(360), M_PI / 2, 1e-9);
}

TEST(ConfigTest, UnknownKeyNamesFileLineAndKey) {
  const std::string error =
      ErrorOf(DefaultWith("    modulation_mhz: 20\n", "    modulation_mhertz: 20\n"));
  EXPECT_THAT(error, AllOf(HasSubstr("robot.yaml:"), HasSubstr("cameras[0].modulation_mhertz"),
                           HasSubstr("unknown key")));
}

TEST(ConfigTest, WrongTypeNamesTheKey) {
  const std::string error = ErrorOf(DefaultWith("rate_hz: 10", "rate_hz: fast"));
  EXPECT_THAT(error, AllOf(HasSubstr("robot.yaml:"), HasSubstr("rate_hz"),
                           HasSubstr("expected a number, got 'fast'")));
}

TEST(ConfigTest, ImpossibleValueIsRefusedWithItsRange) {
  const std::string error = ErrorOf(DefaultWith(
      "    modulation_mhz: 20\n", "    integration_us: 9000\n    modulation_mhz: 20\n"));
  EXPECT_THAT(error, AllOf(HasSubstr("cameras[0].integration_us"), HasSubstr("out of range")));
}

TEST(ConfigTest, ReportsTheLineOfTheOffendingKey) {
  const std::string error = ErrorOf("rate_hz: 10\nfootprint:\n  front_m: -1\n");
  EXPECT_THAT(error, HasSubstr("robot.yaml:3: footprint.front_m"));
}

TEST(ConfigTest, EveryCameraNeedsANameOfItsOwn) {
  EXPECT_THAT(ErrorOf(DefaultWith("name: right", "name: left")),
              AllOf(HasSubstr("robot.yaml:"), HasSubstr("cameras: must have a different name for each camera")));
  // An unnamed camera is named by its place (A, B, ...), which may not be taken either.
  std::string text = DefaultWith("name: right", "name: A");
  const std::string named = "  - name: left\n    width";
  text.replace(text.find(named), named.size(), "  - width");
  EXPECT_THAT(ErrorOf(text), HasSubstr("cameras must have a different name for each camera"));
}

TEST(ConfigTest, RequiresOneToFourCameras) {
  EXPECT_THAT(ErrorOf("cameras: []\n"),
              HasSubstr("cameras: expected a list of 1 to 4 entries, got 0"));
}

TEST(ConfigTest, MissingFileIsAnError) {
  try {
    LoadRobotConfig("/nonexistent/robot.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.yaml: cannot open"));
  }
}

TEST(ConfigTest, YamlSyntaxErrorNamesTheLine) {
  EXPECT_THAT(ErrorOf("rate_hz: 10\ncameras: [\n"), HasSubstr("robot.yaml:"));
  EXPECT_THAT(ErrorOf("rate_hz: 10\ncameras: [\n"), HasSubstr("YAML syntax error"));
}

TEST(ConfigTest, RotationMustBeAQuarterTurn) {
  EXPECT_THAT(
      ErrorOf(DefaultWith("    rotation_deg: 90         # portrait", "    rotation_deg: 45 #")),
      HasSubstr("must be 0, 90, 180 or 270"));
}

TEST(ConfigTest, ReadsTheFailSafeKeysStrictly) {
  const RobotConfig c =
      ParseRobotConfig(DefaultWith("  recovery_frames: 3 ", "  recovery_frames: 7 "), "robot.yaml");
  EXPECT_EQ(c.engine.input.recovery_frames, 7);
  EXPECT_THAT(ErrorOf(DefaultWith("  recovery_frames: 3 ", "  recovery_frames: 0 ")),
              HasSubstr("recovery_frames"));
  EXPECT_THAT(ErrorOf(DefaultWith("  deadline_periods: 1.5 ", "  deadline_period: 1.5 ")),
              HasSubstr("deadline_period"));
  EXPECT_THAT(ErrorOf(DefaultWith("  max_invalid_share: 0.5 ", "  max_invalid_share: 1.5 ")),
              HasSubstr("max_invalid_share"));
}

}  // namespace
}  // namespace tofguard::robot

namespace tofguard::robot {
namespace {

TEST(ConfigOverrideTest, SetChangesOneOptionAndAStepNameMeansProcessing) {
  const RobotConfig c =
      LoadRobotConfig("", {"floor.threshold=0.05", "cameras[1].integration_us=1500",
                           "processing.smoothing.kind=median", "rate_hz=8"});
  EXPECT_DOUBLE_EQ(c.processing.floor.threshold, 0.05);
  EXPECT_DOUBLE_EQ(c.cameras[1].integration_s, 1500e-6);
  EXPECT_DOUBLE_EQ(c.cameras[0].integration_s, 450e-6) << "the other camera is untouched";
  EXPECT_EQ(c.processing.smoothing.kind, nodes::SmoothingOptions::Kind::kMedian);
  EXPECT_DOUBLE_EQ(c.rate_hz, 8.0);
}

TEST(ConfigOverrideTest, SetIsCheckedLikeTheFile) {
  auto error = [](const std::string& setting) {
    try {
      LoadRobotConfig("", {setting});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error("floor.treshold=0.05"),
              AllOf(HasSubstr("processing.floor.treshold"), HasSubstr("unknown key")));
  EXPECT_THAT(error("floor.threshold=2"), HasSubstr("out of range"));
  EXPECT_THAT(error("floor.threshold=low"), HasSubstr("expected a number, got 'low'"));
  EXPECT_THAT(error("floor.threshold"), HasSubstr("expected KEY=VALUE"));
  EXPECT_THAT(error("cameras[5].seed=1"), HasSubstr("cameras[5] does not exist"));
}

std::string SetError(const std::string& setting) {
  try {
    LoadRobotConfig("", {setting});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// An index is read as a number that fits, never wrapped: 2^32 + 1 is not cameras[1].
TEST(ConfigOverrideTest, AnIndexBeyondAnyListIsRefusedNotWrappedIntoRange) {
  for (const std::string index : {"4294967297", "99999999999999999999", "-1", "1x", "", "0x1"}) {
    EXPECT_THAT(SetError("cameras[" + index + "].integration_us=1234"),
                HasSubstr("bad index in 'cameras[" + index + "]'"))
        << index;
  }
  EXPECT_THAT(SetError("cameras[2].integration_us=1234"), HasSubstr("cameras[2] does not exist"));
  const RobotConfig c = LoadRobotConfig("", {"cameras[1].integration_us=1234"});
  EXPECT_DOUBLE_EQ(c.cameras[1].integration_s, 1234e-6);
}

TEST(ConfigOverrideTest, AnOverlongSettingIsRefusedWithoutEchoingItWhole) {
  const std::string value(120000, '9');
  const std::string error = SetError("rate_hz=" + value);
  EXPECT_THAT(error, HasSubstr("120008 characters, more than the 4096"));
  EXPECT_LT(error.size(), 200u);
}

TEST(ConfigOverrideTest, PrintedConfigLoadsBackToTheSameOptions) {
  const RobotConfig c = LoadRobotConfig(
      "",
      {"floor.threshold=0.0531", "cameras[0].mount.pitch_deg=41.5", "trigger.mode=free_running",
       "smoothing.kind=gaussian", "smoothing.gaussian_sigma_px=1.3", "speed.deceleration_mps2=0.7",
       "laser.angle_step_deg=0.25", "laser.beams=721", "engine.max_in_flight=5"});
  const std::string text = RobotConfigYaml(c);
  const RobotConfig back = ParseRobotConfig(text, "printed.yaml");
  EXPECT_EQ(RobotConfigYaml(back), text);
  EXPECT_EQ(back.processing.floor.threshold, c.processing.floor.threshold);
  EXPECT_EQ(back.cameras[0].mount.pitch_rad, c.cameras[0].mount.pitch_rad);
  EXPECT_EQ(back.cameras[1].mount.yaw_rad, c.cameras[1].mount.yaw_rad);
  EXPECT_EQ(back.cameras[0].integration_s, c.cameras[0].integration_s);
  EXPECT_EQ(back.trigger.mode, hw::TriggerMode::kFreeRunning);
  EXPECT_EQ(back.trigger.readout_s, c.trigger.readout_s);
  EXPECT_EQ(back.processing.smoothing.gaussian_sigma_px, 1.3);
  EXPECT_EQ(back.processing.speed.deceleration_mps2, 0.7);
  EXPECT_EQ(back.laser.angle_step_rad, c.laser.angle_step_rad);
  EXPECT_EQ(back.laser.beams, 721);
  EXPECT_EQ(back.engine.max_in_flight, 5);
  EXPECT_EQ(back.simulation.signal_gain_per_s, c.simulation.signal_gain_per_s);
}

}  // namespace
}  // namespace tofguard::robot
