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

std::vector<nodes::FloorCalibrator> Calibrators(const engine::RobotConfig& config) {
  std::vector<nodes::FloorCalibrator> calibrators;
  for (const CameraConfig& camera : config.cameras) {
    calibrators.emplace_back(nodes::FloorModelKey::Of(camera));
  }
  return calibrators;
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
    JudgeFloorModel(models_[i], config_.cameras[i], limits_, &r);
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
