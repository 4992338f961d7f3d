// Per-frame kernels of the camera chain (SPEC §3 steps 2-7) at the O3's 64 x 48, a 224 x 172
// (pmd flexx class) and a 640 x 480 sensor. Items are pixels (beams for the merge), so the
// reports are comparable across resolutions. The engine's budget is 2 cameras x 20,000
// cycles/s on 2 cores, i.e. about 50 us of one core per camera and cycle for the whole chain.
// allocs_per_iter counts heap allocations (the engine's process-wide malloc counter) once the
// output buffers exist: the kernels must not allocate in steady state, so it must read 0.
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "core/alloc_count.h"
#include "core/robot_model.h"
#include "core/types.h"
#include "nodes/floor_simple.h"
#include "nodes/floor_slope.h"
#include "nodes/flying_pixels.h"
#include "nodes/merge.h"
#include "nodes/projection.h"
#include "nodes/smoothing.h"
#include "nodes/uncertainty.h"
#include "tests/default_left_camera.h"

namespace tofguard::nodes {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One synthetic frame of the default left camera (portrait, mirrored, 45 deg down, yaw 10 deg)
// looking at flat floor with about 1 % range noise, a box in the middle of the image (reads 15 %
// short: obstacle), a strip at the far edge that reads 30 % long (a drop: negative) and about
// 3 % weak pixels (dL above the threshold).
struct Frame {
  PixelGeometry geometry;
  BeamGeometry beams;
  cv::Mat_<float> distance_m, amplitude, intensity, dl_m;
  cv::Mat_<uint8_t> classes;
  std::vector<float> beam_range_m;
};

Frame MakeFrame(int width, int height) {
  Frame f;
  f.geometry = test::DefaultLeftCameraGeometry(width, height);
  f.beams = BeamGeometry::FromLaser(LaserConfig{});
  f.distance_m.create(height, width);
  f.amplitude.create(height, width);
  f.intensity.create(height, width);
  cv::RNG rng(12345);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float d_t = f.geometry.floor_range_m(v, u);
      float d = d_t * static_cast<float>(1.0 + rng.gaussian(0.01));
      const bool box = u > width * 2 / 5 && u < width * 3 / 5 && v > height / 3 && v < height / 2;
      if (box) d = 0.85f * d_t;
      if (v < height / 12) d = 1.3f * d_t;
      f.distance_m(v, u) = d;
      // Amplitude falls with the square of the range; intensity adds ambient light.
      const float a = 60.0f / (d * d);
      f.amplitude(v, u) = rng.uniform(0.0, 1.0) < 0.03 ? 5.0f : a;
      f.intensity(v, u) = 2.0f * a + 500.0f;
    }
  }
  ComputeUncertainty(f.amplitude, f.intensity, UnambiguousRange(20e6), &f.dl_m);
  ClassifyFloorSimple(f.distance_m, f.dl_m, f.geometry.floor_range_m, {}, {}, &f.classes);
  ProjectToBeams(f.distance_m, f.classes, f.geometry, f.beams, {}, &f.beam_range_m);
  return f;
}

// Call right after the timing loop with the allocation count from before it.
void ReportAllocations(benchmark::State& state, uint64_t before) {
  if (!AllocationCountingAvailable()) return;
  state.counters["allocs_per_iter"] =
      static_cast<double>(AllocationCount() - before) / state.iterations();
}

void Resolutions(benchmark::internal::Benchmark* b) {
  b->Args({64, 48})->Args({224, 172})->Args({640, 480});
}

int64_t Pixels(const benchmark::State& state) { return state.range(0) * state.range(1); }

// Smoothing of the distance image (step 2) by filter kind (range(0), a SmoothingOptions::Kind),
// 5 x 5, at the O3's and a 640 x 480 resolution.
void BM_SmoothDistance(benchmark::State& state) {
  Frame f = MakeFrame(state.range(1), state.range(2));
  SmoothingOptions options;
  options.kind = static_cast<SmoothingOptions::Kind>(state.range(0));
  SmoothingScratch scratch;
  cv::Mat_<float> smoothed;
  SmoothDistance(f.distance_m, f.dl_m, 0.4, options, &scratch, &smoothed);  // sizes the buffers
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    SmoothDistance(f.distance_m, f.dl_m, 0.4, options, &scratch, &smoothed);
    benchmark::DoNotOptimize(smoothed.data);
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetLabel(KindName(options.kind));
  state.SetItemsProcessed(state.iterations() * state.range(1) * state.range(2));
}
BENCHMARK(BM_SmoothDistance)
    ->ArgsProduct({{static_cast<int>(SmoothingOptions::Kind::kOff),
                    static_cast<int>(SmoothingOptions::Kind::kMean),
                    static_cast<int>(SmoothingOptions::Kind::kGaussian),
                    static_cast<int>(SmoothingOptions::Kind::kMedian)},
                   {64},
                   {48}})
    ->ArgsProduct({{static_cast<int>(SmoothingOptions::Kind::kOff),
                    static_cast<int>(SmoothingOptions::Kind::kMean),
                    static_cast<int>(SmoothingOptions::Kind::kGaussian),
                    static_cast<int>(SmoothingOptions::Kind::kMedian)},
                   {640},
                   {480}});

void BM_ComputeUncertainty(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  const double l_m = UnambiguousRange(20e6);
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    ComputeUncertainty(f.amplitude, f.intensity, l_m, &f.dl_m);
    benchmark::DoNotOptimize(f.dl_m.data);
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_ComputeUncertainty)->Apply(Resolutions);

void BM_ClassifyFloorSimple(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  std::array<int, kPixelClassCount> count{};
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    count = ClassifyFloorSimple(f.distance_m, f.dl_m, f.geometry.floor_range_m, {}, {}, &f.classes);
    benchmark::DoNotOptimize(count);
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);  // before the counters below, which allocate
  state.counters["obstacle_pct"] = 100.0 * count[3] / Pixels(state);
  state.counters["negative_pct"] = 100.0 * count[4] / Pixels(state);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_ClassifyFloorSimple)->Apply(Resolutions);

// The slope test's incline search on the window test's classes. Arg 2 = 1: every pixel reads
// 8 % short (the worst case: each is an obstacle candidate, the RANSAC runs on all of them and
// finds one plane, which is then refused as not rising from the floor); 0: the synthetic frame
// above (5 % of the pixels a box, too few candidates for a search).
void BM_AcceptDrivableInclines(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  if (state.range(2) == 1) f.distance_m = f.geometry.floor_range_m * 0.92f;
  cv::Mat_<uint8_t> window;
  const std::array<int, kPixelClassCount> window_count =
      ClassifyFloorSimple(f.distance_m, f.dl_m, f.geometry.floor_range_m, {}, {}, &window);
  std::array<int, kPixelClassCount> count{};
  RansacScratch scratch;  // sized by a first call, as in the engine's steady state
  uint64_t stream = 0;
  window.copyTo(f.classes);
  AcceptDrivableInclines(f.distance_m, f.dl_m, f.geometry, f.geometry.floor_range_m, {}, {}, {},
                         0.4, stream, &scratch, &f.classes, &count);
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    window.copyTo(f.classes);
    count = window_count;
    AcceptDrivableInclines(f.distance_m, f.dl_m, f.geometry, f.geometry.floor_range_m, {}, {}, {},
                           0.4, ++stream, &scratch, &f.classes, &count);
    benchmark::DoNotOptimize(count);
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.counters["candidates_pct"] = 100.0 * window_count[3] / Pixels(state);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_AcceptDrivableInclines)->Args({64, 48, 0})->Args({64, 48, 1})->Args({640, 480, 1});

void BM_RejectFlyingPixels(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  FlyingPixelOptions options;
  options.enabled = true;
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    benchmark::DoNotOptimize(RejectFlyingPixels(f.distance_m, options, &f.dl_m));
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_RejectFlyingPixels)->Apply(Resolutions);

void BM_ProjectToBeams(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    ProjectToBeams(f.distance_m, f.classes, f.geometry, f.beams, {}, &f.beam_range_m);
    benchmark::DoNotOptimize(f.beam_range_m.data());
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_ProjectToBeams)->Apply(Resolutions);

// Worst case: a wall right in front of the camera, every pixel an obstacle.
void BM_ProjectToBeamsAllObstacle(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  f.classes.setTo(static_cast<uint8_t>(PixelClass::kObstacle));
  f.distance_m = f.geometry.floor_range_m * 0.5f;
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    ProjectToBeams(f.distance_m, f.classes, f.geometry, f.beams, {}, &f.beam_range_m);
    benchmark::DoNotOptimize(f.beam_range_m.data());
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_ProjectToBeamsAllObstacle)->Apply(Resolutions);

// The three per-camera kernels in a row, as one camera's share of a cycle (without smoothing).
void BM_CameraKernels(benchmark::State& state) {
  Frame f = MakeFrame(state.range(0), state.range(1));
  const double l_m = UnambiguousRange(20e6);
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    ComputeUncertainty(f.amplitude, f.intensity, l_m, &f.dl_m);
    ClassifyFloorSimple(f.distance_m, f.dl_m, f.geometry.floor_range_m, {}, {}, &f.classes);
    ProjectToBeams(f.distance_m, f.classes, f.geometry, f.beams, {}, &f.beam_range_m);
    benchmark::DoNotOptimize(f.beam_range_m.data());
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * Pixels(state));
}
BENCHMARK(BM_CameraKernels)->Apply(Resolutions);

// Merge of one laser scan with two cameras; its cost depends on the beam count only.
void BM_MergeScan(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  LaserScan laser;
  laser.ranges_m.assign(beams, 3.0f);
  for (int i = 0; i < beams; i += 17) laser.ranges_m[i] = kNaN;
  for (int i = 5; i < beams; i += 23) laser.ranges_m[i] = kInf;
  CameraResult left, right;
  left.sensor_id = 0;
  right.sensor_id = 1;
  left.beam_range_m.assign(beams, kInf);
  right.beam_range_m.assign(beams, kInf);
  for (int i = beams / 2; i < beams * 3 / 4; ++i) left.beam_range_m[i] = 0.4f + 0.001f * i;
  for (int i = beams / 4; i < beams * 5 / 8; ++i) right.beam_range_m[i] = 0.5f;
  const CameraResult* cameras[] = {&left, &right};
  VirtualScan out;
  MergeScan(laser, cameras, {}, &out);  // sizes the output
  const uint64_t allocations = AllocationCount();
  for (auto _ : state) {
    MergeScan(laser, cameras, {}, &out);
    benchmark::DoNotOptimize(out.range_m.data());
    benchmark::ClobberMemory();
  }
  ReportAllocations(state, allocations);
  state.SetItemsProcessed(state.iterations() * beams);
}
BENCHMARK(BM_MergeScan)->Arg(361)->Arg(1441);

}  // namespace
}  // namespace tofguard::nodes
