// The deadline decorators (hw/deadline_sensors.h): a call that returns in time passes through
// unchanged, a hung driver costs one timeout and then refuses at once, its late data never
// reaches the caller, and the driver's own errors keep their message.
#include "hw/deadline_sensors.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot_model.h"

namespace tofguard::hw {
namespace {

using ::testing::HasSubstr;

constexpr double kTimeoutS = 0.03;

// A camera driver that fills a 4x3 frame with its cycle number, and on request blocks in
// Acquire until released, throws, or reports no frame.
class TestCamera : public TofCamera {
 public:
  TestCamera() { config_.name = "left"; }
  const CameraConfig& config() const override { return config_; }
  void SetIntegrationTime(double seconds) override { integration_s = seconds; }
  void SetFrameRate(double) override {}
  void SetTriggerMode(TriggerMode) override {}
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override {
    frame->distance_m.create(3, 4);
    frame->amplitude.create(3, 4);
    frame->intensity.create(3, 4);
    frame->distance_m.setTo(static_cast<float>(cycle));
    StampFrame(0, cycle, timing, frame);
    if (cycle == hang_at) {
      std::unique_lock<std::mutex> lock(mutex_);
      released_cv_.wait(lock, [this] { return released_; });
    }
    if (cycle == throw_at) throw std::runtime_error("USB transfer failed");
    return cycle != no_frame_at;
  }
  void Release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      released_ = true;
    }
    released_cv_.notify_all();
  }
  uint64_t hang_at = ~0ull;
  uint64_t throw_at = ~0ull;
  uint64_t no_frame_at = ~0ull;
  double integration_s = 0.0;

 private:
  CameraConfig config_;
  std::mutex mutex_;
  std::condition_variable released_cv_;
  bool released_ = false;
};

TEST(DeadlineCameraTest, PassesFramesAndConfigurationThrough) {
  TestCamera device;
  DeadlineCamera camera(&device, kTimeoutS);
  EXPECT_EQ(camera.config().name, "left");
  camera.SetIntegrationTime(450e-6);
  EXPECT_EQ(device.integration_s, 450e-6);
  TofFrame frame;
  for (uint64_t cycle = 0; cycle < 5; ++cycle) {
    ExposureTiming timing;
    timing.exposure_start_ns = static_cast<int64_t>(cycle) * 100;
    ASSERT_TRUE(camera.Acquire(cycle, timing, &frame));
    EXPECT_EQ(frame.cycle, cycle);
    EXPECT_EQ(frame.exposure_start_ns, timing.exposure_start_ns);
    ASSERT_EQ(frame.distance_m.rows, 3);
    EXPECT_EQ(frame.distance_m(2, 3), static_cast<float>(cycle));
  }
  EXPECT_EQ(camera.timeouts(), 0u);
}

TEST(DeadlineCameraTest, ReusesItsBuffersOnceBothAreSized) {
  TestCamera device;
  DeadlineCamera camera(&device, kTimeoutS);
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(0, {}, &frame));
  ASSERT_TRUE(camera.Acquire(1, {}, &frame));
  const float* a = frame.distance_m[0];
  ASSERT_TRUE(camera.Acquire(2, {}, &frame));
  const float* b = frame.distance_m[0];
  EXPECT_NE(a, b) << "the two buffers alternate";
  ASSERT_TRUE(camera.Acquire(3, {}, &frame));
  EXPECT_EQ(frame.distance_m[0], a) << "and are reused, not reallocated";
}

TEST(DeadlineCameraTest, AHungDriverCostsOneTimeoutThenIsRefusedAtOnceUntilItReturns) {
  TestCamera device;
  device.hang_at = 1;
  DeadlineCamera camera(&device, kTimeoutS);
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(0, {}, &frame));
  try {
    camera.Acquire(1, {}, &frame);
    FAIL() << "a hung call must not return a frame";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("camera left: Acquire did not return within 30 ms"));
  }
  EXPECT_EQ(frame.cycle, 0u) << "the caller's frame is untouched";
  try {
    camera.Acquire(2, {}, &frame);
    FAIL() << "the driver is still inside the hung call";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("still inside an Acquire"));
  }
  EXPECT_EQ(camera.timeouts(), 1u);
  EXPECT_EQ(camera.refused_busy(), 1u);

  device.Release();
  // The hung call's late frame (cycle 1) is discarded; the next call is passed on again. The
  // driver may take a moment to leave the hung call: until then calls are refused at once.
  uint64_t cycle = 3;
  while (true) {
    try {
      ASSERT_TRUE(camera.Acquire(cycle, {}, &frame));
      break;
    } catch (const std::runtime_error& e) {
      ASSERT_THAT(e.what(), HasSubstr("still inside an Acquire"));
      ++cycle;
    }
  }
  EXPECT_EQ(frame.cycle, cycle);
  EXPECT_EQ(frame.distance_m(0, 0), static_cast<float>(cycle));
  EXPECT_EQ(camera.timeouts(), 1u);
}

TEST(DeadlineCameraTest, DriverErrorsAndMissingFramesReachTheCaller) {
  TestCamera device;
  device.throw_at = 1;
  device.no_frame_at = 2;
  DeadlineCamera camera(&device, kTimeoutS);
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(0, {}, &frame));
  try {
    camera.Acquire(1, {}, &frame);
    FAIL() << "the driver threw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "USB transfer failed");
  }
  EXPECT_FALSE(camera.Acquire(2, {}, &frame));
  EXPECT_EQ(frame.cycle, 0u) << "no frame: the caller's is untouched";
  EXPECT_TRUE(camera.Acquire(3, {}, &frame));
  EXPECT_EQ(camera.timeouts(), 0u);
}

TEST(DeadlineCameraTest, RefusesANonsensicalTimeout) {
  TestCamera device;
  EXPECT_THROW(DeadlineCamera(&device, 0.0), std::invalid_argument);
  EXPECT_THROW(DeadlineCamera(&device, -1.0), std::invalid_argument);
}

// A device whose thread gets no CPU until the test opens the gate (SCHED_IDLE under load, say):
// a call arrives while it is not waiting for one.
class StarvedDevice final : public DeadlineCaller {
 public:
  StarvedDevice() : DeadlineCaller("camera starved", kTimeoutS) { Start(); }
  ~StarvedDevice() {
    Open();
    Stop();
  }
  bool Acquire() {
    return Call([] {});
  }
  void Open() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    opened_.notify_all();
  }
  int invoked() const { return invoked_.load(); }

 private:
  void BeforeWaiting() override {
    std::unique_lock<std::mutex> lock(mutex_);
    opened_.wait(lock, [this] { return open_; });
  }
  bool Invoke() override {
    ++invoked_;
    return true;
  }
  std::mutex mutex_;
  std::condition_variable opened_;
  bool open_ = false;
  std::atomic<int> invoked_{0};
};

TEST(DeadlineCallerTest, ACallGivenUpOnBeforeTheDeviceTookItIsWithdrawnNotLeftRefused) {
  StarvedDevice device;
  try {
    device.Acquire();
    FAIL() << "the device thread never took the call";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("did not return within 30 ms"));
  }
  EXPECT_FALSE(device.busy()) << "nothing runs inside the device";
  device.Open();  // the starvation ends
  EXPECT_TRUE(device.Acquire()) << "a starved thread must not leave the device refused for good";
  EXPECT_TRUE(device.Acquire());
  EXPECT_EQ(device.invoked(), 2) << "the withdrawn call never ran";
  EXPECT_EQ(device.timeouts(), 1u);
  EXPECT_EQ(device.refused_busy(), 0u);
}

TEST(DeadlineCameraTest, ACallThatReturnsAfterItsDeadlineLeavesLaterCallsPassedOn) {
  TestCamera device;
  device.hang_at = 1;
  DeadlineCamera camera(&device, kTimeoutS);
  TofFrame frame;
  EXPECT_THROW(camera.Acquire(1, {}, &frame), std::runtime_error);
  device.Release();  // the call returns, late
  while (camera.busy()) std::this_thread::yield();
  for (uint64_t cycle = 2; cycle < 6; ++cycle) {
    ASSERT_TRUE(camera.Acquire(cycle, {}, &frame));
    EXPECT_EQ(frame.cycle, cycle);
  }
  EXPECT_EQ(camera.timeouts(), 1u);
}

class TestLaser : public LaserScanner {
 public:
  const LaserConfig& config() const override { return config_; }
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    scan->cycle = cycle;
    scan->stamp_ns = stamp_ns;
    scan->ranges_m.assign(5, static_cast<float>(cycle));
    return true;
  }

 private:
  LaserConfig config_;
};

TEST(DeadlineLaserTest, PassesScansThrough) {
  TestLaser device;
  DeadlineLaser laser(&device, kTimeoutS);
  LaserScan scan;
  for (uint64_t cycle = 0; cycle < 3; ++cycle) {
    ASSERT_TRUE(laser.Acquire(cycle, 7 + static_cast<int64_t>(cycle), &scan));
    EXPECT_EQ(scan.cycle, cycle);
    EXPECT_EQ(scan.stamp_ns, 7 + static_cast<int64_t>(cycle));
    ASSERT_EQ(scan.ranges_m.size(), 5u);
    EXPECT_EQ(scan.ranges_m[4], static_cast<float>(cycle));
  }
}

}  // namespace
}  // namespace tofguard::hw
