// The operator's floor calibration while the engine runs (the monitor's wizard), without the
// GUI: it is fed the finished cycles the viewer sees (their smoothed distance images, the input
// of the classification), averages N frames per camera into floor models (nodes::
// FloorCalibrator, as `calibrate-floor` does), then judges the result before it is used: the
// residual RMS of a plane fitted to the calibrated floor, the share of valid pixels, the plane's
// pitch, roll and height against the configured mount, a pass/fail verdict against stated
// limits, and the classification of the last frame before (as the engine did) and after (with
// the new model). Commit hands the models to Engine::SetFloorModel (from the next cycle on) and
// writes them in the floor model file format; Discard drops them. The engine never waits: the
// wizard only reads snapshots. Not thread-safe (the viewer's thread).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config.h"
#include "engine/engine.h"
#include "robot/floor_calibration_job.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::robot {

class FloorCalibrationWizard {
 public:
  enum class State { kIdle, kCollecting, kReview };

  explicit FloorCalibrationWizard(const engine::RobotConfig& config,
                                  FloorVerdictLimits limits = {});

  // Starts collecting `frames` frames per camera (>= 1), dropping any earlier result.
  void Start(int frames);
  // Feeds a finished cycle: while collecting, each camera whose frame of that cycle was used
  // adds its smoothed distance image (a cycle already fed, by seq, is skipped). When every
  // camera has its frames, the result is computed and the state becomes kReview. Returns
  // whether the cycle was used.
  bool Feed(const CycleSnapshot& snapshot);
  State state() const { return state_; }
  // Frames collected so far / needed, over every camera, in [0, 1].
  double progress() const;
  int frames() const { return frames_; }

  // kReview only.
  const std::vector<CameraCalibrationResult>& results() const { return results_; }
  bool pass() const;
  const engine::FloorModels& models() const { return models_; }

  // Uses the models from the next cycle on (Engine::SetFloorModel for each camera) and, if
  // `path` is not empty, writes them there. Each keeps the amplitude slope of the camera's model
  // in use (Engine::floor_amplitude_slope; the wizard has no card step). Returns "" or the
  // problem (the engine refused a model, the file could not be written); the wizard goes back
  // to kIdle only on success.
  std::string Commit(engine::Engine* engine, const std::string& path);
  // Drops the result (or stops collecting); the engine's models stay as they were.
  void Discard();

 private:
  void Finish();

  engine::RobotConfig config_;
  FloorVerdictLimits limits_;
  State state_ = State::kIdle;
  int frames_ = 0;
  uint64_t last_seq_ = 0;
  // Per camera, in config order.
  std::vector<PixelGeometry> geometry_;
  std::vector<nodes::FloorCalibrator> calibrators_;
  // The last frame fed per camera, for the before/after classification.
  std::vector<cv::Mat_<float>> last_distance_m_, last_dl_m_;
  std::vector<std::array<int, kPixelClassCount>> last_counts_;
  engine::ProcessingOptions last_options_;
  engine::FloorModels models_;
  std::vector<CameraCalibrationResult> results_;
};

}  // namespace tofguard::robot
