// The slope floor test: a floor test that accepts ramps, which the thesis hoped for (6.2) and
// whose RANSAC (set C) took a ramp filling the view for the floor plane. A drivable ramp is one
// plane, tilted no more than the robot can climb, that rises from the floor the robot stands
// on. So the pixels the calibrated window test (thesis 4.5.5.2) calls obstacles are searched
// for such a plane; when one is found with enough support, it takes the calibrated floor's
// place as the window's reference for those pixels: a pixel on the ramp is floor, an object on
// the ramp is still an obstacle. A step, a box top or a table top is never such a plane (level,
// or not rising from the floor), a wall or a box face is too steep, and without an accepted
// plane nothing changes (set A exactly). Pure, thread-safe as long as each caller has its own
// RansacScratch.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/robot_model.h"
#include "core/types.h"
#include "nodes/floor_simple.h"
#include "nodes/plane_fit.h"
#include "nodes/ransac_floor.h"

namespace tofguard::nodes {

struct SlopeFloorOptions {
  // The steepest incline the robot drives (the ramp scene is 10 deg). An accepted plane is
  // tilted at most this much, and a candidate point lies no higher than an incline this steep
  // could lift it, starting at the near edge of the camera's floor view.
  double max_incline_deg = 12.0;
  // How far a candidate may lie above that steepest incline, and an accepted plane above the
  // floor at the near edge of the view (range noise, the calibration's residue).
  double height_tolerance_m = 0.01;
  // The band around a plane hypothesis whose points support it (RANSAC inliers): the far
  // edge's range noise after smoothing (about 1 cm) plus the ramp surface's own.
  double inlier_distance_m = 0.02;
  // Support an accepted plane needs, as a share of the image's pixels: a ramp fills a good
  // part of the view; the tops of a few small objects do not.
  double min_support = 0.03;
  // A plane with less support than this must be bare: at most max_above_share times its
  // inliers' count of obstacle pixels may stand above it (more than inlier_distance_m). Seen
  // from 45 cm before its foot a ramp's near part lies in the floor window and only its far
  // part is obstacles, about 5 % of the image, with nothing above; a plane that small through
  // an object's lowest pixels (the 15 cm cube's foot, smeared into the floor by mixed pixels
  // and the 5 x 5 mean) or through a see-through object's readings of the floor behind it (the
  // bottle) has the object above it. A ramp with more support may carry objects (a box on it).
  double support_to_carry = 0.05;
  double max_above_share = 0.1;
  // The width an accepted plane's inliers span across its incline (horizontally, at right
  // angles to the way it rises): a ramp the robot drives onto is wider than a wheel (the
  // catalog's spans 28-38 cm in each camera's view), while a small object's face that mixed
  // pixels smear into a slope is not (the semi-transparent cup with its first, milkier wall:
  // 6-7 cm, with enough pixels near the robot to reach min_support). 0 = any width.
  double min_width_m = 0.15;
  // The relative window around an accepted plane (step 4); 0 = floor.threshold. The ramp is
  // not the surface the floor was calibrated on, so its readings keep the systematic errors
  // the calibration removes from the floor, and a narrow floor window is too narrow for it.
  double plane_threshold = 0.0;
  int iterations = 64;  // plane hypotheses drawn per frame (3 candidates each)
  // Points the hypotheses are scored on: above this many candidates they are sampled on a
  // regular grid (plane_fit::GridStep), so the cost stops growing with the resolution.
  int max_points = 3072;

  static constexpr double kMaxInclineDeg = 45.0;
  static constexpr double kMaxWidth = 2.0;
  static constexpr double kMaxAboveShare = 100.0;
  static constexpr int kMaxIterations = 10000;
  // The first problem, naming the option (floor.slope.*), or "".
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// What the incline search found in one frame.
struct InclineFit {
  bool accepted = false;
  int candidates = 0;      // obstacle pixels low enough to lie on a drivable incline
  int inliers = 0;         // of the best plane within inlier_distance_m
  float tilt_deg = 0.0f;   // of the best plane (accepted or not)
  float width_m = 0.0f;    // its inliers' extent across the incline (0 if not measured)
  int above = 0;           // obstacle pixels standing above it (0 if not measured)
  int contradictions = 0;  // floor pixels seen beneath it (step 3)
  int moved = 0;           // pixels made floor
  plane_fit::Plane plane{0.0f, 0.0f, 1.0f, 0.0f};  // the best plane, base frame (a x + ... = 0)
};

// Reconsiders the kObstacle pixels of *classes (the calibrated window test's result, with
// floor.threshold its relative window and `noise` its noise; other classes are left as they
// are, drops included): 1. candidates, the valid pixels (on the calibration-corrected range
// less frame_offset_m) low enough to lie on an incline of max_incline_deg from the near edge of
// the view; 2. RANSAC (MSAC, refit) for the best plane among them; 3. acceptance: support,
// width, bare unless it has support_to_carry, on the floor at the near edge and rising away,
// not seen through; 4. every valid kObstacle pixel within the plane's window (plane_threshold)
// becomes kFloor, an object on the ramp stays an obstacle. Each rule and why:
// docs/method.md, 'Incline floor test'. The sampler is counter-based on `stream` (cycle * 16 +
// camera in the engine): the same inputs and stream give the same result on any thread.
// Updates *count (pixels per class) for the pixels it moves. All images must have one size
// (CV_Assert).
InclineFit AcceptDrivableInclines(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                                  const PixelGeometry& geometry,
                                  const cv::Mat_<float>& calibrated_range_m,
                                  const SlopeFloorOptions& options, const FloorOptions& floor,
                                  const FloorNoise& noise, double dl_threshold_m, uint64_t stream,
                                  RansacScratch* scratch, cv::Mat_<uint8_t>* classes,
                                  std::array<int, kPixelClassCount>* count,
                                  float frame_offset_m = 0.0f);

// Marks into *mask (created at distance_m's size if it differs) with 1 the pixels that see
// `plane` (an accepted InclineFit's) rather than the floor, 0 the others: the valid ones (as
// step 1 reads them, frame_offset_m included) within inlier_distance_m of the plane where it
// stands above z = 0. The frame offset is estimated again without them (ClassifyFloor): a
// ramp filling much of the view reads short against the floor and draws the median with it.
void MarkInclinePixels(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                       const PixelGeometry& geometry, const cv::Mat_<float>& calibrated_range_m,
                       const SlopeFloorOptions& options, double dl_threshold_m,
                       const plane_fit::Plane& plane, float frame_offset_m,
                       cv::Mat_<uint8_t>* mask);

}  // namespace tofguard::nodes
