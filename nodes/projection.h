// Projection of a camera's obstacle pixels into the laser's scan plane and reduction to the
// nearest point per laser beam (SPEC §3 steps 5-7, thesis 4.5.6-4.5.7, eqs. 4.6-4.14, in
// REP-103 frames). Pure, thread-safe.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/robot_model.h"
#include "core/types.h"

namespace tofguard::nodes {

// The laser's beams as seen from the base frame.
struct BeamGeometry {
  double origin_x_m = 0.0;  // laser origin in the base frame
  double origin_y_m = 0.0;
  double yaw_rad = 0.0;  // laser frame yaw in the base frame
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  int beams = 0;
  double range_max_m = 0.0;

  static BeamGeometry FromLaser(const LaserConfig& laser);
  // The first problem with this geometry, or "" if it is usable: at least one beam, a positive
  // increment (counter-clockwise, REP-103) spanning at most a full turn, a finite positive range.
  std::string Validate() const;
  // Beam index nearest to a laser-frame angle (any turn: the angle is wrapped), or -1 outside
  // [angle_min - inc/2, angle_max + inc/2]; a tie halfway between two beams goes to the higher.
  int BeamIndex(double angle_rad) const;
};

struct ProjectionOptions {
  // Points above this height (base frame) cannot hit the robot and are not projected.
  double max_height_m = 0.6;
  // With a floor model that has amplitudes: an obstacle pixel at least this many times as bright
  // as its floor's calibrated amplitude is projected at its calibrated range, less
  // range_correction_margin_m toward the robot (nodes::CorrectObstacleRanges). 0 = off, else
  // >= 1.
  double range_correction_above = 0.0;
  double range_correction_margin_m = 0.04;
  static constexpr double kMaxRangeCorrectionAbove = 100.0;
  static constexpr double kMaxRangeCorrectionMargin = 0.5;

  static constexpr double kMinMaxHeight = 0.05;
  static constexpr double kMaxMaxHeight = 5.0;
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Fills *beam_range_m (resized to beams.beams, every entry reset to +inf first) with, per beam,
// the smallest laser-frame range of the projected points: kObstacle pixels at their measured
// point, kNegative pixels at their expected floor point (the edge of the drop, thesis
// Fig. 4.18), on its bearing but no farther than where the drop begins along the pixel's line of
// sight (the floor point of the nearest pixel of its run of kNegative pixels toward the near
// edge of the view). Other classes are not projected. Points outside the scan's angular range,
// beyond range_max_m, above max_height_m or NaN are dropped. A point goes to every beam its pixel's
// footprint (pitch * d wide) spans, and always to the nearest one: at range the beams are
// denser than the pixels, and a thin hazard would otherwise leave free beams between the ones
// it covers. The footprint, its limits and the binning: docs/method.md, 'Projection to laser
// beams'. distance_m, classes and the geometry's images must have one size (CV_Assert, throws
// cv::Exception otherwise).
void ProjectToBeams(const cv::Mat_<float>& distance_m, const cv::Mat_<uint8_t>& classes,
                    const PixelGeometry& geometry, const BeamGeometry& beams,
                    const ProjectionOptions& options, std::vector<float>* beam_range_m);

}  // namespace tofguard::nodes
