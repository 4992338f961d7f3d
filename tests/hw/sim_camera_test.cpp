#include "hw/sim_camera.h"

#include <cmath>
#include <complex>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/robot_model.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultCamera;
using testing::ForwardCamera;
using testing::SceneFromYaml;

constexpr double kL = 7.49481145;  // c / (2 * 20 MHz)

// Eq. 4.2, dL = L / sqrt(8) * sqrt(I) / (2 A).
double RangeUncertainty(float amplitude, float intensity) {
  return kL / std::sqrt(8.0) * std::sqrt(intensity) / (2.0 * amplitude);
}

// An ideal camera (no systematic, multipath, scattering, saturation or interference errors)
// without noise: the radiometry and phasor sums alone.
SimOptions NoiseFree() {
  SimOptions o = IdealSimOptions();
  o.noise_scale = 0.0;
  return o;
}

TofFrame Render(const CameraConfig& config, std::shared_ptr<const Scene> scene,
                const SimOptions& options, uint64_t cycle = 0) {
  SimTofCamera camera(config, std::move(scene), options);
  TofFrame frame;
  EXPECT_TRUE(camera.Acquire(cycle, ExposureTiming{}, &frame));
  return frame;
}

// A wall across the forward camera's view with its near face at x = face_m.
std::string WallAt(double face_m, double reflectivity = 0.5) {
  return "walls:\n  - {x1_m: " + std::to_string(face_m + 0.05) +
         ", y1_m: -20, x2_m: " + std::to_string(face_m + 0.05) +
         ", y2_m: 20, height_m: 20, thickness_m: 0.1, " +
         "reflectivity: " + std::to_string(reflectivity) + "}\n";
}

bool SameImage(const cv::Mat_<float>& a, const cv::Mat_<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data, b.data, a.total() * sizeof(float)) == 0;
}

TEST(SimTofCameraTest, IdealFlatFloorPixelsReadTheFloorRangeWithinFourSigma) {
  const CameraConfig config = DefaultCamera(true);
  const SimOptions options = IdealSimOptions();
  const TofFrame frame = Render(config, std::make_shared<const Scene>(), options);
  const PixelGeometry geometry = ComputePixelGeometry(config.intrinsics, config.mount);
  int outside = 0;
  double bias = 0.0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const double sd =
          options.noise_scale * RangeUncertainty(frame.amplitude(v, u), frame.intensity(v, u));
      const double error = frame.distance_m(v, u) - geometry.floor_range_m(v, u);
      if (std::abs(error) > 4.0 * sd) ++outside;
      bias += error / 3072.0;
    }
  }
  EXPECT_LE(outside, 3);  // 4 sigma: 0.2 of 3072 pixels expected
  EXPECT_NEAR(bias, 0.0, 0.002);
}

TEST(SimTofCameraTest, FloorNoiseAt62cmIsAbout1Point5cmAsInThesisTable4_1) {
  const CameraConfig config = DefaultCamera(true);
  SimTofCamera camera(config, std::make_shared<const Scene>(), SimOptions{});
  const PixelGeometry geometry = ComputePixelGeometry(config.intrinsics, config.mount);
  TofFrame frame;
  double sum = 0.0;
  double sum2 = 0.0;
  double dl_sum = 0.0;
  int n = 0;
  for (uint64_t cycle = 0; cycle < 10; ++cycle) {
    ASSERT_TRUE(camera.Acquire(cycle, ExposureTiming{}, &frame));
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 64; ++u) {
        const double floor = geometry.floor_range_m(v, u);
        if (floor < 0.60 || floor > 0.64) continue;
        const double error = frame.distance_m(v, u) - floor;
        sum += error;
        sum2 += error * error;
        dl_sum += RangeUncertainty(frame.amplitude(v, u), frame.intensity(v, u));
        ++n;
      }
    }
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n;
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.0146, 0.004);
  EXPECT_GT(dl_sum / n, 0.1);  // well below the thesis's dL thresholds 0.25 .. 0.5
  EXPECT_LT(dl_sum / n, 0.2);
}

TEST(SimTofCameraTest, BlackObjectAt60cmIsAboveTheDLThreshold) {
  const TofFrame frame = Render(ForwardCamera(0.5), SceneFromYaml(WallAt(0.6, 0.05)), SimOptions{});
  EXPECT_NEAR(frame.distance_m(23, 31), 0.6, 0.1);
  EXPECT_GT(RangeUncertainty(frame.amplitude(23, 31), frame.intensity(23, 31)), 0.4);
}

TEST(SimTofCameraTest, SameSeedAndCycleGiveBitIdenticalFramesWhateverTheCallOrder) {
  const CameraConfig config = DefaultCamera(false);
  const auto scene = std::make_shared<const Scene>();
  SimTofCamera first(config, scene, SimOptions{});
  SimTofCamera second(config, scene, SimOptions{});
  TofFrame a;
  TofFrame b;
  ASSERT_TRUE(first.Acquire(7, ExposureTiming{}, &a));
  ASSERT_TRUE(first.Acquire(3, ExposureTiming{}, &a));
  ASSERT_TRUE(second.Acquire(3, ExposureTiming{}, &b));
  EXPECT_TRUE(SameImage(a.distance_m, b.distance_m));
  EXPECT_TRUE(SameImage(a.amplitude, b.amplitude));
  EXPECT_TRUE(SameImage(a.intensity, b.intensity));
}

TEST(SimTofCameraTest, AnotherCycleGivesOtherNoise) {
  const CameraConfig config = DefaultCamera(true);
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(config, scene, SimOptions{}, 1);
  const TofFrame b = Render(config, scene, SimOptions{}, 2);
  EXPECT_GT(cv::countNonZero(a.distance_m != b.distance_m), 3000);
}

TEST(SimTofCameraTest, AnotherSeedGivesOtherNoise) {
  CameraConfig config = DefaultCamera(true);
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(config, scene, SimOptions{});
  config.seed += 1;
  const TofFrame b = Render(config, scene, SimOptions{});
  EXPECT_GT(cv::countNonZero(a.distance_m != b.distance_m), 3000);
}

TEST(SimTofCameraTest, TargetBeyondTheUnambiguousRangeReadsWrapped) {
  const TofFrame frame = Render(
      ForwardCamera(1.0), SceneFromYaml("floor: {reflectivity: 0}\n" + WallAt(9.0)), NoiseFree());
  EXPECT_NEAR(frame.distance_m(23, 31), 9.0 - kL, 0.005);  // 1.51 m, not 9 m
}

TEST(SimTofCameraTest, AmplitudeFallsWithTheSquareOfTheDistance) {
  const TofFrame near = Render(ForwardCamera(1.0), SceneFromYaml(WallAt(1.0)), NoiseFree());
  const TofFrame far = Render(ForwardCamera(1.0), SceneFromYaml(WallAt(2.0)), NoiseFree());
  EXPECT_NEAR(near.amplitude(23, 31) / far.amplitude(23, 31), 4.0, 0.01);
  EXPECT_NEAR(near.distance_m(23, 31), 1.0, 0.001);
  EXPECT_NEAR(far.distance_m(23, 31), 2.0, 0.001);
}

TEST(SimTofCameraTest, AmplitudeGrowsLinearlyWithIntegrationTime) {
  const auto scene = SceneFromYaml(WallAt(1.0));
  CameraConfig config = ForwardCamera(1.0);
  const TofFrame short_exposure = Render(config, scene, NoiseFree());
  config.integration_s = 1500e-6;
  const TofFrame long_exposure = Render(config, scene, NoiseFree());
  EXPECT_NEAR(long_exposure.amplitude(23, 31) / short_exposure.amplitude(23, 31), 1500.0 / 450.0,
              1e-3);
}

TEST(SimTofCameraTest, MixedPixelAtADepthEdgeReadsBetweenTheTwoDepths) {
  // A box face at x = 1.0 covers the left half of pixel u = 31 (its sub-rays at u = 30.75 hit
  // it, those at 31.25 pass it), a wall stands behind at 1.5 m.
  const CameraConfig config = ForwardCamera(1.0);
  const double edge_y = 0.5 / config.intrinsics.fx();  // pixel 31's centre line at x = 1
  const auto scene = SceneFromYaml(
      "boxes:\n  - {x_m: 1.1, y_m: " + std::to_string(edge_y + 0.5) +
      ", size_x_m: 0.2, size_y_m: 1.0, height_m: 3, reflectivity: 0.5}\n" + WallAt(1.5));
  const TofFrame frame = Render(config, scene, NoiseFree());
  EXPECT_NEAR(frame.distance_m(23, 30), 1.0, 0.002);
  EXPECT_NEAR(frame.distance_m(23, 32), 1.5, 0.002);
  // Two returns of amplitude 1 / 1^2 and two of 1 / 1.5^2, summed as phasors.
  const std::complex<double> sum =
      std::polar(1.0, 2 * M_PI * 1.0 / kL) + std::polar(1 / 2.25, 2 * M_PI * 1.5 / kL);
  const double expected = std::arg(sum) * kL / (2 * M_PI);
  EXPECT_NEAR(frame.distance_m(23, 31), expected, 0.003);
  EXPECT_GT(frame.distance_m(23, 31), 1.05);
  EXPECT_LT(frame.distance_m(23, 31), 1.45);
}

TEST(SimTofCameraTest, PixelWithoutAnyReturnReadsNaNAndZeroAmplitude) {
  CameraConfig config = ForwardCamera(1.0);
  config.mount.pitch_rad = -M_PI / 2;  // looking straight up, at nothing
  const SimOptions options;
  const TofFrame frame = Render(config, std::make_shared<const Scene>(), options);
  EXPECT_TRUE(std::isnan(frame.distance_m(10, 10)));
  EXPECT_EQ(frame.amplitude(10, 10), 0.0f);
  EXPECT_FLOAT_EQ(frame.intensity(10, 10), options.ambient_per_s * config.integration_s);
}

TEST(SimTofCameraTest, AcquireReusesTheFrameBuffers) {
  SimTofCamera camera(DefaultCamera(true), std::make_shared<const Scene>(), SimOptions{});
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(0, ExposureTiming{}, &frame));
  const uchar* distance = frame.distance_m.data;
  const uchar* amplitude = frame.amplitude.data;
  ASSERT_TRUE(camera.Acquire(1, ExposureTiming{}, &frame));
  EXPECT_EQ(frame.distance_m.data, distance);
  EXPECT_EQ(frame.amplitude.data, amplitude);
  EXPECT_EQ(frame.distance_m.rows, 48);
  EXPECT_EQ(frame.distance_m.cols, 64);
}

TEST(SimTofCameraTest, AcquireStampsTheFrameFromTheTimingAndFlagsOverlap) {
  const CameraConfig config = DefaultCamera(false);
  SimTofCamera camera(config, std::make_shared<const Scene>(), SimOptions{});
  ExposureTiming timing;
  timing.trigger_ns = 100;
  timing.exposure_start_ns = 200;
  timing.exposure_end_ns = 300;
  timing.ready_ns = 400;
  timing.overlap = true;
  TofFrame frame;
  ASSERT_TRUE(camera.Acquire(42, timing, &frame));
  EXPECT_EQ(frame.sensor_id, config.sensor_id);
  EXPECT_EQ(frame.cycle, 42u);
  EXPECT_EQ(frame.trigger_ns, 100);
  EXPECT_EQ(frame.exposure_start_ns, 200);
  EXPECT_EQ(frame.exposure_end_ns, 300);
  EXPECT_EQ(frame.ready_ns, 400);
  EXPECT_DOUBLE_EQ(frame.integration_s, 450e-6);
  EXPECT_EQ(frame.flags, kFrameExposureOverlap);
}

TEST(SimTofCameraTest, SettersValidateThePmdO3Limits) {
  SimTofCamera camera(DefaultCamera(true), std::make_shared<const Scene>(), SimOptions{});
  EXPECT_THROW(camera.SetIntegrationTime(0.0), std::invalid_argument);
  EXPECT_THROW(camera.SetIntegrationTime(5001e-6), std::invalid_argument);
  EXPECT_THROW(camera.SetFrameRate(26.0), std::invalid_argument);
  camera.SetIntegrationTime(5000e-6);
  camera.SetFrameRate(25.0);
  camera.SetTriggerMode(TriggerMode::kFreeRunning);
  EXPECT_DOUBLE_EQ(camera.integration_s(), 5000e-6);
  EXPECT_DOUBLE_EQ(camera.frame_rate_hz(), 25.0);
  EXPECT_EQ(camera.trigger_mode(), TriggerMode::kFreeRunning);
}

TEST(SimTofCameraTest, FixedPatternOffsetIsConstantOverCycles) {
  SimOptions options = NoiseFree();
  options.fixed_pattern_sd_m = 0.01;
  const CameraConfig config = DefaultCamera(true);
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(config, scene, options, 1);
  const TofFrame b = Render(config, scene, options, 2);
  const TofFrame clean = Render(config, scene, NoiseFree());
  EXPECT_TRUE(SameImage(a.distance_m, b.distance_m));
  EXPECT_GT(cv::countNonZero(a.distance_m != clean.distance_m), 3000);
}

}  // namespace
}  // namespace tofguard::hw
