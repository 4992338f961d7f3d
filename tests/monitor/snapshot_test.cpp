// The dashboard drawn off-screen (EGL, surfaceless Mesa), read back from its PNG: a box in
// front of the left camera is in the obstacle colour where it is in the image, the floor in the
// floor colour, and one depth has one colour whatever else the frame holds.
#include <unistd.h>

#include <filesystem>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "monitor/colormap.h"
#include "monitor/offscreen_dashboard.h"
#include "monitor/session.h"
#include "robot/config_file.h"
#include "tests/low_box_course.h"

namespace tofguard::monitor {
namespace {

std::string TempPng(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tofguard_monitor_test_" + std::to_string(getpid()) + "_" + name + ".png"))
      .string();
}

const ImagePlacement& Placement(const DashboardState& state, int camera, CameraImage kind) {
  for (const ImagePlacement& p : state.view.placements) {
    if (p.camera == camera && p.kind == kind) return p;
  }
  throw std::runtime_error("image not drawn");
}

// The rendered colour at the centre of sensor pixel uv, RGB.
Rgba ColourAt(const cv::Mat& bgr, const ImagePlacement& p, cv::Point uv) {
  const cv::Point2f s = SensorToScreen(p, uv);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(static_cast<int>(s.y), static_cast<int>(s.x));
  return {c[2], c[1], c[0], 255};
}

// The sensor pixel that sees base-frame point `p`.
cv::Point PixelOf(const CameraConfig& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d dir = c.mount.Rotation().transpose() * (p - c.mount.Translation());
  double u = 0;
  double v = 0;
  EXPECT_TRUE(BodyDirectionToPixel(c.intrinsics, dir, &u, &v));
  return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
}

// All of the 3 x 3 pixels around uv have class k in the data.
bool ClassAround(const CameraResult& r, cv::Point uv, PixelClass k) {
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      if (r.classes(uv.y + dv, uv.x + du) != static_cast<uint8_t>(k)) return false;
    }
  }
  return true;
}

void ExpectNear(Rgba got, Rgba want, int tolerance, const char* what) {
  EXPECT_NEAR(got.r, want.r, tolerance) << what;
  EXPECT_NEAR(got.g, want.g, tolerance) << what;
  EXPECT_NEAR(got.b, want.b, tolerance) << what;
}

Rgba Blend(Rgba over, Rgba under, double alpha) {
  auto mix = [alpha](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::lround(a * alpha + b * (1.0 - alpha)));
  };
  return {mix(over.r, under.r), mix(over.g, under.g), mix(over.b, under.b), 255};
}

TEST(SnapshotTest, ABoxBeforeTheLeftCameraIsDrawnInTheObstacleColourWhereItIs) {
  robot::RunOptions run;
  run.scene_path = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/box_left.yaml";
  Session session(run);
  session.engine().Run(3);
  const robot::CycleSnapshot& snapshot = session.sink().Latest();
  ASSERT_TRUE(snapshot.valid);

  const CameraConfig& left = session.config().cameras[0];
  const cv::Point box = PixelOf(left, {0.50, 0.16, 0.075});  // the box's front face, centre
  const cv::Point floor = PixelOf(left, {0.45, 0.02, 0.0});  // nearer, right of the box
  ASSERT_TRUE(ClassAround(snapshot.results[0], box, PixelClass::kObstacle));
  ASSERT_TRUE(ClassAround(snapshot.results[0], floor, PixelClass::kFloor));

  MonitorOptions display;
  display.class_opacity = 1.0;
  const std::string path = TempPng("box_left");
  {
    OffscreenDashboard renderer(cv::Size(1280, 720), display);
    ASSERT_TRUE(cv::imwrite(path, renderer.Render(session.Input(snapshot))));
    const cv::Mat png = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_EQ(png.cols, 1280);
    ASSERT_EQ(png.rows, 720);
    const ImagePlacement& classes = Placement(renderer.state(), 0, CameraImage::kClasses);
    const Rgba obstacle = ClassColor(static_cast<uint8_t>(PixelClass::kObstacle));
    const Rgba floor_colour = ClassColor(static_cast<uint8_t>(PixelClass::kFloor));
    EXPECT_EQ(ColourAt(png, classes, box), obstacle);
    EXPECT_EQ(ColourAt(png, classes, floor), floor_colour);

    // The mouse over the box in the depth image picks that sensor pixel for the read-out.
    const ImagePlacement depth_image = Placement(renderer.state(), 0, CameraImage::kDepth);
    renderer.Render(session.Input(snapshot), 2, SensorToScreen(depth_image, box));
    ASSERT_TRUE(renderer.state().view.hovered);
    EXPECT_EQ(*renderer.state().view.hovered, (PixelRef{0, box}));

    // At the default opacity the classes lie over the depth image.
    renderer.state().view.display.class_opacity = 0.75;
    const cv::Mat blended = renderer.Render(session.Input(snapshot));
    const Rgba depth = DepthColor(snapshot.frames[0].distance_m(box.y, box.x), 0.0, 1.5);
    ExpectNear(ColourAt(blended, classes, box), Blend(obstacle, depth, 0.75), 2, "blend");
  }
  std::filesystem::remove(path);
}

// A snapshot of the default robot whose left camera's depth ramps over the colour range.
robot::CycleSnapshot RampSnapshot(const engine::RobotConfig& config, uint64_t seq) {
  robot::CycleSnapshot s;
  s.valid = true;
  s.seq = seq;
  s.options = config.processing;
  for (int c = 0; c < engine::kDefaultCameraCount; ++c) {
    const int w = config.cameras[c].intrinsics.width;
    const int h = config.cameras[c].intrinsics.height;
    s.frames[c].distance_m.create(h, w);
    for (int i = 0; i < w * h; ++i) s.frames[c].distance_m(i / w, i % w) = 1.6f * i / (w * h - 1);
    s.frames[c].distance_m(3, 3) = kNaN;
    s.frames[c].amplitude = cv::Mat_<float>(h, w, 500.0f);
    s.frames[c].intensity = cv::Mat_<float>(h, w, 900.0f);
    s.results[c].distance_m = s.frames[c].distance_m.clone();
    s.results[c].dl_m = cv::Mat_<float>(h, w, 0.05f);
    s.results[c].classes = cv::Mat_<uint8_t>(h, w, static_cast<uint8_t>(PixelClass::kFloor));
    s.results[c].beam_range_m.assign(config.laser.beams, kInf);
    s.frame_ok[c] = true;
  }
  s.scan.angle_min_rad = static_cast<float>(config.laser.first_angle_rad);
  s.scan.angle_increment_rad = static_cast<float>(config.laser.angle_step_rad);
  s.scan.range_m.assign(config.laser.beams, 2.0f);
  s.scan.laser_range_m.assign(config.laser.beams, 2.0f);
  s.scan.source.assign(config.laser.beams, BeamSource::kLaser);
  return s;
}

TEST(SnapshotTest, TheSameDepthHasTheSameColourInEveryFrame) {
  const engine::RobotConfig config = robot::LoadRobotConfig("");
  const RobotView robot = MakeRobotView(config);
  const robot::CycleSnapshot first = RampSnapshot(config, 1);
  // Another cycle: the lower half of the left image and all else different.
  robot::CycleSnapshot second = RampSnapshot(config, 2);
  const int h = config.cameras[0].intrinsics.height;
  const int w = config.cameras[0].intrinsics.width;
  for (int v = h / 2; v < h; ++v) {
    for (int u = 0; u < w; ++u) second.frames[0].distance_m(v, u) = 0.3f + 0.01f * (u % 7);
  }
  second.frames[1].distance_m.setTo(0.9f);
  second.results[0].classes.setTo(static_cast<uint8_t>(PixelClass::kObstacle));
  second.scan.range_m.assign(config.laser.beams, 0.6f);

  auto input = [&](const robot::CycleSnapshot& s) {
    DashboardInput in;
    in.snapshot = &s;
    in.config = &config;
    in.robot = &robot;
    in.engine_options = config.processing;
    return in;
  };
  OffscreenDashboard renderer(cv::Size(1280, 720), MonitorOptions());
  const cv::Mat a = renderer.Render(input(first));
  const cv::Mat again = renderer.Render(input(first));
  const cv::Mat b = renderer.Render(input(second));
  const ImagePlacement& depth = Placement(renderer.state(), 0, CameraImage::kDepth);
  int compared = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Rgba want = DepthColor(first.frames[0].distance_m(v, u), 0.0, 1.5);
      ASSERT_EQ(ColourAt(a, depth, {u, v}), want) << u << "," << v;
      ASSERT_EQ(ColourAt(again, depth, {u, v}), want) << u << "," << v;
      const Rgba in_second = DepthColor(second.frames[0].distance_m(v, u), 0.0, 1.5);
      ASSERT_EQ(ColourAt(b, depth, {u, v}), in_second) << u << "," << v;
      if (v < h / 2) ++compared;  // same depth as in the first frame, so the same colour
    }
  }
  EXPECT_EQ(compared, w * h / 2);
  EXPECT_EQ(ColourAt(a, depth, {3, 3}), kNoReadingColor);
}

// A drive in the dashboard: its panel shows the course map (the floor white, the box in the
// hazard grey) and the robot on it (its outline in the robot's green), below the cameras.
TEST(SnapshotTest, ADriveIsDrawnOnItsCourseMap) {
  robot::DriveOptions drive;
  drive.course_path = test::WriteLowBoxCourse("snapshot_low_box_course.yaml");
  robot::RunOptions run;
  run.realtime = false;
  Session session(drive, run);
  const CycleRunner cycles = session.Cycles();
  ASSERT_EQ(cycles(5), 5u);
  const cv::Size size(1280, 720);
  OffscreenDashboard renderer(size, MonitorOptions());
  const cv::Mat image = renderer.Render(session.Input(session.sink().Latest()));
  const DashboardLayout layout = ComputeLayout(size, 2, /*drive=*/true);
  ASSERT_GT(layout.drive.area(), 0.0f);
  EXPECT_LE(layout.cameras[0].br().y, layout.drive.y);
  EXPECT_LE(layout.drive.br().y, layout.legend.y);
  int floor = 0, hazard = 0, robot = 0;
  const cv::Mat panel = image(cv::Rect(layout.drive));
  for (int y = 0; y < panel.rows; ++y) {
    for (int x = 0; x < panel.cols; ++x) {
      const cv::Vec3b c = panel.at<cv::Vec3b>(y, x);  // BGR
      floor += c == cv::Vec3b(255, 255, 255);
      hazard += c == cv::Vec3b(90, 90, 90);
      robot += c == cv::Vec3b(20, 110, 20);
    }
  }
  EXPECT_GT(floor, 20000);
  EXPECT_GT(hazard, 20);  // the 15 x 30 cm box
  EXPECT_GT(robot, 20);   // the robot's outline
  // Without a drive, no such panel.
  EXPECT_EQ(ComputeLayout(size, 2).drive.area(), 0.0f);
}

// A session on the default scene, fast, after `cycles` cycles.
std::unique_ptr<Session> DefaultSceneAfter(uint64_t cycles) {
  robot::RunOptions run;
  run.realtime = false;
  auto session = std::make_unique<Session>(run);
  EXPECT_EQ(session->Cycles()(cycles), cycles);
  return session;
}

// The top-down view zooms about the point under the mouse: three notches of the wheel over it
// enlarge the view 1.2^3 times and leave that point where it was.
TEST(SnapshotTest, TheTopDownViewZoomsAboutTheMouse) {
  const std::unique_ptr<Session> session = DefaultSceneAfter(2);
  const cv::Size size(1280, 720);
  OffscreenDashboard renderer(size, MonitorOptions());
  renderer.Render(session->Input(session->sink().Latest()));
  EXPECT_FLOAT_EQ(renderer.state().view.top_down_zoom, 1.0f);
  // A point of the canvas off its centre: 900, 250 lies in the top-down panel's canvas.
  const cv::Point2f mouse(900, 250);
  renderer.Render(session->Input(session->sink().Latest()), 2, mouse, 3.0f);
  EXPECT_NEAR(renderer.state().view.top_down_zoom, 1.728f, 1e-4);
  const cv::Point2d pan = renderer.state().view.top_down_pan_m;
  EXPECT_GT(std::hypot(pan.x, pan.y), 0.05) << "zoomed about the mouse, not the origin";
  // The wheel elsewhere (over a camera image) leaves the view alone.
  renderer.Render(session->Input(session->sink().Latest()), 2, cv::Point2f(100, 150), 3.0f);
  EXPECT_NEAR(renderer.state().view.top_down_zoom, 1.728f, 1e-4);
}

// The 3D view: the default scene's cube, in front of the left camera, stands in the robot panel
// as obstacle-red points.
TEST(SnapshotTest, The3dViewShowsTheClassifiedPoints) {
  const std::unique_ptr<Session> session = DefaultSceneAfter(3);
  const cv::Size size(1280, 720);
  OffscreenDashboard renderer(size, MonitorOptions());
  auto red_in_robot_panel = [&](RobotPanelTab tab) {
    renderer.state().view.select_robot_tab = tab;
    const cv::Mat image = renderer.Render(session->Input(session->sink().Latest()));
    const cv::Mat panel = image(cv::Rect(640, 0, 640, 330));
    int red = 0;
    for (int y = 0; y < panel.rows; ++y) {
      for (int x = 0; x < panel.cols; ++x)
        red += panel.at<cv::Vec3b>(y, x) == cv::Vec3b(30, 30, 225);
    }
    return red;
  };
  EXPECT_GT(red_in_robot_panel(RobotPanelTab::k3d), 100);
  EXPECT_LT(red_in_robot_panel(RobotPanelTab::kTopDown), 20)
      << "the top-down view has no class colours";
}

// With first_image: amplitude, a camera's first image is its amplitude in grey, pixel for pixel.
TEST(SnapshotTest, TheFirstImageCanBeTheAmplitude) {
  const std::unique_ptr<Session> session = DefaultSceneAfter(2);
  MonitorOptions display;
  display.first_image = FirstImage::kAmplitude;
  OffscreenDashboard renderer(cv::Size(1280, 720), display);
  const robot::CycleSnapshot& s = session->sink().Latest();
  const cv::Mat image = renderer.Render(session->Input(s));
  const ImagePlacement& first = Placement(renderer.state(), 1, CameraImage::kDepth);
  const cv::Mat_<float>& amplitude = s.frames[1].amplitude;
  for (int v = 0; v < amplitude.rows; v += 7) {
    for (int u = 0; u < amplitude.cols; u += 7) {
      ASSERT_EQ(ColourAt(image, first, {u, v}),
                AmplitudeColor(amplitude(v, u), display.amplitude_min, display.amplitude_max))
          << u << "," << v;
    }
  }
}

}  // namespace
}  // namespace tofguard::monitor
