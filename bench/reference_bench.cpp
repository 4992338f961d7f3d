// The default preset's per-camera chain (reliability, smoothing, floor test, projection: the
// graph's steps for one camera) against the minimal pipeline a user might write instead with
// Eigen: each pixel's point from its ray and range, a height band above the floor and below
// the laser's plane, the nearest point per laser beam. It does far less (no reliability test,
// no floor model, no drops), so it is the floor under what the chain can cost. Both run on the
// same simulated frame of the default scene's left camera, alternately in every iteration, so
// the ratio is measured in one run: counters reference_us and chain_us are medians over the
// iterations, ratio = chain_us / reference_us (issue target: at most 1.5 at every size).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "engine/steps.h"
#include "hw/scene.h"
#include "hw/sim_camera.h"
#include "robot/simulated_robot.h"

namespace tofguard::engine {
namespace {

// The minimal pipeline: points from rays, a height band, the nearest point per beam.
class ReferencePipeline {
 public:
  ReferencePipeline(const PixelGeometry& geometry, const nodes::BeamGeometry& beams)
      : beams_(beams), rays_(3, geometry.width * geometry.height) {
    for (int v = 0; v < geometry.height; ++v) {
      for (int u = 0; u < geometry.width; ++u) {
        const cv::Vec3f& r = geometry.ray(v, u);
        rays_.col(v * geometry.width + u) = Eigen::Vector3f(r[0], r[1], r[2]);
      }
    }
    origin_ = geometry.origin_m.cast<float>();
    nearest_.resize(beams.beams);
  }

  void Run(const cv::Mat_<float>& distance_m) {
    std::fill(nearest_.begin(), nearest_.end(), std::numeric_limits<float>::infinity());
    const float* d = distance_m.ptr<float>();
    const Eigen::Vector2f laser(static_cast<float>(beams_.origin_x_m),
                                static_cast<float>(beams_.origin_y_m));
    const float a0 = static_cast<float>(beams_.angle_min_rad + beams_.yaw_rad);
    const float inv = static_cast<float>(1.0 / beams_.angle_increment_rad);
    for (Eigen::Index k = 0; k < rays_.cols(); ++k) {
      const Eigen::Vector3f p = origin_ + d[k] * rays_.col(k);
      if (!(p.z() > kMinHeight_m && p.z() < kMaxHeight_m)) continue;  // NaN ranges fail too
      const Eigen::Vector2f q = p.head<2>() - laser;
      const int beam = static_cast<int>(std::lround((std::atan2(q.y(), q.x()) - a0) * inv));
      if (beam < 0 || beam >= beams_.beams) continue;
      nearest_[beam] = std::min(nearest_[beam], q.norm());
    }
  }
  const std::vector<float>& nearest() const { return nearest_; }

 private:
  static constexpr float kMinHeight_m = 0.03f;
  static constexpr float kMaxHeight_m = 0.30f;
  nodes::BeamGeometry beams_;
  Eigen::Matrix3Xf rays_;
  Eigen::Vector3f origin_;
  std::vector<float> nearest_;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void BM_DefaultChainOverReference(benchmark::State& state) {
  RobotConfig config = robot::LoadCommandConfig("", "", {});
  CameraConfig& camera = config.cameras[0];
  camera.intrinsics.width = static_cast<int>(state.range(0));
  camera.intrinsics.height = static_cast<int>(state.range(1));
  config.cameras.resize(1);
  const std::shared_ptr<const hw::Scene> scene = robot::LoadScene("");
  std::string note;
  const std::optional<FloorModels> models = robot::PrepareFloorModels(config, *scene, &note);
  const nodes::BeamGeometry beams = nodes::BeamGeometry::FromLaser(config.laser);
  const CameraSetup setup = MakeCameraSetup(camera, beams);
  std::optional<CalibratedFloor> floor;
  if (models && !models->empty())
    floor = CalibratedFloor::Of((*models)[0], setup.geometry.floor_range_m);
  hw::SimTofCamera sim(camera, scene, config.simulation);
  TofFrame frame;
  sim.Acquire(0, hw::ExposureTiming{}, &frame);

  const ProcessingOptions& o = config.processing;
  PreprocessScratch preprocess;
  nodes::RansacScratch ransac;
  nodes::HiddenObstacleScratch hidden;
  CameraResult result;
  auto chain = [&](uint64_t stream) {
    Reliability(frame, setup.unambiguous_m, o, &result);
    Smooth(frame, o, floor ? &*floor : nullptr, &preprocess, &result);
    Classify(o, o.floor_method[0], floor ? &*floor : nullptr, setup.geometry,
             camera.min_object_height_m, stream, &ransac, &result);
    Project(frame, o, floor ? &*floor : nullptr, setup.geometry, beams, &hidden, &result);
  };
  ReferencePipeline reference(setup.geometry, beams);
  chain(0);  // sizes every buffer
  reference.Run(frame.distance_m);

  using Clock = std::chrono::steady_clock;
  std::vector<double> reference_s, chain_s;
  reference_s.reserve(1 << 16);
  chain_s.reserve(1 << 16);
  uint64_t stream = 1;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    reference.Run(frame.distance_m);
    benchmark::DoNotOptimize(reference.nearest().data());
    const auto t1 = Clock::now();
    chain(++stream);
    benchmark::DoNotOptimize(result.beam_range_m.data());
    const auto t2 = Clock::now();
    if (reference_s.size() < reference_s.capacity()) {
      reference_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      chain_s.push_back(std::chrono::duration<double>(t2 - t1).count());
    }
  }
  const double ref = Median(reference_s), own = Median(chain_s);
  state.counters["reference_us"] = ref * 1e6;
  state.counters["chain_us"] = own * 1e6;
  state.counters["ratio"] = ref > 0 ? own / ref : 0.0;
  // What the frame holds: the share of obstacle and drop pixels the chain found.
  const double pixels = static_cast<double>(frame.distance_m.total());
  state.counters["obstacle_pct"] =
      100.0 * result.class_count[static_cast<int>(PixelClass::kObstacle)] / pixels;
  state.counters["drop_pct"] =
      100.0 * result.class_count[static_cast<int>(PixelClass::kNegative)] / pixels;
  state.SetLabel(config.preset);
}
BENCHMARK(BM_DefaultChainOverReference)
    ->Args({64, 48})
    ->Args({224, 172})
    ->Args({640, 480})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tofguard::engine
