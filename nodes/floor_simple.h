// Floor classification by distance (SPEC §3 steps 3-5, thesis 4.5.5.1): each pixel's measured
// range d_M is compared with the range d_T at which its ray meets the floor plane the robot
// stands on, using the relative deviation dd = |d_T - d_M| / d_T (eq. 4.5). Pure, thread-safe.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "engine/types.h"
#include "nodes/uncertainty.h"

namespace tofguard::nodes {

struct FloorOptions {
  double threshold = 0.07;  // relative deviation above which a pixel is not floor (thesis 7-12 %)
  // How far beyond the floor an UNRELIABLE pixel must read to count as a drop (thesis 5.1.1's
  // safety exception). Its noise is large (dL above threshold), so at the plain threshold every
  // noisy far floor pixel would become a phantom drop. A drop of depth D reads D / h_C beyond
  // the floor on every pixel's ray, so 0.2 keeps drops from 8 cm deep at 0.40 m camera height
  // even where the floor is too dark or far to trust; reliable pixels see 3 cm drops.
  double unreliable_negative_threshold = 0.2;

  static constexpr double kMinThreshold = 0.005;
  static constexpr double kMaxThreshold = 0.5;
  std::string Validate() const;
};

// Classifies every pixel into *classes (PixelClass values, sized like distance_m), in this
// order of precedence:
//   - NaN distance                                   -> kNoReturn
//   - d_M > d_T * (1 + threshold) for a reliable pixel, or d_M > d_T * (1 +
//     unreliable_negative_threshold) for an unreliable one -> kNegative (looks past an edge
//     into a drop; kept even when unreliable, for safety, thesis 5.1.1)
//   - dL > uncertainty.threshold_m                   -> kUnreliable
//   - dd <= threshold                                -> kFloor
//   - otherwise (d_M < d_T * (1 - threshold), or d_T = +inf: the ray never meets the floor,
//     so whatever it sees stands above it)           -> kObstacle
// A NaN dL counts as unreliable. The three inputs must have one size (CV_Assert, throws
// cv::Exception otherwise); *classes is created only if its size differs. Returns the number of
// pixels per class, indexed by PixelClass.
std::array<int, kPixelClassCount> ClassifyFloorSimple(const cv::Mat_<float>& distance_m,
                                                      const cv::Mat_<float>& dl_m,
                                                      const cv::Mat_<float>& floor_range_m,
                                                      const FloorOptions& floor,
                                                      const UncertaintyOptions& uncertainty,
                                                      cv::Mat_<uint8_t>* classes);

}  // namespace tofguard::nodes
