// Range uncertainty per pixel (SPEC §3 step 3): dL = L / sqrt(8) * sqrt(I) / (2 A), eq. 4.2,
// after May et al.; L the unambiguous range, I the intensity and A the amplitude in the
// camera's raw units. Pure functions, thread-safe.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/options.h"

namespace tofguard::nodes {

struct UncertaintyOptions {
  double threshold_m = 0.4;  // dL above this is unreliable (thesis: 0.25 to 0.5)

  static constexpr double kMinThreshold = 0.01;
  static constexpr double kMaxThreshold = 5.0;
  // The first problem with these options, or "" if they are valid.
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// dL of one pixel in metres (unambiguous_range_m > 0, e.g. UnambiguousRange(20e6) = 7.49 m);
// +inf (unreliable, never a division by zero) when the amplitude is zero or negative, the
// intensity is negative, or either input is not finite.
float RangeUncertainty(float amplitude, float intensity, double unambiguous_range_m);

// dL for every pixel into *dl_m (sized like the inputs; reuses its buffer). amplitude and
// intensity must have one size and *dl_m must not share their data (CV_Assert, throws
// cv::Exception otherwise).
void ComputeUncertainty(const cv::Mat_<float>& amplitude, const cv::Mat_<float>& intensity,
                        double unambiguous_range_m, cv::Mat_<float>* dl_m);

}  // namespace tofguard::nodes
