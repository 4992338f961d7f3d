// Running a floor calibration: N frames from each camera, through the same dL and smoothing
// steps as the run, averaged per pixel into floor models (nodes/floor_calibration.h), with the
// numbers an operator needs to judge the result before using it.
#pragma once

#include <array>
#include <string>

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

// Calibrates every camera over config.floor_calibration.frames frames (or `frames` if > 0),
// taking frames at cycles first_cycle, first_cycle + 1, ... . The cameras must look at free,
// flat floor. With card_cameras (the same cameras, mounted the same, looking at the same floor
// under a darker card), as many frames of those follow, and each model gets the camera's
// amplitude slope from the two (nodes::EstimateAmplitudeSlope; 0 where it could not be
// estimated, which the report shows). Throws ConfigError if a camera delivers no frame.
engine::FloorModels CalibrateFloor(const engine::RobotConfig& config,
                                   const std::vector<hw::TofCamera*>& cameras, int frames,
                                   FloorCalibrationReport* report,
                                   uint64_t first_cycle = 1ull << 40,
                                   const std::vector<hw::TofCamera*>* card_cameras = nullptr);

// One line per camera: frames, invalid pixels, mean / max deviation from the mount geometry.
std::string FormatFloorCalibrationReport(const FloorCalibrationReport& report);

}  // namespace tofguard::robot
