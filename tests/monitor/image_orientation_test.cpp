// Camera images are shown upright: world up at the top, the robot's right on the right.
#include "monitor/image_orientation.h"

#include <gtest/gtest.h>

#include "engine/config.h"
#include "robot/config_file.h"

namespace tofguard::monitor {
namespace {

// Ray of sensor pixel (u, v) in the base frame.
Eigen::Vector3d Ray(const CameraConfig& c, double u, double v) {
  return c.mount.Rotation() * PixelRayBody(c.intrinsics, u, v);
}

void ExpectUpright(const CameraConfig& c) {
  const ImageOrientation o = UprightOrientation(c);
  const cv::Size sensor(c.intrinsics.width, c.intrinsics.height);
  const cv::Size shown = DisplaySize(sensor, o);
  // Two pixels on the display's vertical centre line, one above the other, and two on its
  // horizontal one, left and right.
  const cv::Point top = DisplayToSensor({shown.width / 2, 2}, sensor, o);
  const cv::Point bottom = DisplayToSensor({shown.width / 2, shown.height - 3}, sensor, o);
  const cv::Point left = DisplayToSensor({2, shown.height / 2}, sensor, o);
  const cv::Point right = DisplayToSensor({shown.width - 3, shown.height / 2}, sensor, o);
  EXPECT_GT(Ray(c, top.x, top.y).z(), Ray(c, bottom.x, bottom.y).z()) << c.name;
  // Left on the display is left of the camera's axis: counter-clockwise in the base frame.
  const Eigen::Vector3d l = Ray(c, left.x, left.y);
  const Eigen::Vector3d r = Ray(c, right.x, right.y);
  EXPECT_GT(std::atan2(l.y(), l.x()), std::atan2(r.y(), r.x())) << c.name;
}

TEST(ImageOrientationTest, TheDefaultRobotsPortraitMirroredCamerasComeOutUpright) {
  const engine::RobotConfig config = robot::LoadRobotConfig("");
  for (const CameraConfig& c : config.cameras) {
    ASSERT_EQ(c.intrinsics.rotation_deg, 90);
    const ImageOrientation o = UprightOrientation(c);
    EXPECT_TRUE(o.transpose) << "a sensor turned by 90 degrees is shown turned back";
    ExpectUpright(c);
  }
}

TEST(ImageOrientationTest, EveryMountingComesOutUpright) {
  CameraConfig c;
  c.mount.z_m = 0.4;
  c.mount.pitch_rad = 0.6;
  for (int rotation : {0, 90, 180, 270}) {
    for (bool mirror : {false, true}) {
      c.intrinsics.rotation_deg = rotation;
      c.intrinsics.mirror = mirror;
      c.name = std::to_string(rotation) + (mirror ? " mirrored" : "");
      ExpectUpright(c);
    }
  }
}

TEST(ImageOrientationTest, DisplayAndSensorPixelsMapBothWays) {
  const cv::Size sensor(4, 3);
  for (int bits = 0; bits < 8; ++bits) {
    const ImageOrientation o{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0};
    cv::Mat_<uint8_t> image(sensor);
    for (int v = 0; v < sensor.height; ++v) {
      for (int u = 0; u < sensor.width; ++u) image(v, u) = static_cast<uint8_t>(10 * v + u);
    }
    cv::Mat shown;
    OrientImage(image, o, &shown);
    ASSERT_EQ(shown.size(), DisplaySize(sensor, o));
    for (int v = 0; v < sensor.height; ++v) {
      for (int u = 0; u < sensor.width; ++u) {
        const cv::Point xy = SensorToDisplay({u, v}, sensor, o);
        EXPECT_EQ(shown.at<uint8_t>(xy.y, xy.x), image(v, u)) << bits;
        EXPECT_EQ(DisplayToSensor(xy, sensor, o), cv::Point(u, v)) << bits;
      }
    }
  }
}

}  // namespace
}  // namespace tofguard::monitor
