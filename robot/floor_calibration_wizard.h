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
#include "robot/latest_snapshot_sink.h"

namespace tofguard::robot {

// What a calibration must meet to pass. The fitted floor plane is in the robot frame computed
// with the configured mount: a camera mounted as configured, calibrated on free flat floor, sees
// it nearly level at z = 0 (its systematic errors make it read a few percent short, which lifts
// the plane by that share of the camera height, SPEC §7: up to 13 %, 5 cm at 0.4 m).
struct FloorVerdictLimits {
  double max_residual_rms_m = 0.01;  // an object in view, or a bent floor, leaves residuals
  double min_valid_share = 0.9;      // pixels with a floor model reading
  double max_tilt_deg = 3.0;         // |pitch| and |roll| of the plane: the mount's angles are off
  double max_height_m = 0.06;        // |height| of the plane: the mount's height is off
};

struct CameraCalibrationResult {
  int frames = 0;
  double valid_share = 0.0;     // pixels with a model reading / all pixels
  double residual_rms_m = 0.0;  // vertical residual of the model's floor points to their plane
  // The plane z = h + tan(pitch) x' + tan(roll) y' fitted to the model's floor points, with x'
  // along the camera's heading (yaw) and y' to its left, in the base frame: + pitch = the floor
  // rises ahead (the camera looks down more steeply than configured), + height = the floor
  // lies above z = 0 where the camera sees it (the camera sits lower, or reads short).
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  double height_m = 0.0;
  // The last frame fed: its pixels per class as the engine classified it, and with the new
  // model (floor calibration, the snapshot's floor window).
  std::array<int, kPixelClassCount> before{};
  std::array<int, kPixelClassCount> after{};
  bool pass = false;
  std::string verdict;  // "pass", or the first limit missed ("residual RMS 23.1 mm > 10.0 mm")
};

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
