// Dashboard geometry: the panels tile the display, and image pixels map to screen and back.
#include "monitor/dashboard.h"

#include <gtest/gtest.h>

namespace tofguard::monitor {
namespace {

TEST(DashboardTest, PanelsTileTheDisplayWithoutOverlapping) {
  for (const cv::Size2f size :
       {cv::Size2f(1280, 720), cv::Size2f(1600, 1000), cv::Size2f(801, 599)}) {
    const DashboardLayout l = ComputeLayout(size, 2, false, 28.0f);
    EXPECT_FLOAT_EQ(l.status.height, 28.0f);
    const std::vector<cv::Rect2f> panels = {l.status,   l.cameras[0], l.cameras[1], l.legend,
                                            l.top_down, l.plots,      l.health,     l.controls};
    float area = 0;
    for (size_t i = 0; i < panels.size(); ++i) {
      area += panels[i].area();
      EXPECT_GE(panels[i].x, 0);
      EXPECT_LE(panels[i].br().x, size.width);
      EXPECT_LE(panels[i].br().y, size.height);
      for (size_t j = i + 1; j < panels.size(); ++j) {
        EXPECT_FLOAT_EQ((panels[i] & panels[j]).area(), 0.0f) << i << " " << j;
      }
    }
    EXPECT_FLOAT_EQ(area, size.area());
    EXPECT_LT(l.cameras[0].x, l.cameras[1].x) << "the left camera on the left";
  }
}

TEST(DashboardTest, OnePanelPerCameraSplitsTheCameraRow) {
  for (const int cameras : {1, 2, 3, 4}) {
    const DashboardLayout l = ComputeLayout(cv::Size2f(1280, 720), cameras);
    ASSERT_EQ(l.cameras.size(), static_cast<size_t>(cameras));
    float width = 0;
    for (size_t c = 0; c < l.cameras.size(); ++c) {
      width += l.cameras[c].width;
      if (c > 0) {
        EXPECT_FLOAT_EQ(l.cameras[c].x, l.cameras[c - 1].br().x) << cameras;
      }
      EXPECT_NEAR(l.cameras[c].width, 640.0f / cameras, 1.0f) << cameras;
    }
    EXPECT_FLOAT_EQ(width, l.legend.width) << "the row spans the left half";
  }
}

TEST(DashboardTest, ScreenPointsMapToTheSensorPixelUnderThem) {
  ImagePlacement p;
  p.sensor = cv::Size(64, 48);
  p.orientation = ImageOrientation{true, true, false};
  p.screen = cv::Rect2f(100, 50, 48 * 3, 64 * 3);  // shown 48 x 64, 3 screen pixels each
  for (const cv::Point uv : {cv::Point(0, 0), cv::Point(63, 47), cv::Point(20, 31)}) {
    const cv::Point2f s = SensorToScreen(p, uv);
    EXPECT_EQ(ScreenToSensor(p, s), uv);
    EXPECT_EQ(ScreenToSensor(p, {s.x + 1.4f, s.y - 1.4f}), uv);
  }
  EXPECT_FALSE(ScreenToSensor(p, {99.0f, 60.0f}));
  EXPECT_FALSE(ScreenToSensor(p, {150.0f, 50.0f + 64 * 3}));
}

}  // namespace
}  // namespace tofguard::monitor
