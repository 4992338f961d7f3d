#include "core/robot_model.h"

#include <gtest/gtest.h>

namespace tofguard {
namespace {

// A calibrated camera as a driver's CameraInfo describes it: K off-centre, plumb_bob lens.
CameraIntrinsics Calibrated() {
  CameraIntrinsics in;
  in.width = 224;
  in.height = 172;
  in.fx_px = 210.0;
  in.fy_px = 208.0;
  in.cx_px = 115.3;
  in.cy_px = 83.9;
  in.distortion = {-0.12, 0.03, 0.001, -0.0005, 0.002};
  return in;
}

TEST(RobotModelTest, TheImageCentreAndFovAreTheDefaults) {
  const CameraIntrinsics in;
  EXPECT_DOUBLE_EQ(in.cx(), 31.5);
  EXPECT_DOUBLE_EQ(in.cy(), 23.5);
  EXPECT_NEAR(in.fx(), 32.0 / std::tan(20.0 * M_PI / 180.0), 1e-9);
  EXPECT_FALSE(in.distorted());
}

TEST(RobotModelTest, ThePrincipalPointLooksAlongTheOpticalAxis) {
  CameraIntrinsics in = Calibrated();
  in.distortion = {};
  const Eigen::Vector3d ray = PixelRayBody(in, in.cx_px, in.cy_px);
  EXPECT_NEAR(ray.x(), 1.0, 1e-12);
  // One focal length right of it is 45 degrees to the right (-y).
  const Eigen::Vector3d right = PixelRayBody(in, in.cx_px + in.fx_px, in.cy_px);
  EXPECT_NEAR(std::atan2(-right.y(), right.x()), M_PI / 4.0, 1e-12);
}

TEST(RobotModelTest, DistortedPixelsMapToRaysAndBack) {
  const CameraIntrinsics in = Calibrated();
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {223.0, 171.0}, {60.5, 140.25}, {115.3, 83.9}}) {
    const Eigen::Vector3d ray = PixelRayBody(in, u, v);
    double u2 = 0.0, v2 = 0.0;
    ASSERT_TRUE(BodyDirectionToPixel(in, ray, &u2, &v2));
    EXPECT_NEAR(u2, u, 1e-3) << u << "," << v;
    EXPECT_NEAR(v2, v, 1e-3) << u << "," << v;
  }
  // Barrel distortion (k1 < 0): a corner pixel's ray is further out than the pinhole's.
  CameraIntrinsics pinhole = in;
  pinhole.distortion = {};
  const Eigen::Vector3d d = PixelRayBody(in, 0.0, 0.0);
  const Eigen::Vector3d p = PixelRayBody(pinhole, 0.0, 0.0);
  EXPECT_LT(d.x(), p.x());
}

}  // namespace
}  // namespace tofguard
