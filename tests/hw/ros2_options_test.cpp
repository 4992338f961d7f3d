#include "hw/ros2_options.h"

#include <gtest/gtest.h>

namespace tofguard::hw {
namespace {

TEST(Ros2OptionsTest, RosNamesBecomeRtTopics) {
  EXPECT_EQ(DdsTopicName("/scan"), "rt/scan");
  EXPECT_EQ(DdsTopicName("tofguard/scan"), "rt/tofguard/scan");
  EXPECT_EQ(DdsTopicName("/left/depth/image_raw"), "rt/left/depth/image_raw");
}

TEST(Ros2OptionsTest, NamesRos2WouldRefuseAreRefused) {
  for (const char* bad : {"", "/", "a//b", "scan/", "2d/scan", "/a/9b", "sc an", "sc-an", "a.b"}) {
    EXPECT_EQ(DdsTopicName(bad), "") << bad;
  }
}

TEST(Ros2OptionsTest, EachCameraHasItsDefaultTopicsUnlessListed) {
  Ros2Options o;
  EXPECT_EQ(o.CameraTopics(1, "right").depth, "/right/depth/image_raw");
  EXPECT_EQ(o.CameraTopics(1, "right").frame_id, "right_optical_frame");
  o.cameras.resize(2);
  o.cameras[1].depth = "/tof/distance";
  EXPECT_EQ(o.CameraTopics(1, "right").depth, "/tof/distance");
}

TEST(Ros2OptionsTest, ValidationNamesTheKey) {
  Ros2Options o;
  EXPECT_EQ(ValidateOptions(o, "ros2"), "");
  o.scan.topic = "tofguard//scan";
  EXPECT_NE(ValidateOptions(o, "ros2").find("ros2.scan"), std::string::npos)
      << ValidateOptions(o, "ros2");
}

}  // namespace
}  // namespace tofguard::hw
