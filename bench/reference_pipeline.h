// The reference kernel of the performance targets (docs/performance.md): the minimal pipeline
// a user might write instead of tofguard's camera chain, with Eigen: each pixel's point from its
// ray and range, a height band above the floor and below the laser's plane, the nearest point
// per laser beam. It does far less (no reliability test, no floor model, no drops), so it is
// the floor under what the chain can cost. MeasureChainAgainstReference times the default
// preset's per-camera chain (the graph's steps for one camera), this pipeline and a plain copy
// of the distance image (the memory traffic of one image) on the same simulated frame,
// alternately, so that their ratios are measured in one run. Used by the Google Benchmark
// (bench/reference_bench.cpp) and by `tofguard bench --targets`.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/steps.h"
#include "hw/scene.h"
#include "hw/sim_camera.h"
#include "robot/simulated_robot.h"

namespace tofguard::bench {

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

// The default preset's per-camera chain on one simulated frame of the default scene's first
// camera at width x height, with every buffer sized by a first run.
class DefaultChain {
 public:
  DefaultChain(int width, int height) {
    config_ = robot::LoadCommandConfig("", "", {});
    config_.cameras.resize(1);
    camera_ = &config_.cameras[0];
    camera_->intrinsics.width = width;
    camera_->intrinsics.height = height;
    const std::shared_ptr<const hw::Scene> scene = robot::LoadScene("");
    std::string note;
    models_ = robot::PrepareFloorModels(config_, *scene, &note);
    beams_ = nodes::BeamGeometry::FromLaser(config_.laser);
    setup_ = engine::MakeCameraSetup(*camera_, beams_);
    if (models_ && !models_->empty()) {
      floor_ = engine::CalibratedFloor::Of((*models_)[0], setup_.geometry.floor_range_m);
    }
    hw::SimTofCamera sim(*camera_, scene, config_.simulation);
    sim.Acquire(0, hw::ExposureTiming{}, &frame_);
    Run(0);
  }
  void Run(uint64_t stream) {
    const engine::ProcessingOptions& o = config_.processing;
    const engine::CalibratedFloor* floor = floor_ ? &*floor_ : nullptr;
    engine::Reliability(frame_, setup_.unambiguous_m, o, &result_);
    engine::Smooth(frame_, o, floor, &preprocess_, &result_);
    engine::Classify(o, o.floor_method[0], floor, setup_.geometry, camera_->min_object_height_m,
                     stream, &ransac_, &result_);
    engine::Project(frame_, o, floor, setup_.geometry, beams_, &hidden_, &result_);
  }
  const std::string& preset() const { return config_.preset; }
  const TofFrame& frame() const { return frame_; }
  const CameraResult& result() const { return result_; }
  const PixelGeometry& geometry() const { return setup_.geometry; }
  const nodes::BeamGeometry& beams() const { return beams_; }

 private:
  engine::RobotConfig config_;
  CameraConfig* camera_ = nullptr;
  std::optional<engine::FloorModels> models_;
  nodes::BeamGeometry beams_;
  engine::CameraSetup setup_;
  std::optional<engine::CalibratedFloor> floor_;
  TofFrame frame_;
  engine::PreprocessScratch preprocess_;
  nodes::RansacScratch ransac_;
  nodes::HiddenObstacleScratch hidden_;
  CameraResult result_;
};

// Medians over the rounds, seconds per frame.
struct ChainAgainstReference {
  int width = 0, height = 0;
  std::string preset;
  double chain_s = 0.0;
  double reference_s = 0.0;
  double copy_s = 0.0;  // one float image copied: its bytes read and written once
  double ratio() const { return reference_s > 0.0 ? chain_s / reference_s : 0.0; }
};

inline double MedianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// `rounds` rounds of the three, each one after the other on the same frame.
inline ChainAgainstReference MeasureChainAgainstReference(DefaultChain* chain, int rounds) {
  ReferencePipeline reference(chain->geometry(), chain->beams());
  const cv::Mat_<float>& distance = chain->frame().distance_m;
  cv::Mat_<float> copy = distance.clone();
  reference.Run(distance);
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  std::vector<double> chain_s, reference_s, copy_s;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = Clock::now();
    reference.Run(distance);
    const auto t1 = Clock::now();
    chain->Run(static_cast<uint64_t>(r) + 1);
    const auto t2 = Clock::now();
    distance.copyTo(copy);
    const auto t3 = Clock::now();
    reference_s.push_back(seconds(t0, t1));
    chain_s.push_back(seconds(t1, t2));
    copy_s.push_back(seconds(t2, t3));
  }
  ChainAgainstReference m;
  m.width = distance.cols;
  m.height = distance.rows;
  m.preset = chain->preset();
  m.chain_s = MedianOf(chain_s);
  m.reference_s = MedianOf(reference_s);
  m.copy_s = MedianOf(copy_s);
  return m;
}

}  // namespace tofguard::bench
