// The remote monitor's stream in one process: what a robot's MonitorPublisher writes, a
// RemoteRobot on the same DDS domain joins into the same snapshot, and a message that does not
// fit the robot (a stranger on the topics) is refused, never shown. Domain 46 of its own.
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/yaml_reader.h"
#include "engine/engine.h"
#include "hw/ros2/dds.h"
#include "hw/ros2/messages.h"
#include "robot/config_file.h"
#include "robot/latest_snapshot_sink.h"
#include "robot/ros2_monitor_stream.h"
#include "robot/simulated_robot.h"

namespace tofguard::robot {
namespace {

constexpr int kDomain = 46;
const std::string kLoopback =
    std::string(TOFGUARD_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml";

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

bool SameFloats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Publishes `snapshot` every 20 ms until the remote side shows a cycle, at most 5 s.
const CycleSnapshot& Receive(MonitorPublisher* publisher, const CycleSnapshot& snapshot,
                             RemoteRobot* remote) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < until) {
    publisher->View(snapshot);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (remote->Latest().valid) break;
  }
  return remote->Latest();
}

class MonitorStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = LoadRobotConfig("", {"ros2.robot_name=bot"});
    robot_ = MakeSimulatedRobot(config_, LoadScene(""));
    std::string note;
    const std::optional<engine::FloorModels> models =
        PrepareFloorModels(config_, *robot_.scene, &note);
    engine_ = std::make_unique<engine::Engine>(
        config_, robot_.sensors(), engine::RunSettings{1, false}, models ? &*models : nullptr);
    engine_->AddSink(&sink_);
    engine_->AddSink(&small_sink_);
    engine_->Run(5);
    participant_ = std::make_unique<hw::ros2::Participant>(kDomain, kLoopback);
  }

  engine::RobotConfig config_;
  SimulatedRobot robot_;
  LatestSnapshotSink sink_;
  // As the stream's sink with ros2.monitor_max_pixels 300: 64 x 48 images go out as 16 x 12.
  LatestSnapshotSink small_sink_{0, kDefaultMinCopyInterval, 300};
  std::unique_ptr<engine::Engine> engine_;
  std::unique_ptr<hw::ros2::Participant> participant_;
};

TEST_F(MonitorStreamTest, TheRemoteSideShowsTheCycleThePublisherWrote) {
  MonitorPublisher publisher(*participant_, config_, &sink_, &engine_->live(),
                             engine_->StepNames());
  RemoteRobot remote(kDomain, kLoopback, "bot", 5.0);
  hw::ros2::MessageReader points(*participant_, hw::ros2::MessageType::kPoints,
                                 "/bot/tofguard/monitor/points",
                                 {hw::Ros2Qos::Reliability::kBestEffort, {}, 4});
  EXPECT_EQ(remote.config().cameras.size(), config_.cameras.size());
  EXPECT_EQ(remote.config().preset, config_.preset);
  EXPECT_EQ(remote.prefix(), "/bot/tofguard/monitor");

  const CycleSnapshot& sent = sink_.Latest();
  ASSERT_TRUE(sent.valid);
  const CycleSnapshot& got = Receive(&publisher, sent, &remote);
  ASSERT_TRUE(got.valid);
  EXPECT_EQ(got.cycle, sent.cycle);
  EXPECT_EQ(got.timing.start_ns, sent.timing.start_ns);
  EXPECT_DOUBLE_EQ(got.latency_s, sent.latency_s);
  ASSERT_EQ(got.camera_count(), sent.camera_count());
  for (int c = 0; c < sent.camera_count(); ++c) {
    SCOPED_TRACE(c);
    EXPECT_TRUE(SameBytes(got.frames[c].distance_m, sent.frames[c].distance_m));
    EXPECT_TRUE(SameBytes(got.frames[c].amplitude, sent.frames[c].amplitude));
    EXPECT_TRUE(SameBytes(got.frames[c].intensity, sent.frames[c].intensity));
    EXPECT_TRUE(SameBytes(got.results[c].distance_m, sent.results[c].distance_m));
    EXPECT_TRUE(SameBytes(got.results[c].dl_m, sent.results[c].dl_m));
    EXPECT_TRUE(SameBytes(got.results[c].classes, sent.results[c].classes));
    EXPECT_TRUE(SameFloats(got.results[c].beam_range_m, sent.results[c].beam_range_m));
    EXPECT_EQ(got.results[c].class_count, sent.results[c].class_count);
    EXPECT_EQ(got.frame_ok[c], sent.frame_ok[c]);
    EXPECT_DOUBLE_EQ(got.frames[c].integration_s, sent.frames[c].integration_s);
  }
  EXPECT_TRUE(SameFloats(got.scan.range_m, sent.scan.range_m));
  EXPECT_TRUE(SameFloats(got.scan.laser_range_m, sent.scan.laser_range_m));
  EXPECT_TRUE(SameFloats(got.scan.tof_range_m, sent.scan.tof_range_m));
  EXPECT_EQ(got.scan.tof_sensor, sent.scan.tof_sensor);
  EXPECT_EQ(got.scan.source, sent.scan.source);
  EXPECT_EQ(got.scan.degraded, sent.scan.degraded);
  EXPECT_EQ(got.scan.remembered, sent.scan.remembered);
  EXPECT_DOUBLE_EQ(got.scan.max_speed_mps, sent.scan.max_speed_mps);
  EXPECT_DOUBLE_EQ(got.scan.reaction_time_s, sent.scan.reaction_time_s);
  EXPECT_EQ(got.truth.valid, sent.truth.valid);
  EXPECT_TRUE(SameFloats(got.truth.hazard_range_m, sent.truth.hazard_range_m));
  for (size_t j = 0; j < sent.sources.size(); ++j) {
    SCOPED_TRACE(j);
    EXPECT_EQ(got.sources[j].delivered, sent.sources[j].delivered);
    EXPECT_EQ(got.sources[j].failed, sent.sources[j].failed);
    EXPECT_EQ(got.sources[j].fault, sent.sources[j].fault);
    EXPECT_EQ(got.sources[j].used, sent.sources[j].used);
    EXPECT_EQ(got.sources[j].last_ok_wall_ns == 0, sent.sources[j].last_ok_wall_ns == 0);
  }
  EXPECT_EQ(remote.step_names(), engine_->StepNames());
  EXPECT_EQ(got.step_ns, sent.step_ns);
  EXPECT_EQ(remote.latency().count, sink_.latency().count);
  EXPECT_EQ(remote.cycles_refused(), 0u);
  // The classified points, as /tofguard/points has them: the cube's obstacle pixels among them.
  hw::ros2::PointsMessage cloud;
  points.Take(std::function<void(hw::ros2::PointsMessage &&)>(
      [&](hw::ros2::PointsMessage&& m) { cloud = std::move(m); }));
  EXPECT_EQ(cloud.stamp_ns, sent.timing.start_ns);
  EXPECT_EQ(cloud.frame_id, config_.ros2.laser_frame_id);
  int obstacles = 0;
  for (const hw::ros2::CloudPoint& p : cloud.points) {
    obstacles += p.pixel_class == static_cast<uint8_t>(PixelClass::kObstacle);
  }
  EXPECT_GT(obstacles, 100);
}

// Large images go out as every n-th pixel; the monitor shows each as the n x n block it stands
// for, at the camera's size, and says so.
TEST_F(MonitorStreamTest, ADecimatedImageIsShownAtTheCamerasSize) {
  MonitorPublisher publisher(*participant_, config_, &small_sink_, &engine_->live(),
                             engine_->StepNames());
  RemoteRobot remote(kDomain, kLoopback, "bot", 5.0);
  const CycleSnapshot& full = sink_.Latest();
  const CycleSnapshot& sent = small_sink_.Latest();
  ASSERT_EQ(sent.cycle, full.cycle);
  const CycleSnapshot& got = Receive(&publisher, sent, &remote);
  ASSERT_TRUE(got.valid);
  EXPECT_EQ(remote.cycles_refused(), 0u);
  for (int c = 0; c < sent.camera_count(); ++c) {
    SCOPED_TRACE(c);
    EXPECT_EQ(sent.image_step[c], 4);
    EXPECT_EQ(sent.frames[c].distance_m.size(), cv::Size(16, 12));
    EXPECT_EQ(got.image_step[c], 4);
    const cv::Mat_<float>& depth = got.frames[c].distance_m;
    const cv::Mat_<uint8_t>& classes = got.results[c].classes;
    ASSERT_EQ(depth.size(), full.frames[c].distance_m.size());
    ASSERT_EQ(classes.size(), full.results[c].classes.size());
    int differ = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const int v0 = v / 4 * 4, u0 = u / 4 * 4;
        differ += std::memcmp(&depth(v, u), &full.frames[c].distance_m(v0, u0), 4) != 0;
        differ += classes(v, u) != full.results[c].classes(v0, u0);
      }
    }
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(got.results[c].class_count, full.results[c].class_count) << "the robot's counts";
  }
}

// Options applied on the robot reach the monitor: the config goes out again when one differs.
TEST_F(MonitorStreamTest, ChangedProcessingOptionsSendTheConfigAgain) {
  MonitorPublisher publisher(*participant_, config_, &sink_, &engine_->live(),
                             engine_->StepNames());
  RemoteRobot remote(kDomain, kLoopback, "bot", 5.0);
  ASSERT_TRUE(Receive(&publisher, sink_.Latest(), &remote).valid);
  ASSERT_EQ(remote.config().processing.smoothing.kernel, 5);
  CycleSnapshot changed = sink_.Latest();
  changed.options.smoothing.kernel = 3;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < until &&
         remote.config().processing.smoothing.kernel != 3) {
    publisher.View(changed);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    remote.Latest();
  }
  EXPECT_EQ(remote.config().processing.smoothing.kernel, 3);
  EXPECT_EQ(remote.cycles_refused(), 0u);
}

TEST_F(MonitorStreamTest, AnImageThatDoesNotFitTheCameraIsNeverShown) {
  MonitorPublisher publisher(*participant_, config_, &sink_, &engine_->live(),
                             engine_->StepNames());
  RemoteRobot remote(kDomain, kLoopback, "bot", 5.0);
  // A stranger writes a 3x3 depth image for the left camera with every cycle's stamp, after
  // the robot's own: the newest of that stamp is the stranger's.
  hw::ros2::MessageWriter stranger(*participant_, hw::ros2::MessageType::kImage,
                                   remote.prefix() + "/" + config_.cameras[0].name + "/depth",
                                   {hw::Ros2Qos::Reliability::kBestEffort, {}, 4});
  const CycleSnapshot& sent = sink_.Latest();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < until && remote.cycles_refused() == 0) {
    publisher.View(sent);
    hw::ros2::ImageMessage bad{sent.timing.start_ns, "left", cv::Mat(3, 3, CV_32FC1, 1.0f)};
    stranger.Write(bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    remote.Latest();
  }
  EXPECT_GT(remote.cycles_refused(), 0u);
  EXPECT_FALSE(remote.Latest().valid);
}

// A config that does not parse, arriving after the robot's, leaves the one in use.
TEST_F(MonitorStreamTest, ABrokenConfigLaterKeepsTheOneInUse) {
  MonitorPublisher publisher(*participant_, config_, &sink_, &engine_->live(),
                             engine_->StepNames());
  RemoteRobot remote(kDomain, kLoopback, "bot", 5.0);
  hw::ros2::MessageWriter stranger(
      *participant_, hw::ros2::MessageType::kString, remote.prefix() + "/robot_config",
      {hw::Ros2Qos::Reliability::kReliable, hw::Ros2Qos::Durability::kTransientLocal, 1});
  stranger.Write(std::string("cameras: [unclosed"));
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < until && remote.cycles_refused() == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    remote.Latest();
  }
  EXPECT_EQ(remote.cycles_refused(), 1u);
  EXPECT_EQ(remote.config().cameras.size(), config_.cameras.size());
  EXPECT_TRUE(Receive(&publisher, sink_.Latest(), &remote).valid) << "it goes on";
}

TEST(MonitorStreamConnectTest, NoRobotOnTheDomainIsAClearError) {
  try {
    RemoteRobot remote(kDomain, kLoopback, "nobody", 0.3);
    FAIL() << "connected to no robot";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nobody/tofguard/monitor/robot_config"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tofguard::robot
