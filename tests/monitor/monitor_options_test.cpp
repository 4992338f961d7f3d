// The monitor's display options load strictly, like every other tofguard file.
#include "monitor/monitor_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"

namespace tofguard::monitor {
namespace {

using ::testing::HasSubstr;

TEST(MonitorOptionsTest, TheShippedFileHoldsTheDefaults) {
  const MonitorOptions o =
      LoadMonitorOptions(std::string(TOFGUARD_SOURCE_DIR) + "/config/monitor/default.yaml");
  const MonitorOptions d;
  EXPECT_EQ(o.depth_min_m, d.depth_min_m);
  EXPECT_EQ(o.depth_max_m, d.depth_max_m);
  EXPECT_EQ(o.class_opacity, d.class_opacity);
  EXPECT_EQ(o.top_down_range_m, d.top_down_range_m);
}

TEST(MonitorOptionsTest, ReadsTheRange) {
  const MonitorOptions o = ParseMonitorOptions("depth_min_m: 0.2\ndepth_max_m: 3\n", "m.yaml");
  EXPECT_DOUBLE_EQ(o.depth_min_m, 0.2);
  EXPECT_DOUBLE_EQ(o.depth_max_m, 3.0);
}

TEST(MonitorOptionsTest, AnUnknownKeyIsAnErrorNamingFileAndKey) {
  try {
    ParseMonitorOptions("depth_max: 2\n", "m.yaml");
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("m.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("depth_max"));
  }
}

TEST(MonitorOptionsTest, AnEmptyRangeIsRefused) {
  EXPECT_THROW(ParseMonitorOptions("depth_min_m: 2\ndepth_max_m: 1\n", "m.yaml"), ConfigError);
  EXPECT_THROW(ParseMonitorOptions("class_opacity: 1.5\n", "m.yaml"), ConfigError);
}

}  // namespace
}  // namespace tofguard::monitor
