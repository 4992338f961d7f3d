// Options declared once: every option the robot config describes is read, written back, and
// validated with the one range of its description. A new option is covered by adding it to
// its struct's Describe(); nothing here names one.
#include "core/options.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/config_file.h"
#include "tests/error_of.h"

namespace tofguard::robot {
namespace {

using engine::ErrorOf;
using ::testing::HasSubstr;

const engine::RobotConfig& Default() {
  static const engine::RobotConfig c = LoadRobotConfig("");
  return c;
}

bool Ranged(const OptionField& f) {
  return f.kind == OptionField::Kind::kNumber || f.kind == OptionField::Kind::kInteger;
}

// A value just outside [min, max] on the high side, in the file's unit.
double Beyond(const OptionField& f) {
  return f.kind == OptionField::Kind::kInteger ? f.max + 1 : f.max + 1e-6 * std::fabs(f.max) + 1e-6;
}

std::string Text(double v) {
  char s[40];
  std::snprintf(s, sizeof(s), "%.12g", v);
  return s;
}

TEST(OptionsTest, EveryOptionHasAKeyHelpAndASensibleRange) {
  engine::RobotConfig c = Default();
  const std::vector<OptionField> fields = ListOptions(c);
  EXPECT_GT(fields.size(), 120u);
  for (const OptionField& f : fields) {
    EXPECT_FALSE(f.key.empty());
    EXPECT_GT(std::string(f.help).size(), 5u) << f.key;
    if (Ranged(f)) {
      EXPECT_LT(f.min, f.max) << f.key;
    }
  }
  EXPECT_EQ(c.Validate(), "");
}

TEST(OptionsTest, TheReaderAndTheValidatorRefuseTheSameValuesNamingTheKey) {
  engine::RobotConfig c = Default();
  for (const OptionField& f : ListOptions(c)) {
    if (!Ranged(f)) continue;
    // The reader: the file's value beyond the range is refused, naming the key and the range.
    const std::string read = ErrorOf([&] { LoadRobotConfig("", {f.key + "=" + Text(Beyond(f))}); });
    EXPECT_THAT(read, HasSubstr(f.key + ": value ")) << f.key;
    EXPECT_THAT(read, HasSubstr("is out of range")) << f.key;
    // The validator: the same value set in code is refused with the same key.
    engine::RobotConfig in_code = Default();
    for (const OptionField& g : ListOptions(in_code)) {
      if (g.key == f.key) g.Set(Beyond(f));
    }
    const std::string problem = in_code.Validate();
    EXPECT_THAT(problem, HasSubstr(f.key + " must be in [")) << f.key;
    // Both print the same range.
    const size_t at = problem.find('[');
    ASSERT_NE(at, std::string::npos) << f.key;
    EXPECT_THAT(read, HasSubstr(problem.substr(at, problem.find(']') - at + 1))) << f.key;
  }
}

TEST(OptionsTest, EveryOptionAtItsLowerBoundIsWrittenAndReadBack) {
  for (const OptionField& f : ListOptions(const_cast<engine::RobotConfig&>(Default()))) {
    if (!Ranged(f)) continue;
    engine::RobotConfig c = Default();
    const std::vector<OptionField> fields = ListOptions(c);
    for (const OptionField& g : fields) {
      if (g.key == f.key) g.Set(f.min);
    }
    // A bound may break a rule across fields (max_points below min_inliers): then the reader
    // refuses the written file for the same rule.
    if (const std::string problem = c.Validate(); !problem.empty()) {
      const std::string rule = problem.substr(problem.find(' ') + 1);
      EXPECT_THAT(ErrorOf([&] { ParseRobotConfig(RobotConfigYaml(c), "printed.yaml"); }),
                  HasSubstr(rule))
          << f.key;
      continue;
    }
    engine::RobotConfig back = ParseRobotConfig(RobotConfigYaml(c), "printed.yaml");
    const std::vector<OptionField> read = ListOptions(back);
    ASSERT_EQ(read.size(), fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      if (fields[i].kind == OptionField::Kind::kNumber) {
        EXPECT_NEAR(read[i].Get(), fields[i].Get(), 1e-9 * (1 + std::fabs(fields[i].Get())))
            << "set " << f.key << ": " << read[i].key;
      } else {
        EXPECT_TRUE(read[i].Equals(fields[i])) << "set " << f.key << ": " << read[i].key;
      }
    }
  }
}

TEST(OptionsTest, TheWriterCommentsAValueWithItsRangeUnitAndHelp) {
  const std::string yaml = RobotConfigYaml(Default());
  EXPECT_THAT(yaml, HasSubstr("threshold_m: 0.4  # [0.01, 5] m: dL (eq. 4.2)"));
  EXPECT_THAT(yaml, HasSubstr("kind: mean  # off | mean | gaussian | median"));
}

TEST(OptionsTest, ARuleAcrossFieldsIsReportedAtItsKeyWithTheLine) {
  const std::string error = ErrorOf([] {
    ParseRobotConfig("preset: A\nprocessing:\n  smoothing:\n    kernel: 4\n", "robot.yaml");
  });
  EXPECT_THAT(error, HasSubstr("robot.yaml:4: processing.smoothing.kernel: must be 3, 5 or 7"));
}

}  // namespace
}  // namespace tofguard::robot
