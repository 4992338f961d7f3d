// The RANSAC floor plane (SPEC §3 step 4, set C) at the O3's 64 x 48 and a 640 x 480 sensor:
// the tuned fit (MSAC, mount prior, refit, early stop; the defaults) against plain RANSAC as in
// the thesis (50 hypotheses scored by inlier count), and the classification against the plane.
// Issue goal: a fit under 100 us at 64 x 48. Every iteration is a new cycle (stream), so the
// early stop sees fresh samples. allocs_per_iter must read 0 (scratch reused).
#include <numbers>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "core/alloc_count.h"
#include "core/robot_model.h"
#include "core/types.h"
#include "hw/scene.h"
#include "nodes/ransac_floor.h"
#include "nodes/smoothing.h"
#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDlThreshold_m = 0.25;  // set C

// The default robot's left camera looking at the thesis's cube scene: the 15 cm cube 25 cm in
// front of the robot and a roll of tape farther out, on flat floor; the cube and the floor it
// hides take about 45 % of the view, so eq. 3.5 ends the tuned fit near 27 hypotheses. 1 cm noise,
// 2 % of the pixels without a reading, 3 % unreliable (3 cm noise), then the default 5 x 5 mean
// filter, as the engine hands a frame to the floor step.
struct Frame {
  PixelGeometry geometry;
  cv::Mat_<float> distance_m, dl_m;
};

Frame MakeFrame(int width, int height) {
  hw::SceneSpec spec;
  hw::Box cube{"cube", 0.575, 0.125, 0.15, 0.15, 0.15, 0.0, {}};
  cube.surface.reflectivity = 0.9;
  spec.boxes.push_back(cube);
  spec.tubes.push_back({"tape", 0.75, -0.02, 0.051, 0.038, 0.05, {}});
  const hw::Scene scene(spec);

  Frame f;
  f.geometry = test::DefaultLeftCameraGeometry(width, height);
  f.distance_m.create(height, width);
  f.dl_m.create(height, width);
  cv::RNG rng(12345);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const cv::Vec3f& r = f.geometry.ray(v, u);
      const hw::RayHit hit =
          scene.Cast(f.geometry.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 8.0);
      const bool unreliable = rng.uniform(0.0, 1.0) < 0.03;
      const bool invalid = rng.uniform(0.0, 1.0) < 0.02;
      const double noise = rng.gaussian(unreliable ? 0.03 : 0.01);
      f.dl_m(v, u) = unreliable ? 0.3f : 0.1f;
      f.distance_m(v, u) =
          invalid ? kNaN : (hit.hit ? static_cast<float>(hit.range_m + noise) : kInf);
    }
  }
  SmoothingScratch scratch;
  SmoothDistance(f.distance_m, f.dl_m, kDlThreshold_m, SmoothingOptions{}, &scratch, &f.distance_m);
  return f;
}

enum Variant { kTuned = 0, kPlain = 1, kPlainAllPoints = 2 };

RansacFloorOptions OptionsFor(int variant, int pixels) {
  RansacFloorOptions o;
  if (variant == kTuned) return o;
  o.msac = false;
  o.mount_prior = false;
  o.refit = false;
  o.early_stop = false;
  o.outlier_ratio = 0.7;  // eq. 3.5 asks for 169: capped at the thesis's 50
  if (variant == kPlainAllPoints) o.max_points = pixels;  // no sampling grid, as the thesis
  return o;
}

const char* VariantName(int variant) {
  switch (variant) {
    case kTuned:
      return "tuned";
    case kPlain:
      return "plain50";
    default:
      return "plain50_all_points";
  }
}

void ReportAllocations(benchmark::State& state, uint64_t before) {
  if (!AllocationCountingAvailable()) return;
  state.counters["allocs_per_iter"] =
      static_cast<double>(AllocationCount() - before) / state.iterations();
}

// range(0) the variant, range(1) x range(2) the resolution.
void BM_RansacFitFloorPlane(benchmark::State& state) {
  const int width = static_cast<int>(state.range(1));
  const int height = static_cast<int>(state.range(2));
  const Frame f = MakeFrame(width, height);
  const int variant = static_cast<int>(state.range(0));
  const RansacFloorOptions options = OptionsFor(variant, width * height);
  RansacScratch scratch;
  RansacFloorFit fit =
      FitFloorPlane(f.distance_m, f.dl_m, f.geometry, options, kDlThreshold_m, 0, &scratch);
  uint64_t stream = 0;
  double iterations = 0.0;
  double accepted = 0.0;
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    fit = FitFloorPlane(f.distance_m, f.dl_m, f.geometry, options, kDlThreshold_m, ++stream * 16,
                        &scratch);
    benchmark::DoNotOptimize(fit);
    iterations += fit.iterations;
    accepted += fit.accepted;
  }
  ReportAllocations(state, allocations);  // before the counters below, which allocate
  state.counters["iterations"] = iterations / state.iterations();
  state.counters["accepted_pct"] = 100.0 * accepted / state.iterations();
  state.counters["inlier_pct"] = 100.0 * fit.inliers / std::max(fit.points, 1);
  state.counters["points"] = fit.points;
  state.SetLabel(VariantName(variant));
}
BENCHMARK(BM_RansacFitFloorPlane)
    ->ArgsProduct({{kTuned, kPlain}, {64}, {48}})
    ->ArgsProduct({{kTuned, kPlain, kPlainAllPoints}, {640}, {480}})
    ->Unit(benchmark::kMicrosecond);

// Classification against the tuned fit's plane, per pixel like BM_ClassifyFloorSimple.
void BM_RansacClassifyFloorPlane(benchmark::State& state) {
  const Frame f = MakeFrame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  RansacScratch scratch;
  const RansacFloorOptions options;
  const RansacFloorFit fit =
      FitFloorPlane(f.distance_m, f.dl_m, f.geometry, options, kDlThreshold_m, 0, &scratch);
  const UncertaintyOptions uncertainty{kDlThreshold_m};
  cv::Mat_<uint8_t> classes;
  std::array<int, kPixelClassCount> count = ClassifyFloorPlane(
      f.distance_m, f.dl_m, f.geometry, fit.plane, {}, options, uncertainty, &classes);
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    count = ClassifyFloorPlane(f.distance_m, f.dl_m, f.geometry, fit.plane, {}, options,
                               uncertainty, &classes);
    benchmark::DoNotOptimize(count);
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  const double pixels = static_cast<double>(state.range(0) * state.range(1));
  state.counters["obstacle_pct"] = 100.0 * count[static_cast<int>(PixelClass::kObstacle)] / pixels;
  state.counters["floor_pct"] = 100.0 * count[static_cast<int>(PixelClass::kFloor)] / pixels;
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_RansacClassifyFloorPlane)->Args({64, 48})->Args({224, 172})->Args({640, 480});

}  // namespace
}  // namespace tofguard::nodes
