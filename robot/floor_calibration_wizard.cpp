#include "robot/floor_calibration_wizard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Dense>

#include "core/yaml_reader.h"
#include "nodes/floor_classifier.h"
#include "nodes/plane_fit.h"
#include "robot/floor_model_file.h"

namespace tofguard::robot {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::vector<nodes::FloorCalibrator> Calibrators(const engine::RobotConfig& config) {
  std::vector<nodes::FloorCalibrator> calibrators;
  for (const CameraConfig& camera : config.cameras) {
    calibrators.emplace_back(nodes::FloorModelKey::Of(camera));
  }
  return calibrators;
}

// The plane fit (nodes/plane_fit.h, every valid pixel) and the valid share of `model` for a
// camera with `geometry` and heading yaw: pitch and roll in the camera's heading, the height at
// the points' centre and the RMS distance of the points from the plane.
void MeasurePlane(const nodes::FloorModel& model, const PixelGeometry& geometry, double yaw_rad,
                  CameraCalibrationResult* r) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  std::vector<float> x, y, z;
  x.reserve(model.range_m.total());
  y.reserve(model.range_m.total());
  z.reserve(model.range_m.total());
  for (int v = 0; v < model.range_m.rows; ++v) {
    for (int u = 0; u < model.range_m.cols; ++u) {
      const float range = model.range_m(v, u);
      if (!std::isfinite(range)) continue;
      const cv::Vec3f& ray = geometry.ray(v, u);
      const Eigen::Vector3d p = geometry.origin_m + range * Eigen::Vector3d(ray[0], ray[1], ray[2]);
      x.push_back(static_cast<float>(c * p.x() + s * p.y()));
      y.push_back(static_cast<float>(-s * p.x() + c * p.y()));
      z.push_back(static_cast<float>(p.z()));
    }
  }
  const int n = static_cast<int>(x.size());
  const int pixels = static_cast<int>(model.range_m.total());
  r->valid_share = pixels > 0 ? static_cast<double>(n) / pixels : 0.0;
  nodes::plane_fit::Plane plane{0.0f, 0.0f, 1.0f, 0.0f};
  std::vector<float> weight(n);
  if (n < 3 || !nodes::plane_fit::RefitPlane(x.data(), y.data(), z.data(), n,
                                             std::numeric_limits<float>::infinity(), weight.data(),
                                             &plane)) {
    r->residual_rms_m = kInf;
    return;
  }
  double sum_sq = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  for (int k = 0; k < n; ++k) {
    const double e = plane.a * x[k] + plane.b * y[k] + plane.c * z[k] + plane.d;
    sum_sq += e * e;
    cx += x[k];
    cy += y[k];
  }
  cx /= n;
  cy /= n;
  r->residual_rms_m = std::sqrt(sum_sq / n);
  // z = -(a x + b y + d) / c: the floor's slope along and across the heading.
  r->pitch_deg = std::atan(-plane.a / plane.c) * kDeg;
  r->roll_deg = std::atan(-plane.b / plane.c) * kDeg;
  r->height_m = -(plane.a * cx + plane.b * cy + plane.d) / plane.c;
}

std::string Verdict(const CameraCalibrationResult& r, const FloorVerdictLimits& l) {
  char text[160];
  if (r.valid_share < l.min_valid_share) {
    std::snprintf(text, sizeof(text), "valid pixels %.1f %% < %.1f %%", 100.0 * r.valid_share,
                  100.0 * l.min_valid_share);
  } else if (!(r.residual_rms_m <= l.max_residual_rms_m)) {
    std::snprintf(text, sizeof(text), "residual RMS %.1f mm > %.1f mm", 1e3 * r.residual_rms_m,
                  1e3 * l.max_residual_rms_m);
  } else if (std::abs(r.pitch_deg) > l.max_tilt_deg) {
    std::snprintf(text, sizeof(text), "floor pitch %+.1f deg beyond +/-%.1f deg", r.pitch_deg,
                  l.max_tilt_deg);
  } else if (std::abs(r.roll_deg) > l.max_tilt_deg) {
    std::snprintf(text, sizeof(text), "floor roll %+.1f deg beyond +/-%.1f deg", r.roll_deg,
                  l.max_tilt_deg);
  } else if (std::abs(r.height_m) > l.max_height_m) {
    std::snprintf(text, sizeof(text), "floor height %+.1f cm beyond +/-%.1f cm", 1e2 * r.height_m,
                  1e2 * l.max_height_m);
  } else {
    return "pass";
  }
  return text;
}

}  // namespace

FloorCalibrationWizard::FloorCalibrationWizard(const engine::RobotConfig& config,
                                               FloorVerdictLimits limits)
    : config_(config),
      limits_(limits),
      calibrators_(Calibrators(config)),
      last_distance_m_(config.cameras.size()),
      last_dl_m_(config.cameras.size()),
      last_counts_(config.cameras.size()),
      models_(config.cameras.size()),
      results_(config.cameras.size()) {
  for (const CameraConfig& camera : config.cameras) {
    geometry_.push_back(ComputePixelGeometry(camera.intrinsics, camera.mount));
  }
}

void FloorCalibrationWizard::Start(int frames) {
  frames_ = std::max(1, frames);
  calibrators_ = Calibrators(config_);
  results_.assign(config_.cameras.size(), {});
  last_seq_ = 0;
  state_ = State::kCollecting;
}

bool FloorCalibrationWizard::Feed(const CycleSnapshot& s) {
  if (state_ != State::kCollecting || !s.valid || s.seq == last_seq_) return false;
  last_seq_ = s.seq;
  bool used = false;
  for (size_t i = 0; i < config_.cameras.size(); ++i) {
    const CameraResult& r = s.results[i];
    if (!s.frame_ok[i] || calibrators_[i].frames() >= frames_ ||
        r.distance_m.size() != geometry_[i].ray.size()) {
      continue;
    }
    calibrators_[i].Add(r.distance_m, r.dl_m, s.options.uncertainty.threshold_m);
    if (s.frames[i].amplitude.size() == r.distance_m.size()) {
      calibrators_[i].AddAmplitude(s.frames[i].amplitude);
    }
    r.distance_m.copyTo(last_distance_m_[i]);
    r.dl_m.copyTo(last_dl_m_[i]);
    last_counts_[i] = r.class_count;
    used = true;
  }
  if (used) last_options_ = s.options;
  if (std::all_of(calibrators_.begin(), calibrators_.end(),
                  [&](const nodes::FloorCalibrator& c) { return c.frames() >= frames_; })) {
    Finish();
  }
  return used;
}

double FloorCalibrationWizard::progress() const {
  if (state_ == State::kReview) return 1.0;
  if (state_ == State::kIdle || frames_ == 0) return 0.0;
  int done = 0;
  for (const nodes::FloorCalibrator& c : calibrators_) done += std::min(c.frames(), frames_);
  return static_cast<double>(done) / (frames_ * static_cast<double>(calibrators_.size()));
}

void FloorCalibrationWizard::Finish() {
  const engine::ProcessingOptions& o = last_options_;
  for (size_t i = 0; i < config_.cameras.size(); ++i) {
    models_[i] = calibrators_[i].Finish();
    CameraCalibrationResult& r = results_[i];
    r.frames = models_[i].frames;
    MeasurePlane(models_[i], geometry_[i], config_.cameras[i].mount.yaw_rad, &r);
    r.before = last_counts_[i];
    const engine::CalibratedFloor floor =
        engine::CalibratedFloor::Of(models_[i], geometry_[i].floor_range_m);
    const nodes::FloorReference reference = floor.Reference(o.floor, &geometry_[i]);
    nodes::RansacScratch scratch;
    cv::Mat_<uint8_t> classes;
    r.after = nodes::ClassifyFloor(nodes::FloorMethod::kCalibrated, last_distance_m_[i],
                                   last_dl_m_[i], reference, o.floor, o.ransac, o.slope,
                                   o.uncertainty, 0, &scratch, &classes)
                  .class_count;
    r.verdict = Verdict(r, limits_);
    r.pass = r.verdict == "pass";
  }
  state_ = State::kReview;
}

bool FloorCalibrationWizard::pass() const {
  return state_ == State::kReview &&
         std::all_of(results_.begin(), results_.end(),
                     [](const CameraCalibrationResult& r) { return r.pass; });
}

std::string FloorCalibrationWizard::Commit(engine::Engine* engine, const std::string& path) {
  if (state_ != State::kReview) return "no calibration to commit";
  for (size_t i = 0; i < config_.cameras.size(); ++i) {
    // The amplitude slope is the camera's, not the floor's: the wizard has no card step, so the
    // new model keeps the one the camera's model in use measured (0 without one).
    if (!models_[i].log_amplitude.empty()) {
      models_[i].amplitude_slope_m = engine->floor_amplitude_slope(i);
    }
    const std::string problem = engine->SetFloorModel(static_cast<int>(i), models_[i]);
    if (!problem.empty()) return "camera " + config_.cameras[i].name + ": " + problem;
  }
  if (!path.empty()) {
    try {
      SaveFloorModels(models_, path,
                      "calibrated in the monitor, " + std::to_string(frames_) + " frames");
    } catch (const ConfigError& e) {
      return std::string("in use, but not saved: ") + e.what();
    }
  }
  state_ = State::kIdle;
  return "";
}

void FloorCalibrationWizard::Discard() { state_ = State::kIdle; }

}  // namespace tofguard::robot
