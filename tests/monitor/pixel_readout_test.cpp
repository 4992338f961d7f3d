// The read-out of one pixel: the raw values, what the classification used, and its point.
#include "monitor/pixel_readout.h"

#include <gtest/gtest.h>

namespace tofguard::monitor {
namespace {

TEST(PixelReadoutTest, ReportsTheMeasurementsAndThePointOnTheRobot) {
  PixelGeometry g;
  g.width = 2;
  g.height = 1;
  g.origin_m = Eigen::Vector3d(0.2, 0.1, 0.4);
  g.ray = cv::Mat_<cv::Vec3f>(1, 2, cv::Vec3f(0.6f, 0.0f, -0.8f));
  g.floor_range_m = cv::Mat_<float>(1, 2, 0.5f);
  robot::CycleSnapshot s;
  s.valid = true;
  TofFrame& f = s.frames[1];
  f.distance_m = (cv::Mat_<float>(1, 2) << 0.52f, kNaN);
  f.amplitude = (cv::Mat_<float>(1, 2) << 300.0f, 0.0f);
  f.intensity = (cv::Mat_<float>(1, 2) << 900.0f, 50.0f);
  CameraResult& r = s.results[1];
  r.distance_m = (cv::Mat_<float>(1, 2) << 0.25f, kNaN);
  r.dl_m = (cv::Mat_<float>(1, 2) << 0.02f, kInf);
  r.classes = (cv::Mat_<uint8_t>(1, 2) << static_cast<uint8_t>(PixelClass::kObstacle),
               static_cast<uint8_t>(PixelClass::kNoReturn));

  const std::optional<PixelReadout> p = ReadPixel(s, g, 1, 0, 0);
  ASSERT_TRUE(p);
  EXPECT_FLOAT_EQ(p->distance_m, 0.52f);
  EXPECT_FLOAT_EQ(p->smoothed_m, 0.25f);
  EXPECT_FLOAT_EQ(p->amplitude, 300.0f);
  EXPECT_FLOAT_EQ(p->intensity, 900.0f);
  EXPECT_FLOAT_EQ(p->dl_m, 0.02f);
  EXPECT_FLOAT_EQ(p->floor_range_m, 0.5f);
  EXPECT_EQ(p->pixel_class, static_cast<uint8_t>(PixelClass::kObstacle));
  EXPECT_NEAR(p->point_m.x(), 0.2 + 0.6 * 0.25, 1e-6);
  EXPECT_NEAR(p->point_m.y(), 0.1, 1e-6);
  EXPECT_NEAR(p->point_m.z(), 0.4 - 0.8 * 0.25, 1e-6);

  const std::optional<PixelReadout> none = ReadPixel(s, g, 1, 1, 0);
  ASSERT_TRUE(none);
  EXPECT_TRUE(std::isnan(none->point_m.x()));
  EXPECT_FALSE(ReadPixel(s, g, 1, 2, 0));
  EXPECT_FALSE(ReadPixel(s, g, 5, 0, 0));
  s.valid = false;
  EXPECT_FALSE(ReadPixel(s, g, 1, 0, 0));
}

}  // namespace
}  // namespace tofguard::monitor
