#include "engine/config.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/embedded_config.h"
#include "engine/yaml_reader.h"

namespace tofguard::engine {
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
      ErrorOf(DefaultWith("    integration_us: 450\n", "    integration_usec: 450\n"));
  EXPECT_THAT(error, AllOf(HasSubstr("robot.yaml:"), HasSubstr("cameras[0].integration_usec"),
                           HasSubstr("unknown key")));
}

TEST(ConfigTest, WrongTypeNamesTheKey) {
  const std::string error = ErrorOf(DefaultWith("rate_hz: 10", "rate_hz: fast"));
  EXPECT_THAT(error, AllOf(HasSubstr("robot.yaml:"), HasSubstr("rate_hz"),
                           HasSubstr("expected a number, got 'fast'")));
}

TEST(ConfigTest, ImpossibleValueIsRefusedWithItsRange) {
  const std::string error =
      ErrorOf(DefaultWith("    integration_us: 450\n", "    integration_us: 9000\n"));
  EXPECT_THAT(error, AllOf(HasSubstr("cameras[0].integration_us"), HasSubstr("out of range")));
}

TEST(ConfigTest, ReportsTheLineOfTheOffendingKey) {
  const std::string error = ErrorOf("rate_hz: 10\nfootprint:\n  front_m: -1\n");
  EXPECT_THAT(error, HasSubstr("robot.yaml:3: footprint.front_m"));
}

TEST(ConfigTest, RequiresExactlyTwoCameras) {
  EXPECT_THAT(ErrorOf("cameras: []\n"), HasSubstr("exactly 2 cameras"));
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

}  // namespace
}  // namespace tofguard::engine
