// The floor classification step (SPEC §3 steps 3-5) behind one interface: simple distance
// (eq. 4.4/4.5 against the mount geometry), floor calibration (the same window against each
// pixel's calibrated floor reading) or RANSAC plane, chosen per camera and per cycle. Every
// method yields negative obstacles: a pixel reading beyond its expected floor point is kNegative,
// and the projection puts its virtual obstacle at the expected floor distance on its ray.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/robot_model.h"
#include "core/types.h"
#include "nodes/floor_simple.h"
#include "nodes/floor_slope.h"
#include "nodes/ransac_floor.h"
#include "nodes/uncertainty.h"

namespace tofguard::nodes {

enum class FloorMethod : uint8_t { kSimple, kCalibrated, kRansac, kSlope };
inline constexpr const char* kFloorMethodNames[] = {"simple", "calibrated", "ransac", "slope"};

// "simple", "calibrated", "ransac", "slope" (the config file's names).
const char* FloorMethodName(FloorMethod method);
// Sets *method and returns true for one of FloorMethodName's names; false otherwise.
bool ParseFloorMethod(const std::string& name, FloorMethod* method);
// Whether the method compares with a floor model (calibrated, slope): a camera using it needs one.
bool NeedsFloorModel(FloorMethod method);

// What one camera's classification needs besides the frame, fixed per camera and mount.
struct FloorReference {
  const PixelGeometry* geometry = nullptr;  // rays and the mount geometry's d_T
  // Calibrated d_T per pixel (CalibratedFloorRange), empty when no floor model is loaded.
  const cv::Mat_<float>* calibrated_range_m = nullptr;
  // The model's floor noise (PooledFloorNoise, FloorNoisePerDl), for floor.noise_sigmas.
  FloorNoise calibrated_noise;
  // The camera's minimum object height (CameraConfig::min_object_height_m), 0 = none: the
  // relative windows become min / h_C (h_C = the optical centre's height above the floor; a
  // point z above or below the floor on a ray reads z / h_C short or long of its reference,
  // whatever that reference's own range error), and the RANSAC plane's floor band this height.
  double min_object_height_m = 0.0;
};

struct FloorOutcome {
  std::array<int, kPixelClassCount> class_count{};
  FloorMethod used = FloorMethod::kSimple;  // the method that classified this frame
  // RANSAC only: the fit, and whether it was refused so that simple distance classified the
  // frame instead (used = kSimple).
  RansacFloorFit fit;
  bool fell_back = false;
  InclineFit incline;  // kSlope only: the incline search
  // kCalibrated and kSlope: the frame's common range offset the window took out
  // (FrameFloorOffset; 0 when floor.frame_offset_max_m is 0 or it was not estimated).
  float frame_offset_m = 0.0f;
  // kSlope: the offset was estimated again without an accepted incline's pixels
  // (MarkInclinePixels), and the frame classified again with it.
  bool offset_reestimated = false;
};

// `floor` with its relative window made the height min_object_height_m above the floor for a
// camera camera_height_m above it (clamped to floor.threshold's range); `floor` itself when
// either is 0.
FloorOptions WindowForHeight(const FloorOptions& floor, double min_object_height_m,
                             double camera_height_m);

// Classifies distance_m (smoothed) with dl_m into *classes by `method`, with the relative
// windows of WindowForHeight(floor, reference.min_object_height_m, camera height):
//   - kSimple: ClassifyFloorSimple against the mount geometry's d_T;
//   - kCalibrated: ClassifyFloorSimple against the calibrated d_T (and its noise, where
//     floor.noise_sigmas asks for it and the reference has it); without one it throws
//     std::invalid_argument (the engine refuses that configuration before a cycle runs);
//   - kSlope: kCalibrated, then AcceptDrivableInclines with `slope` on the ranges less the
//     frame offset the window took out (a ramp is floor, a step is not; sampler stream
//     `stream`, buffers in *scratch); throws like kCalibrated without a floor model;
//   - kRansac: FitFloorPlane (sampler stream `stream`, buffers in *scratch) and, if the plane is
//     accepted, ClassifyFloorPlane against it; a refused plane (tilted, at the wrong height, too
//     little support: a table top filling the view is not the floor) falls back to kSimple for
//     this frame, and says so.
// Thread-safe for distinct outputs and scratch.
FloorOutcome ClassifyFloor(FloorMethod method, const cv::Mat_<float>& distance_m,
                           const cv::Mat_<float>& dl_m, const FloorReference& reference,
                           const FloorOptions& floor, const RansacFloorOptions& ransac,
                           const SlopeFloorOptions& slope, const UncertaintyOptions& uncertainty,
                           uint64_t stream, RansacScratch* scratch, cv::Mat_<uint8_t>* classes);

}  // namespace tofguard::nodes
