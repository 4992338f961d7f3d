// The bodies of the graph's nodes as plain functions over the data they read and write: no
// oneTBB, no slot, no engine, so that each is tested alone (tests/engine/steps_test.cpp). The
// graph (engine/engine.cpp) calls them in this order per camera: Check*Input, Reliability,
// Smooth, Classify, Project (or BlockSector when the frame is not used); then MergeCycle and
// Govern.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/robot_model.h"
#include "core/types.h"
#include "engine/config.h"
#include "nodes/floor_classifier.h"
#include "nodes/hidden_obstacles.h"
#include "nodes/input_check.h"
#include "nodes/projection.h"
#include "nodes/ransac_floor.h"
#include "nodes/smoothing.h"

namespace tofguard::engine {

// A camera's floor model ready for the classification: the model and its expected floor range
// per pixel (nodes::CalibratedFloorRange against the mount geometry).
struct CalibratedFloor {
  static CalibratedFloor Of(const nodes::FloorModel& model,
                            const cv::Mat_<float>& geometric_floor_range_m);

  nodes::FloorModel model;
  cv::Mat_<float> expected_range_m;
  cv::Mat_<float> extrapolated_range_m;  // nodes::ExtrapolatedFloorRange
  cv::Mat_<float> noise_sd_m;            // nodes::PooledFloorNoise(model), for floor.noise_sigmas
  float noise_per_dl = 0.0f;             // nodes::FloorNoisePerDl(model), where noise_sd_m is NaN
  cv::Mat_<float> floor_amplitude;       // nodes::FloorAmplitude(model), empty without one

  // The reference and noise the classification of a camera with `geometry` uses under
  // `options` (floor.extrapolate_reference). Points into *this.
  nodes::FloorReference Reference(const nodes::FloorOptions& options,
                                  const PixelGeometry* geometry) const;
};

// An optional step that takes data from a camera's floor model, asked for by the options: the
// run says which are in use and which the model cannot serve (then the step is off).
struct FloorModelFeature {
  const char* option;  // "floor.amplitude_correction_below / _above", ...
  const char* needs;   // "the model's amplitudes and amplitude slope (calibrate with a card)"
  bool available = false;
};
// The features `options` turns on for a camera with floor method `method` and `model` (null:
// none loaded); empty when the options ask for none.
std::vector<FloorModelFeature> FloorModelFeatures(const ProcessingOptions& options,
                                                  nodes::FloorMethod method,
                                                  const nodes::FloorModel* model);

// A camera's fixed facts, computed once from its config.
struct CameraSetup {
  PixelGeometry geometry;
  std::vector<float> blocked_m;  // per beam, the near edge of the view (nodes/blocked_sector.h)
  double unambiguous_m = 0.0;    // UnambiguousRange of the modulation frequency
};
CameraSetup MakeCameraSetup(const CameraConfig& camera, const nodes::BeamGeometry& beams);

// The boundary checks of one delivered (or not) input and its source's history: kOk when the
// input may be used. `delivered` false (the sensor returned nothing or threw) is kMissing.
nodes::InputFault CheckCameraInput(bool delivered, const TofFrame& frame,
                                   const nodes::ExpectedInput& expected,
                                   const nodes::InputCheckOptions& options,
                                   nodes::InputHistory* history);
nodes::InputFault CheckLaserInput(bool delivered, const LaserScan& scan,
                                  const nodes::ExpectedInput& expected,
                                  const nodes::InputCheckOptions& options,
                                  nodes::InputHistory* history);
// The scan a refused laser is replaced by: every beam NaN, which the merge reports blocked.
void BlankLaserScan(const LaserConfig& laser, uint64_t cycle, int64_t stamp_ns, LaserScan* scan);

// Scratch of Preprocess, reused across cycles.
struct PreprocessScratch {
  nodes::SmoothingScratch smoothing;
  cv::Mat_<float> corrected_raw_m;  // the raw distances corrected to the floor's amplitude
};

// The preprocessing chain the classification and the floor calibration share, in two steps
// (two nodes of the graph). Reliability: dL (eq. 4.2) into result->dl_m, with flying pixels
// made unreliable. Smooth: the distances smoothed over reliable pixels into distance_m, and,
// with a floor model that has an amplitude slope and floor.amplitude_correction_*, the raw
// reading corrected to the floor's amplitude and smoothed again into corrected_m
// (amplitude_corrected says whether it was). `floor` may be null.
void Reliability(const TofFrame& frame, double unambiguous_m, const ProcessingOptions& options,
                 CameraResult* result);
void Smooth(const TofFrame& frame, const ProcessingOptions& options, const CalibratedFloor* floor,
            PreprocessScratch* scratch, CameraResult* result);
// Both.
void Preprocess(const TofFrame& frame, double unambiguous_m, const ProcessingOptions& options,
                const CalibratedFloor* floor, PreprocessScratch* scratch, CameraResult* result);

// The floor test of the camera's method on the preprocessed result: result->classes and the
// class counts; returns the outcome (fallback, RANSAC fit). `stream` seeds the RANSAC sampler.
// `min_object_height_m` is the camera's (CameraConfig::min_object_height_m).
nodes::FloorOutcome Classify(const ProcessingOptions& options, nodes::FloorMethod method,
                             const CalibratedFloor* floor, const PixelGeometry& geometry,
                             double min_object_height_m, uint64_t stream,
                             nodes::RansacScratch* scratch, CameraResult* result);
// A frame not used: every pixel kNoReturn, no counts.
void ClearClasses(CameraResult* result);

// Whether `options` ask for hidden obstacles (hidden_obstacles) and `floor` can give them (the
// model's amplitudes and reliable_sd_m).
bool FindsHiddenObstacles(const ProcessingOptions& options, const CalibratedFloor& floor);

// The obstacle and drop pixels into the laser's beams (nearest per beam), with the bright
// obstacles' ranges corrected where the options and the floor model say so, and, with
// hidden_obstacles and a floor model that has amplitudes and reliable_sd_m, the hidden
// obstacles marked in result->classes first (nodes::MarkHiddenObstacles, buffers in *scratch)
// and placed in result->projected_m.
void Project(const TofFrame& frame, const ProcessingOptions& options, const CalibratedFloor* floor,
             const PixelGeometry& geometry, const nodes::BeamGeometry& beams,
             nodes::HiddenObstacleScratch* scratch, CameraResult* result);
// No frame is never free space: the camera's whole sector at its near edge (SPEC §8).
void BlockSector(const std::vector<float>& blocked_m, CameraResult* result);

// The merge of the laser and the cameras into the scan. A merge that throws leaves every beam
// blocked at merge.laser_blocked_range_m and degraded; returns its message ("" when merged).
std::string MergeCycle(const LaserScan& laser, std::span<const CameraResult* const> cameras,
                       const nodes::MergeOptions& options, VirtualScan* scan);

// The time from an obstacle appearing to the planner having it: the wait for the next cycle's
// exposure (one period), the cycles temporal confirmation holds a first-seen obstacle back
// (confirm_cycles - 1 periods; the worst case, as an unsupported detection waits) and the
// recent end-to-end latency p99.
double ReactionTime(double period_s, int confirm_cycles, int64_t p99_ns);

// The speed governor on a merged scan: sources out, degraded_any, reaction time (ReactionTime)
// and eq. 4.1's speed, lowered while a source is out.
void Govern(std::span<const bool> camera_ok, bool laser_ok, double period_s, int confirm_cycles,
            int64_t p99_ns, const nodes::SpeedGovernorOptions& options,
            double degraded_speed_factor, VirtualScan* scan);

}  // namespace tofguard::engine
