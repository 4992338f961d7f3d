#include "engine/steps.h"

#include <algorithm>
#include <exception>

#include "nodes/amplitude_correction.h"
#include "nodes/blocked_sector.h"
#include "nodes/floor_calibration.h"
#include "nodes/flying_pixels.h"
#include "nodes/merge.h"
#include "nodes/speed_governor.h"
#include "nodes/uncertainty.h"

namespace tofguard::engine {

CalibratedFloor CalibratedFloor::Of(const nodes::FloorModel& model,
                                    const cv::Mat_<float>& geometric_floor_range_m) {
  CalibratedFloor f;
  f.model = model;
  f.expected_range_m = nodes::CalibratedFloorRange(model, geometric_floor_range_m);
  f.extrapolated_range_m = nodes::ExtrapolatedFloorRange(model, geometric_floor_range_m);
  f.noise_sd_m = nodes::PooledFloorNoise(model);
  f.noise_per_dl = nodes::FloorNoisePerDl(model);
  if (!model.log_amplitude.empty()) f.floor_amplitude = nodes::FloorAmplitude(model);
  return f;
}

nodes::FloorReference CalibratedFloor::Reference(const nodes::FloorOptions& options,
                                                 const PixelGeometry* geometry) const {
  nodes::FloorReference r;
  r.geometry = geometry;
  const bool extrapolate = options.extrapolate_reference;
  r.calibrated_range_m = extrapolate ? &extrapolated_range_m : &expected_range_m;
  r.calibrated_noise = {&noise_sd_m, extrapolate ? noise_per_dl : 0.0f};
  return r;
}

CameraSetup MakeCameraSetup(const CameraConfig& camera, const nodes::BeamGeometry& beams) {
  CameraSetup setup;
  setup.geometry = ComputePixelGeometry(camera.intrinsics, camera.mount);
  nodes::ComputeBlockedSector(setup.geometry, beams, &setup.blocked_m);
  setup.unambiguous_m = UnambiguousRange(camera.modulation_hz);
  return setup;
}

nodes::InputFault CheckCameraInput(bool delivered, const TofFrame& frame,
                                   const nodes::ExpectedInput& expected,
                                   const nodes::InputCheckOptions& options,
                                   nodes::InputHistory* history) {
  nodes::InputFault fault = nodes::InputFault::kMissing;
  uint64_t hash = 0;
  if (delivered) fault = nodes::CheckFrame(frame, expected, *history, options, &hash);
  return nodes::UpdateHistory(fault, frame.cycle, frame.exposure_start_ns, hash, options, history);
}

nodes::InputFault CheckLaserInput(bool delivered, const LaserScan& scan,
                                  const nodes::ExpectedInput& expected,
                                  const nodes::InputCheckOptions& options,
                                  nodes::InputHistory* history) {
  nodes::InputFault fault = nodes::InputFault::kMissing;
  uint64_t hash = 0;
  if (delivered) fault = nodes::CheckScan(scan, expected, *history, options, &hash);
  return nodes::UpdateHistory(fault, scan.cycle, scan.stamp_ns, hash, options, history);
}

void BlankLaserScan(const LaserConfig& laser, uint64_t cycle, int64_t stamp_ns, LaserScan* scan) {
  scan->cycle = cycle;
  scan->stamp_ns = stamp_ns;
  scan->angle_min_rad = static_cast<float>(laser.first_angle_rad);
  scan->angle_increment_rad = static_cast<float>(laser.angle_step_rad);
  scan->range_max_m = static_cast<float>(laser.max_range_m);
  scan->ranges_m.assign(laser.beams, kNaN);
}

void Reliability(const TofFrame& frame, double unambiguous_m, const ProcessingOptions& options,
                 CameraResult* result) {
  nodes::ComputeUncertainty(frame.amplitude, frame.intensity, unambiguous_m, &result->dl_m);
  nodes::RejectFlyingPixels(frame.distance_m, options.flying_pixels, &result->dl_m);
}

std::vector<FloorModelFeature> FloorModelFeatures(const ProcessingOptions& options,
                                                  nodes::FloorMethod method,
                                                  const nodes::FloorModel* model) {
  std::vector<FloorModelFeature> features;
  const nodes::FloorOptions& fo = options.floor;
  const bool amplitudes = model != nullptr && !model->log_amplitude.empty();
  if (fo.amplitude_correction_below > 0.0 || fo.amplitude_correction_above > 0.0) {
    features.push_back({"floor.amplitude_correction_below / _above",
                        "the model's amplitudes and amplitude slope (a calibration with the card)",
                        model != nullptr && nodes::CorrectsAmplitude(fo, *model)});
  }
  if (options.projection.range_correction_above > 0.0) {
    features.push_back({"projection.range_correction_above", "the model's amplitudes", amplitudes});
  }
  if (options.hidden_obstacles.enabled()) {
    features.push_back({"hidden_obstacles", "the model's amplitudes and per-pixel floor noise",
                        amplitudes && !model->reliable_sd_m.empty()});
  }
  if (fo.noise_sigmas > 0.0 && nodes::NeedsFloorModel(method)) {
    features.push_back({"floor.noise_sigmas", "the model's per-pixel floor noise (reliable_sd_m)",
                        model != nullptr && !model->reliable_sd_m.empty()});
  }
  return features;
}

void Smooth(const TofFrame& frame, const ProcessingOptions& options, const CalibratedFloor* floor,
            PreprocessScratch* scratch, CameraResult* result) {
  CameraResult& r = *result;
  const double threshold_m = options.uncertainty.threshold_m;
  nodes::SmoothDistance(frame.distance_m, r.dl_m, threshold_m, options.smoothing,
                        &scratch->smoothing, &r.distance_m);
  r.amplitude_corrected = false;
  const nodes::FloorOptions& fo = options.floor;
  if (floor != nullptr && nodes::CorrectsAmplitude(fo, floor->model)) {
    // Smoothed a second time only when a pixel was corrected (none: the same image).
    r.amplitude_corrected =
        nodes::CorrectAmplitude(frame.distance_m, frame.amplitude, r.dl_m, threshold_m,
                                floor->floor_amplitude, floor->model.amplitude_slope_m,
                                fo.amplitude_correction_below, fo.amplitude_correction_above,
                                &scratch->corrected_raw_m) > 0;
  }
  if (r.amplitude_corrected) {
    nodes::SmoothDistance(scratch->corrected_raw_m, r.dl_m, threshold_m, options.smoothing,
                          &scratch->smoothing, &r.corrected_m);
  }
}

void Preprocess(const TofFrame& frame, double unambiguous_m, const ProcessingOptions& options,
                const CalibratedFloor* floor, PreprocessScratch* scratch, CameraResult* result) {
  Reliability(frame, unambiguous_m, options, result);
  Smooth(frame, options, floor, scratch, result);
}

nodes::FloorOutcome Classify(const ProcessingOptions& options, nodes::FloorMethod method,
                             const CalibratedFloor* floor, const PixelGeometry& geometry,
                             double min_object_height_m, uint64_t stream,
                             nodes::RansacScratch* scratch, CameraResult* result) {
  CameraResult& r = *result;
  nodes::FloorReference reference;
  reference.geometry = &geometry;
  if (floor != nullptr) reference = floor->Reference(options.floor, &geometry);
  reference.min_object_height_m = min_object_height_m;
  const nodes::FloorOutcome outcome =
      nodes::ClassifyFloor(method, r.amplitude_corrected ? r.corrected_m : r.distance_m, r.dl_m,
                           reference, options.floor, options.ransac, options.slope,
                           options.uncertainty, stream, scratch, &r.classes);
  r.class_count = outcome.class_count;
  r.frame_offset_m = outcome.frame_offset_m;
  r.floor_fallback = outcome.fell_back;
  return outcome;
}

void ClearClasses(CameraResult* result) {
  result->class_count = {};
  result->frame_offset_m = 0.0f;
  result->floor_fallback = false;
  result->classes.setTo(static_cast<uint8_t>(PixelClass::kNoReturn));
}

bool FindsHiddenObstacles(const ProcessingOptions& options, const CalibratedFloor& floor) {
  return options.hidden_obstacles.enabled() && !floor.floor_amplitude.empty() &&
         !floor.model.reliable_sd_m.empty();
}

void Project(const TofFrame& frame, const ProcessingOptions& options, const CalibratedFloor* floor,
             const PixelGeometry& geometry, const nodes::BeamGeometry& beams,
             nodes::HiddenObstacleScratch* scratch, CameraResult* result) {
  CameraResult& r = *result;
  const nodes::ProjectionOptions& po = options.projection;
  r.range_corrected = false;
  if (floor != nullptr && nodes::CorrectsObstacleRanges(po, floor->model)) {
    const nodes::FloorReference reference = floor->Reference(options.floor, &geometry);
    r.range_corrected = nodes::CorrectObstacleRanges(
                            r.distance_m, frame.amplitude, r.classes, geometry.floor_range_m,
                            *reference.calibrated_range_m, r.frame_offset_m, floor->floor_amplitude,
                            floor->model.amplitude_slope_m, po.range_correction_above,
                            po.range_correction_margin_m, &r.projected_m) > 0;
  }
  if (floor != nullptr && FindsHiddenObstacles(options, *floor)) {
    // Marked after the range correction, so that a hidden obstacle keeps the range placed here.
    if (!r.range_corrected) r.distance_m.copyTo(r.projected_m);
    const nodes::FloorReference reference = floor->Reference(options.floor, &geometry);
    nodes::HiddenObstacleFloor hidden;
    hidden.reference_m = reference.calibrated_range_m;
    hidden.frame_offset_m = r.frame_offset_m;
    hidden.geometric_m = &geometry.floor_range_m;
    hidden.floor_amplitude = &floor->floor_amplitude;
    hidden.reliable_floor = &floor->model.reliable_sd_m;
    hidden.slope_m = floor->model.amplitude_slope_m;
    hidden.azimuth_rad = &geometry.azimuth_rad;
    hidden.pixel_pitch_rad = geometry.pixel_pitch_rad;
    const int marked =
        nodes::MarkHiddenObstacles(frame.distance_m, frame.amplitude, hidden,
                                   options.hidden_obstacles, scratch, &r.classes, &r.projected_m);
    r.range_corrected = r.range_corrected || marked > 0;
  }
  const cv::Mat_<float>& projected = r.range_corrected ? r.projected_m : r.distance_m;
  // Last, on the ranges projected: a hidden obstacle's placed range is its own.
  nodes::RejectOutlinePixels(projected, options.flying_pixels, &r.classes, &r.class_count);
  nodes::ProjectToBeams(projected, r.classes, geometry, beams, po, &r.beam_range_m);
  if (options.temporal.UsesPixelSupport()) {
    nodes::KeepSupportedPixels(r.classes, options.temporal.pixel_support, &r.supported_classes);
    nodes::ProjectToBeams(projected, r.supported_classes, geometry, beams, po,
                          &r.supported_beam_range_m);
  }
}

void BlockSector(const std::vector<float>& blocked_m, CameraResult* result) {
  std::copy(blocked_m.begin(), blocked_m.end(), result->beam_range_m.begin());
}

std::string MergeCycle(const LaserScan& laser, std::span<const CameraResult* const> cameras,
                       const nodes::MergeOptions& options, VirtualScan* scan) {
  try {
    nodes::MergeScan(laser, cameras, options, scan);
    return "";
  } catch (const std::exception& e) {
    // Nothing trustworthy left for this cycle: every beam blocked, never free.
    std::fill(scan->range_m.begin(), scan->range_m.end(),
              static_cast<float>(options.laser_blocked_range_m));
    std::fill(scan->source.begin(), scan->source.end(), BeamSource::kLaser);
    std::fill(scan->degraded.begin(), scan->degraded.end(), uint8_t{1});
    scan->degraded_any = true;
    return e.what();
  }
}

double ReactionTime(double period_s, int confirm_cycles, int64_t p99_ns) {
  return period_s * std::max(1, confirm_cycles) + p99_ns * 1e-9;
}

void Govern(std::span<const bool> camera_ok, bool laser_ok, double period_s, int confirm_cycles,
            int64_t p99_ns, const nodes::SpeedGovernorOptions& options,
            double degraded_speed_factor, VirtualScan* scan) {
  scan->reaction_time_s = ReactionTime(period_s, confirm_cycles, p99_ns);
  int cameras_out = 0;
  for (bool ok : camera_ok) cameras_out += ok ? 0 : 1;
  scan->sources_out = cameras_out + (laser_ok ? 0 : 1);
  scan->degraded_any = scan->degraded_any || scan->sources_out > 0;
  scan->max_speed_mps = nodes::GovernedSpeed(
      nodes::MaxSafeSpeed(scan->reaction_time_s, options.detection_distance_m,
                          options.deceleration_mps2),
      cameras_out, static_cast<int>(camera_ok.size()), !laser_ok, degraded_speed_factor);
}

}  // namespace tofguard::engine
