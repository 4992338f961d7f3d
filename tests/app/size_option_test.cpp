// WIDTHxHEIGHT options: the one parser behind bench --sizes and snapshot/monitor --size.
#include "app/size_option.h"

#include <gtest/gtest.h>

#include "core/yaml_reader.h"

namespace tofguard::app {
namespace {

TEST(SizeOptionTest, ReadsWidthByHeight) {
  EXPECT_EQ(ParseSize("64x48", "--sizes", 2, 4096), std::make_pair(64, 48));
  EXPECT_EQ(ParseSize("4096x2", "--sizes", 2, 4096), std::make_pair(4096, 2));
}

TEST(SizeOptionTest, RefusesAnythingButDigitsXDigitsWithinTheLimits) {
  for (const char* bad :
       {"", "64", "64x", "x48", "64X48", "+64x48", " 64x48", "64x48 ", "64x48x", "-1x48", "64x-48",
        "1x48", "64x4097", "99999999999x48", "0x0", "6.4x48"}) {
    EXPECT_THROW(ParseSize(bad, "--sizes", 2, 4096), ConfigError) << "'" << bad << "'";
  }
}

TEST(SizeOptionTest, TheErrorNamesTheOptionAndTheLimits) {
  try {
    ParseSize("10x10", "--size", 64, 8192);
    FAIL() << "10x10 is below 64";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--size: '10x10' is not WIDTHxHEIGHT (64..8192)");
  }
}

}  // namespace
}  // namespace tofguard::app
