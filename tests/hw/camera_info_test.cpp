// A CameraInfo's size, K and D as this project's pinhole (hw/camera_info.h): the one rule the
// ROS 2 camera and `tofguard import --camera-info` share.
#include "hw/camera_info.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tofguard::hw {
namespace {

using ::testing::HasSubstr;

CameraInfoData Info() {
  CameraInfoData info;
  info.width = 224;
  info.height = 172;
  info.k = {210.0, 0.0, 111.5, 0.0, 211.0, 85.0, 0.0, 0.0, 1.0};
  info.distortion_model = "plumb_bob";
  info.d = {-0.1, 0.02, 0.001, -0.002, 0.0};
  return info;
}

TEST(CameraInfoTest, SizeKAndPlumbBobBecomeThePinhole) {
  CameraIntrinsics in;
  ASSERT_EQ(ApplyCameraInfo(Info(), &in), "");
  EXPECT_EQ(in.width, 224);
  EXPECT_EQ(in.height, 172);
  EXPECT_DOUBLE_EQ(in.fx_px, 210.0);
  EXPECT_DOUBLE_EQ(in.fy_px, 211.0);
  EXPECT_DOUBLE_EQ(in.cx_px, 111.5);
  EXPECT_DOUBLE_EQ(in.cy_px, 85.0);
  EXPECT_DOUBLE_EQ(in.fov_h_rad, 2.0 * std::atan(112.0 / 210.0));
  EXPECT_DOUBLE_EQ(in.distortion[0], -0.1);
  EXPECT_DOUBLE_EQ(in.distortion[3], -0.002);
  // rational_polynomial with only its first five coefficients set is plumb_bob.
  CameraInfoData rational = Info();
  rational.distortion_model = "rational_polynomial";
  rational.d.resize(8, 0.0);
  EXPECT_EQ(ApplyCameraInfo(rational, &in), "");
}

TEST(CameraInfoTest, WhatThePinholeCannotHoldIsRefusedAndChangesNothing) {
  const CameraIntrinsics before;
  auto problem = [&](const CameraInfoData& info) {
    CameraIntrinsics in;
    const std::string p = ApplyCameraInfo(info, &in);
    EXPECT_EQ(in.width, before.width) << p;
    EXPECT_EQ(in.fx_px, before.fx_px) << p;
    return p;
  };
  CameraInfoData c = Info();
  c.width = 1;
  EXPECT_THAT(problem(c), HasSubstr("outside 2..4096"));
  c = Info();
  c.k[0] = 0.0;
  EXPECT_THAT(problem(c), HasSubstr("no positive focal lengths"));
  c = Info();
  c.k[4] = NAN;
  EXPECT_THAT(problem(c), HasSubstr("no positive focal lengths"));
  c = Info();
  c.d[1] = INFINITY;
  EXPECT_THAT(problem(c), HasSubstr("non-finite"));
  c = Info();
  c.distortion_model = "rational_polynomial";
  c.d = {0.1, 0.0, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0};
  EXPECT_THAT(problem(c), HasSubstr("beyond k3"));
  c = Info();
  c.distortion_model = "equidistant";
  c.d = {0.1, 0.0, 0.0, 0.0};
  EXPECT_THAT(problem(c), HasSubstr("'equidistant' (only plumb_bob)"));
}

}  // namespace
}  // namespace tofguard::hw
