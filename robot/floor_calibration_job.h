// Running a floor calibration: N frames from each camera, through the same dL and smoothing
// steps as the run, averaged per pixel into floor models (nodes/floor_calibration.h), with the
// numbers an operator needs to judge the result before using it.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "engine/config.h"
#include "hw/sensors.h"
#include "nodes/amplitude_correction.h"
#include "nodes/floor_calibration.h"

namespace tofguard::robot {

struct FloorCalibrationReport {
  struct Camera {
    std::string name;
    int frames = 0;
    int pixels = 0;
    int invalid_pixels = 0;  // never gave a valid floor reading often enough
    // The calibrated floor against the mount geometry: how far the camera's floor readings
    // are from where the mount says the floor is (thesis Tables 4.5-4.7: 6-13 % short).
    nodes::RelativeFloorError model_vs_geometry;
    double mean_sd_m = 0.0;  // average per-pixel sd over the frames (noise)
    // With the card pass: the range change per e-fold of amplitude it measured (0 = none),
    // from how many pixels, and the card's median amplitude against the floor's.
    nodes::AmplitudeSlopeEstimate amplitude;
    bool card = false;
  };
  std::vector<Camera> cameras;  // in config order
};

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

// Judges `model`, calibrated for `camera`, against `limits` (the same rule in calibrate-floor
// and the monitor's wizard): fills r's frames, valid share, plane and verdict (before / after
// are the wizard's).
void JudgeFloorModel(const nodes::FloorModel& model, const CameraConfig& camera,
                     const FloorVerdictLimits& limits, CameraCalibrationResult* r);

// Calibrates every camera over config.floor_calibration.frames frames (or `frames` if > 0),
// taking frames at cycles first_cycle, first_cycle + 1, ... . The cameras must look at free,
// flat floor. With card_cameras (the same cameras, mounted the same, looking at the same floor
// under a darker card), as many frames of those follow, and each model gets the camera's
// amplitude slope from the two (nodes::EstimateAmplitudeSlope; 0 where it could not be
// estimated, which the report shows). `on_frame`, if set, is called after every frame averaged
// with the frames done and the total (all cameras, cards included), for a progress line.
// Throws ConfigError if a camera delivers no frame.
using FrameProgress = std::function<void(int done, int total)>;
engine::FloorModels CalibrateFloor(const engine::RobotConfig& config,
                                   const std::vector<hw::TofCamera*>& cameras, int frames,
                                   FloorCalibrationReport* report,
                                   uint64_t first_cycle = 1ull << 40,
                                   const std::vector<hw::TofCamera*>* card_cameras = nullptr,
                                   const FrameProgress& on_frame = {});

// One line per camera: frames, invalid pixels, mean / max deviation from the mount geometry.
std::string FormatFloorCalibrationReport(const FloorCalibrationReport& report);

}  // namespace tofguard::robot
