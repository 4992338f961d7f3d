// The slope floor test, the normal-vector test the thesis hoped for (6.2, after Klasing et al.
// 2009): a pixel the calibrated window test (thesis 4.5.5.2) calls an obstacle is floor after
// all when the surface around it is a drivable incline, so that a ramp is floor while a step,
// a box or a table top stays an obstacle. Pure, thread-safe.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "engine/robot_model.h"
#include "engine/types.h"

namespace tofguard::nodes {

struct SlopeFloorOptions {
  // The steepest incline the robot drives (the ramp scene is 10 deg): a drivable surface rises
  // at most this steeply from the floor the robot stands on.
  double max_incline_deg = 12.0;
  // The steepest local surface tilt (its normal from vertical) still taken for floor: the
  // incline plus the scatter of the fitted normal at the far edge of the view, where the
  // smoothed floor still scatters by about 1 cm in height. Steps, box faces and object sides
  // stand at 60-90 deg.
  double max_tilt_deg = 20.0;
  // The local surface of a pixel is fitted through its neighbours up to this many pixels away
  // along both image axes (least squares: at the far edge of the view the smoothed floor still
  // scatters by about 1 cm in height, which over +-2 px reads as 15 deg of tilt, over +-8 px
  // as a few).
  int baseline_px = 4;
  // How far a drivable surface may lie above the steepest incline that starts at the near edge
  // of the camera's floor view (range noise, the calibration's residue).
  double height_tolerance_m = 0.01;

  static constexpr double kMaxInclineDeg = 45.0;
  static constexpr double kMaxTiltDeg = 60.0;
  static constexpr int kMaxBaselinePx = 8;
  // The first problem, naming the option (floor.slope.*), or "".
  std::string Validate() const;
};

// Reconsiders every kObstacle pixel of *classes (the calibrated window test's result; other
// classes are left as they are, drops included) and makes it kFloor when both hold:
//   - the local surface is drivable: the normal of the two least-squares tangents through the
//     valid points within +-baseline_px along each image axis (one-sided where a side is not
//     valid; kept an obstacle where an axis has fewer than two valid points) is within
//     max_tilt_deg of vertical;
//   - the point lies on a surface that can be reached by driving: its height above the z = 0
//     floor is at most tan(max_incline) * (its horizontal distance from the camera's foot point
//     - that of the nearest floor point in view) + height_tolerance_m (a 15 cm box top 25 cm
//     ahead is not; the tops of objects right next to the robot never are, however flat; a
//     level top far ahead is, and its front face is what the test keeps as the obstacle).
// Points are taken in the base frame on the calibration-corrected range d * d_T,geometry /
// d_T,calibrated (a calibrated floor pixel maps onto the z = 0 floor, the systematic error is
// taken out before the geometry is read); a pixel without both references uses its reading.
// Valid = finite distance and dL <= dl_threshold_m. Updates *count (pixels per class) for the
// pixels it moves. All images must have one size (CV_Assert).
void AcceptDrivableInclines(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                            const PixelGeometry& geometry,
                            const cv::Mat_<float>& calibrated_range_m,
                            const SlopeFloorOptions& options, double dl_threshold_m,
                            cv::Mat_<uint8_t>* classes, std::array<int, kPixelClassCount>* count);

}  // namespace tofguard::nodes
