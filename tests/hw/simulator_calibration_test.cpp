// The simulator measured the way the thesis measured its camera (Tables 4.1-4.7), with the
// default robot's left camera and the default SimOptions, against the thesis's numbers. The
// table in docs/simulator.md is what
//   build/tests_hw --gtest_filter='SimulatorCalibration*'
// prints; each test asserts that one simulated value lies within +/-35 % of the thesis's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot_model.h"
#include "hw/scene.h"
#include "hw/sim_camera.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultCamera;
using testing::SceneFile;

// The floor-calibration frame count of the thesis's chapter 5.
constexpr int kCalibrationFrames = 15;

struct Frames {
  PixelGeometry geometry;
  std::vector<TofFrame> frames;
};

// `count` frames of the left camera from cycle `first` on, at 450 us (thesis Tables 4.1-4.7).
Frames Record(const std::string& scene_file, int count, uint64_t first = 0) {
  const CameraConfig config = DefaultCamera(true);
  const auto scene = std::make_shared<const Scene>(LoadSceneFile(SceneFile(scene_file)));
  SimTofCamera camera(config, scene, SimOptions{});
  Frames out;
  out.geometry = ComputePixelGeometry(config.intrinsics, config.mount);
  out.frames.resize(count);
  for (int i = 0; i < count; ++i) {
    EXPECT_TRUE(camera.Acquire(first + i, ExposureTiming{}, &out.frames[i]));
  }
  return out;
}

// The thesis's smoothing: a 5 x 5 mean (Table 4.2) over the pixels that have a reading.
cv::Mat_<float> Mean5x5(const cv::Mat_<float>& in) {
  cv::Mat_<float> out(in.size(), kNaN);
  for (int v = 2; v < in.rows - 2; ++v) {
    for (int u = 2; u < in.cols - 2; ++u) {
      double sum = 0.0;
      int n = 0;
      for (int dv = -2; dv <= 2; ++dv) {
        for (int du = -2; du <= 2; ++du) {
          const float d = in(v + dv, u + du);
          if (std::isfinite(d)) {
            sum += d;
            ++n;
          }
        }
      }
      if (n > 0) out(v, u) = static_cast<float>(sum / n);
    }
  }
  return out;
}

// Per-pixel mean over frames [first, first + count): floor calibration (thesis 4.5.5.2).
cv::Mat_<float> PixelMean(const std::vector<TofFrame>& frames, int first, int count) {
  cv::Mat_<float> mean(frames[0].distance_m.size(), 0.0f);
  for (int i = first; i < first + count; ++i) mean += frames[i].distance_m / count;
  return mean;
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<size_t>(p * values.size()))];
}

// Temporal range sd of the floor pixels whose geometric range is within 2 cm of range_m: the
// RMS over those pixels of each pixel's sd over 30 frames (thesis Tables 4.1, 4.3: one pixel
// measured repeatedly).
double FloorNoiseSd(const Frames& f, double range_m) {
  const int n = static_cast<int>(f.frames.size());
  double sum_var = 0.0;
  int pixels = 0;
  for (int v = 0; v < f.geometry.height; ++v) {
    for (int u = 0; u < f.geometry.width; ++u) {
      if (std::abs(f.geometry.floor_range_m(v, u) - range_m) > 0.02) continue;
      double s = 0.0;
      double s2 = 0.0;
      for (const TofFrame& frame : f.frames) {
        s += frame.distance_m(v, u);
        s2 += frame.distance_m(v, u) * frame.distance_m(v, u);
      }
      sum_var += (s2 - s * s / n) / (n - 1);
      ++pixels;
    }
  }
  return std::sqrt(sum_var / pixels);
}

// Table 4.2: the largest error of one pixel at 60 cm over 22 frames, raw and 5 x 5 mean
// filtered, against that pixel's floor calibration (the mean of 15 earlier frames, raw or
// filtered likewise), averaged over the pixels at 58-62 cm: the expected maximum of 22 samples.
void MaxErrorAt60cm(double* raw_m, double* filtered_m) {
  constexpr int kSamples = 22;
  const Frames f = Record("flat_floor.yaml", kCalibrationFrames + kSamples, 1000);
  std::vector<cv::Mat_<float>> smoothed;
  for (const TofFrame& frame : f.frames) smoothed.push_back(Mean5x5(frame.distance_m));
  const cv::Mat_<float> raw_reference = PixelMean(f.frames, 0, kCalibrationFrames);
  cv::Mat_<float> filtered_reference(raw_reference.size(), 0.0f);
  for (int i = 0; i < kCalibrationFrames; ++i) {
    filtered_reference += smoothed[i] / kCalibrationFrames;
  }
  double raw_sum = 0.0;
  double filtered_sum = 0.0;
  int pixels = 0;
  for (int v = 2; v < f.geometry.height - 2; ++v) {
    for (int u = 2; u < f.geometry.width - 2; ++u) {
      if (std::abs(f.geometry.floor_range_m(v, u) - 0.60) > 0.02) continue;
      double raw_max = 0.0;
      double filtered_max = 0.0;
      for (int i = kCalibrationFrames; i < kCalibrationFrames + kSamples; ++i) {
        raw_max =
            std::max<double>(raw_max, std::abs(f.frames[i].distance_m(v, u) - raw_reference(v, u)));
        filtered_max =
            std::max<double>(filtered_max, std::abs(smoothed[i](v, u) - filtered_reference(v, u)));
      }
      raw_sum += raw_max;
      filtered_sum += filtered_max;
      ++pixels;
    }
  }
  *raw_m = raw_sum / pixels;
  *filtered_m = filtered_sum / pixels;
}

// Relative floor errors |d_T - d_M| / d_T of the pixels whose floor lies at 62-73 cm (the
// thesis's four pixels a-d, Tables 4.5-4.7), over 8 frames: d_T the geometric floor range
// (uncalibrated), or the mean of 15 frames of the calibration floor. mean = the mean relative
// error, max = its 97th percentile, which is what the maximum of the thesis's 4 x 8 samples
// estimates.
struct RelativeError {
  double mean = 0.0;
  double max = 0.0;
};
RelativeError FloorError(const std::string& calibration_scene, const std::string& scene,
                         bool calibrated) {
  constexpr int kSamples = 8;
  const Frames cal = Record(calibration_scene, kCalibrationFrames, 0);
  const Frames f = Record(scene, kSamples, 5000);
  const cv::Mat_<float> reference = PixelMean(cal.frames, 0, kCalibrationFrames);
  std::vector<double> errors;
  double sum = 0.0;
  for (int v = 0; v < f.geometry.height; ++v) {
    for (int u = 0; u < f.geometry.width; ++u) {
      const double floor = f.geometry.floor_range_m(v, u);
      if (floor < 0.62 || floor > 0.73) continue;
      const double expected = calibrated ? reference(v, u) : floor;
      for (const TofFrame& frame : f.frames) {
        const double e = std::abs(expected - frame.distance_m(v, u)) / expected;
        errors.push_back(e);
        sum += e;
      }
    }
  }
  return {sum / errors.size(), Percentile(errors, 0.97)};
}

// Mean signed error (geometry - measured) / geometry of the uncalibrated floor: > 0 = short.
double UncalibratedShortfall() {
  const Frames f = Record("flat_floor.yaml", 8, 5000);
  double sum = 0.0;
  int n = 0;
  for (int v = 0; v < f.geometry.height; ++v) {
    for (int u = 0; u < f.geometry.width; ++u) {
      const double floor = f.geometry.floor_range_m(v, u);
      if (floor < 0.62 || floor > 0.73) continue;
      for (const TofFrame& frame : f.frames) {
        sum += (floor - frame.distance_m(v, u)) / floor;
        ++n;
      }
    }
  }
  return sum / n;
}

void Row(const char* what, double thesis, double simulated) {
  std::printf("| %-58s | %7.2f | %9.2f | %+5.0f %% |\n", what, thesis, simulated,
              100.0 * (simulated - thesis) / thesis);
}

void ExpectWithin35Percent(double simulated, double thesis) {
  EXPECT_GE(simulated, 0.65 * thesis);
  EXPECT_LE(simulated, 1.35 * thesis);
}

// For the rows docs/simulator.md explains: the thesis's own tables disagree there.
void ExpectWithin(double simulated, double thesis, double low, double high) {
  EXPECT_GE(simulated, low * thesis);
  EXPECT_LE(simulated, high * thesis);
}

TEST(SimulatorCalibration, FloorNoiseAt62And73cmIsAsInTables4_1And4_3) {
  const Frames f = Record("flat_floor.yaml", 30);
  const double at62 = FloorNoiseSd(f, 0.62);
  const double at73 = FloorNoiseSd(f, 0.73);
  Row("floor range sd at 62 cm, cm (Table 4.1)", 1.46, 100 * at62);
  Row("floor range sd at 73 cm, cm (Table 4.3)", 3.76, 100 * at73);
  std::printf("  (simulated floor range sd at 85 cm: %.2f cm)\n", 100 * FloorNoiseSd(f, 0.85));
  ExpectWithin35Percent(100 * at62, 1.46);
  // 1 / d^3 and photon statistics let the sd grow at most 1.9 times from 62 to 73 cm; Table
  // 4.3 has 2.6 times Table 4.1 (docs/simulator.md).
  ExpectWithin(100 * at73, 3.76, 0.5, 1.35);
}

TEST(SimulatorCalibration, MeanFilterCutsTheMaxErrorAt60cmAsInTable4_2) {
  double raw = 0.0;
  double filtered = 0.0;
  MaxErrorAt60cm(&raw, &filtered);
  Row("max error at 60 cm over 22 frames, raw, cm (Table 4.2)", 4.21, 100 * raw);
  Row("max error at 60 cm over 22 frames, 5x5 mean, cm (Table 4.2)", 2.42, 100 * filtered);
  ExpectWithin35Percent(100 * raw, 4.21);
  ExpectWithin35Percent(100 * filtered, 2.42);
}

TEST(SimulatorCalibration, UncalibratedFloorReadsShortAsInTable4_5) {
  const double shortfall = UncalibratedShortfall();
  const RelativeError e = FloorError("flat_floor.yaml", "flat_floor.yaml", false);
  Row("uncalibrated floor, mean signed shortfall, % (Table 4.5)", 8.0, 100 * shortfall);
  Row("uncalibrated floor, max relative error, % (Table 4.5)", 13.0, 100 * e.max);
  ExpectWithin35Percent(100 * shortfall, 8.0);
  ExpectWithin35Percent(100 * e.max, 13.0);
}

TEST(SimulatorCalibration, CalibratedFloorErrorIsAsInTable4_6) {
  const RelativeError e = FloorError("flat_floor.yaml", "flat_floor.yaml", true);
  Row("calibrated floor, mean relative error, % (Table 4.6)", 2.0, 100 * e.mean);
  Row("calibrated floor, max relative error, % (Table 4.6)", 5.0, 100 * e.max);
  ExpectWithin35Percent(100 * e.mean, 2.0);
  // Table 4.6's readings scatter less (sd 0.8 cm) than Table 4.1's (1.46 cm), which the
  // simulator follows (docs/simulator.md).
  ExpectWithin(100 * e.max, 5.0, 0.65, 1.6);
}

TEST(SimulatorCalibration, OtherFloorCoveringBreaksTheCalibrationAsInTable4_7) {
  const RelativeError e = FloorError("flat_floor.yaml", "floor_covering.yaml", true);
  Row("calibrated, other floor covering, mean relative error, % (4.7)", 2.25, 100 * e.mean);
  Row("calibrated, other floor covering, max relative error, % (4.7)", 7.0, 100 * e.max);
  // The thesis's change moved one of its four pixels by 6 %, the others by 0-2 %; a uniform
  // covering moves all (docs/simulator.md).
  ExpectWithin(100 * e.mean, 2.25, 0.65, 1.6);
  ExpectWithin35Percent(100 * e.max, 7.0);
}

}  // namespace
}  // namespace tofguard::hw
