// The ROS 2 sources in one process: tofguard's own driver publisher (hw/ros2/ros2_publishers.h)
// writes, a source (hw/ros2/ros2_sensors.h) reads, on loopback (config/dds/cyclonedds_loopback.xml)
// and a domain of its own.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "hw/ros2/dds.h"
#include "hw/ros2/ros2_publishers.h"
#include "hw/ros2/ros2_sensors.h"
#include "hw/sensors.h"

namespace tofguard::hw::ros2 {
namespace {

constexpr int kDomain = 45;

LaserConfig Laser() {
  LaserConfig laser;
  laser.beams = 31;
  laser.first_angle_rad = -0.5;
  laser.angle_step_rad = 1.0 / 30.0;
  laser.max_range_m = 4.0;
  return laser;
}

LaserScan ScanOf(float range_m) {
  LaserScan scan;
  scan.ranges_m.assign(31, range_m);
  return scan;
}

// Publishes until `done()` or 5 s, a message every 20 ms (the reader may match late).
template <typename Publish, typename Done>
bool PublishUntil(Publish&& publish, Done&& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < until) {
    publish();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (done()) return true;
  }
  return false;
}

// A driver whose first scan is stamped 10 s ahead (a wrong clock) gives the laser its geometry,
// but that scan must not become the kept one: it would hide every real scan until its stamp came
// (found by audit: 103 of 103 scans stops).
TEST(Ros2SourceTest, AFutureStampedFirstScanGivesTheGeometryButIsNotKept) {
  const Participant participant(
      kDomain, std::string(TOFGUARD_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml");
  Ros2Options options;
  options.odometry.topic = "";
  const SystemClock clock;
  const StampPolicy stamps{&clock, 0.25, 0.05};
  Ros2Laser laser(participant, Laser(), options.laser, options.laser_frame_id, stamps, 0.3);
  EXPECT_EQ(laser.timeout_s(), 0.3);
  Ros2SensorPublisher publisher(participant, {}, options);
  ASSERT_TRUE(publisher.WaitForSubscribers(5.0));

  const LaserScan future = ScanOf(1.0f);
  publisher.PublishLaser(future, Laser(), clock.NowNs() + 10'000'000'000, 0.1f);
  ASSERT_EQ(laser.Connect(5.0), "");
  EXPECT_EQ(laser.config().beams, 31);
  EXPECT_EQ(laser.counters().refused[static_cast<int>(Refusal::kFuture)].load(), 1u);
  LaserScan got;
  EXPECT_FALSE(laser.Acquire(0, 0, &got)) << "the future scan was kept";

  // A real scan is taken at once.
  const LaserScan real = ScanOf(2.0f);
  int64_t stamp = 0;
  EXPECT_TRUE(PublishUntil(
      [&] {
        stamp = clock.NowNs();
        publisher.PublishLaser(real, Laser(), stamp, 0.1f);
      },
      [&] { return laser.Acquire(1, 0, &got); }));
  ASSERT_EQ(got.ranges_m.size(), 31u);
  EXPECT_EQ(got.ranges_m[0], 2.0f);
  EXPECT_GT(got.stamp_ns, clock.NowNs() - 1'000'000'000);
}

// nav_msgs/Odometry as the engine's odometry source (the obstacle memory's): the pose with its
// yaw from the quaternion, the timeout the engine checks it against, and an odometry in another
// frame refused.
TEST(Ros2SourceTest, OdometryIsTheEnginesOdometrySource) {
  const Participant participant(
      kDomain, std::string(TOFGUARD_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml");
  Ros2Options options;
  const SystemClock clock;
  const StampPolicy stamps{&clock, 0.25, 0.05};
  Ros2Odometry odometry(participant, options.odometry, options.odometry_frame_id, stamps, 0.4);
  OdometrySource& source = odometry;
  EXPECT_DOUBLE_EQ(source.timeout_s(), 0.4);
  OdometryPose pose;
  EXPECT_FALSE(source.Read(0, 0, &pose)) << "nothing arrived yet";
  EXPECT_FALSE(pose.valid);

  Ros2SensorPublisher publisher(participant, {}, options);  // only its odometry is read here
  OdometrySample sent;
  sent.valid = true;
  sent.x_m = 1.0;
  sent.y_m = 2.0;
  sent.yaw_rad = 0.5;
  ASSERT_TRUE(PublishUntil(
      [&] {
        sent.stamp_ns = clock.NowNs();
        publisher.PublishOdometry(sent, "base_link");
      },
      [&] { return source.Read(1, 0, &pose); }));
  EXPECT_TRUE(pose.valid);
  EXPECT_DOUBLE_EQ(pose.x_m, 1.0);
  EXPECT_DOUBLE_EQ(pose.y_m, 2.0);
  EXPECT_NEAR(pose.yaw_rad, 0.5, 1e-9);
  EXPECT_GT(pose.stamp_ns, clock.NowNs() - 1'000'000'000);

  // An odometry in another frame is refused and counted; the pose stays the last good one.
  Ros2Options other = options;
  other.odometry_frame_id = "map";
  Ros2SensorPublisher wrong(participant, {}, other);
  sent.x_m = 5.0;
  EXPECT_TRUE(PublishUntil(
      [&] {
        sent.stamp_ns = clock.NowNs();
        wrong.PublishOdometry(sent, "base_link");
      },
      [&] {
        EXPECT_TRUE(source.Read(2, 0, &pose));  // takes what arrived
        return odometry.counters().refused[static_cast<int>(Refusal::kFrameId)].load() > 0;
      }));
  EXPECT_DOUBLE_EQ(pose.x_m, 1.0);
}

TofFrame FlatFrame(const CameraConfig& camera) {
  TofFrame frame;
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  frame.distance_m = cv::Mat_<float>(h, w, 1.5f);
  frame.amplitude = cv::Mat_<float>(h, w, 800.0f);
  frame.intensity = cv::Mat_<float>(h, w, 900.0f);
  return frame;
}

// A driver that starts sending other optics (another K) has frames whose rays tofguard's
// geometry no longer matches: they are refused and counted until its CameraInfo is the one
// connected again. A CameraInfo in another frame is counted, never taken.
TEST(Ros2SourceTest, FramesAreRefusedWhileTheCameraInfoDiffersFromTheConnectedOne) {
  const Participant participant(
      kDomain + 1, std::string(TOFGUARD_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml");
  Ros2Options options;
  options.odometry.topic = "";
  CameraConfig camera;
  camera.name = "left";
  const Ros2CameraTopics topics = options.CameraTopics(0, camera.name);
  const SystemClock clock;
  Ros2Camera source(participant, camera, topics, StampPolicy{&clock, 0.25, 0.05});
  Ros2SensorPublisher driver(participant, {camera}, options);
  CameraConfig other = camera;
  other.intrinsics.fov_h_rad *= 1.2;
  Ros2SensorPublisher other_optics(participant, {other}, options);
  Ros2Options wrong_frame_options = options;
  Ros2CameraTopics wrong_frame = topics;
  wrong_frame.frame_id = "elsewhere";
  wrong_frame_options.cameras = {wrong_frame};
  Ros2SensorPublisher wrong_frame_driver(participant, {camera}, wrong_frame_options);
  // (No laser reader here, so the publishers' WaitForSubscribers would wait for ever.)
  const TofFrame frame = FlatFrame(camera);
  ASSERT_TRUE(PublishUntil([&] { driver.PublishCamera(0, frame, clock.NowNs()); },
                           [&] { return source.Connect(0.02).empty(); }));
  TofFrame got;
  uint64_t cycle = 0;
  auto delivered = [&](Ros2SensorPublisher& publisher) {
    bool ok = false;
    PublishUntil([&] { publisher.PublishCamera(0, frame, clock.NowNs()); },
                 [&] { return (ok = source.Acquire(++cycle, {}, &got)); });
    return ok;
  };
  EXPECT_TRUE(delivered(driver));
  const auto refused = [&](Refusal r) {
    return source.counters().refused[static_cast<int>(r)].load();
  };
  // The other optics' frames have the same size and would decode: only the CameraInfo tells.
  EXPECT_TRUE(PublishUntil([&] { other_optics.PublishCamera(0, frame, clock.NowNs()); },
                           [&] {
                             source.Acquire(++cycle, {}, &got);
                             return refused(Refusal::kCameraInfo) > 0;
                           }));
  bool refused_all = true;
  for (int i = 0; i < 5; ++i) {
    other_optics.PublishCamera(0, frame, clock.NowNs());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    refused_all = refused_all && !source.Acquire(++cycle, {}, &got);
  }
  EXPECT_TRUE(refused_all);
  EXPECT_TRUE(delivered(driver)) << "the connected optics again";
  const uint64_t frame_id_before = refused(Refusal::kFrameId);
  wrong_frame_driver.PublishCamera(0, frame, clock.NowNs());
  EXPECT_TRUE(PublishUntil([] {},
                           [&] {
                             source.Acquire(++cycle, {}, &got);
                             return refused(Refusal::kFrameId) > frame_id_before;
                           }));
}

// A Cyclone XML that is not where the config says is named, with where it was looked for.
TEST(Ros2SourceTest, AMissingDdsConfigIsNamedWithTheDirectoryItWasLookedIn) {
  try {
    const Participant participant(kDomain, "no/such/cyclonedds.xml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'no/such/cyclonedds.xml': cannot open it"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("working directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tofguard::hw::ros2
