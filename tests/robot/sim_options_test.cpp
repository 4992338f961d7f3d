#include "hw/sim_options.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/option_yaml.h"

namespace tofguard::hw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

SimOptions Read(const std::string& yaml) {
  YamlMap root(ParseYaml(yaml, "robot.yaml"), "robot.yaml", "");
  SimOptions o;
  robot::ReadOptions(root.Map("simulation"), &o);
  root.Finish();
  return o;
}

std::string ReadError(const std::string& yaml) {
  try {
    Read(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimOptionsTest, AbsentSectionGivesTheDefaults) {
  const SimOptions o = Read("");
  EXPECT_EQ(o.samples_per_pixel, 2);
  EXPECT_DOUBLE_EQ(o.noise_scale, SimOptions{}.noise_scale);
  EXPECT_EQ(o.Validate(), "");
}

TEST(SimOptionsTest, ReadsEveryKey) {
  const SimOptions o = Read(
      "simulation:\n  samples_per_pixel: 3\n  signal_gain_per_s: 1e6\n  ambient_per_s: 0\n"
      "  noise_scale: 0.2\n  max_range_m: 12\n  fixed_pattern_sd_m: 0.005\n");
  EXPECT_EQ(o.samples_per_pixel, 3);
  EXPECT_DOUBLE_EQ(o.signal_gain_per_s, 1e6);
  EXPECT_DOUBLE_EQ(o.ambient_per_s, 0.0);
  EXPECT_DOUBLE_EQ(o.noise_scale, 0.2);
  EXPECT_DOUBLE_EQ(o.max_range_m, 12.0);
  EXPECT_DOUBLE_EQ(o.fixed_pattern_sd_m, 0.005);
}

TEST(SimOptionsTest, ReadsEveryErrorSourceKey) {
  const SimOptions o = Read(
      "simulation:\n  illumination_cos_power: 4\n  latency_offset_m: -0.03\n"
      "  wiggling_amplitude_m: 0.01\n  wiggling_phase_deg: 90\n  amplitude_bias_m: 0.01\n"
      "  amplitude_reference: 100\n  frame_jitter_m: 0.002\n  multipath_gain: 0.5\n"
      "  multipath_patch_px: 8\n  scatter_fraction: 0.01\n  scatter_sigma_px: 4\n"
      "  saturation_intensity: 5000\n  interference_ratio: 1.0\n");
  EXPECT_DOUBLE_EQ(o.illumination_cos_power, 4.0);
  EXPECT_DOUBLE_EQ(o.latency_offset_m, -0.03);
  EXPECT_DOUBLE_EQ(o.wiggling_amplitude_m, 0.01);
  EXPECT_NEAR(o.wiggling_phase_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(o.amplitude_bias_m, 0.01);
  EXPECT_DOUBLE_EQ(o.amplitude_reference, 100.0);
  EXPECT_DOUBLE_EQ(o.frame_jitter_m, 0.002);
  EXPECT_DOUBLE_EQ(o.multipath_gain, 0.5);
  EXPECT_EQ(o.multipath_patch_px, 8);
  EXPECT_DOUBLE_EQ(o.scatter_fraction, 0.01);
  EXPECT_DOUBLE_EQ(o.scatter_sigma_px, 4.0);
  EXPECT_DOUBLE_EQ(o.saturation_intensity, 5000.0);
  EXPECT_DOUBLE_EQ(o.interference_ratio, 1.0);
}

TEST(SimOptionsTest, ScatterFractionAboveOneNamesTheKey) {
  EXPECT_THAT(ReadError("simulation:\n  scatter_fraction: 1.5\n"),
              HasSubstr("simulation.scatter_fraction"));
}

TEST(SimOptionsTest, IdealOptionsAreValidAndSwitchEveryErrorSourceOff) {
  const SimOptions o = IdealSimOptions();
  EXPECT_EQ(o.Validate(), "");
  EXPECT_EQ(o.latency_offset_m, 0.0);
  EXPECT_EQ(o.multipath_gain, 0.0);
  EXPECT_EQ(o.scatter_fraction, 0.0);
  EXPECT_EQ(o.interference_ratio, 0.0);
  EXPECT_EQ(o.frame_jitter_m, 0.0);
}

TEST(SimOptionsTest, UnknownKeyNamesFileLineAndKey) {
  EXPECT_THAT(ReadError("simulation:\n  noise_scale: 0.1\n  noise_scal: 0.2\n"),
              AllOf(HasSubstr("robot.yaml:3"), HasSubstr("simulation.noise_scal")));
}

TEST(SimOptionsTest, OutOfRangeValueNamesTheKey) {
  EXPECT_THAT(ReadError("simulation:\n  samples_per_pixel: 0\n"),
              HasSubstr("simulation.samples_per_pixel"));
}

TEST(SimOptionsTest, ValidateRejectsANegativeNoiseScale) {
  SimOptions o;
  o.noise_scale = -1.0;
  EXPECT_NE(o.Validate(), "");
}

TEST(SimOptionsTest, DefaultRobotConfigSimulationSectionIsValid) {
  const std::string path = std::string(TOFGUARD_SOURCE_DIR) + "/config/robots/default.yaml";
  YamlMap root(LoadYamlFile(path), path, "");
  SimOptions o;
  robot::ReadOptions(root.Map("simulation"), &o);
  EXPECT_EQ(o.Validate(), "");
}

}  // namespace
}  // namespace tofguard::hw
