#include "nodes/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/core/hal/hal.hpp>

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// L / sqrt(8) / 2 of eq. 4.2, so that dL = k * sqrt(I) / A.
float UncertaintyScale(double unambiguous_range_m) {
  return static_cast<float>(unambiguous_range_m / (2.0 * std::sqrt(8.0)));
}

// The rest of eq. 4.2 once sqrt(I) is known. Written so that the image loop vectorises: the
// quotient is always computed (IEEE division by zero gives inf or NaN, no trap) and then
// replaced by +inf for invalid inputs through a max, not a branch; GCC would sink a quotient
// used in only one arm of a select into a branch, and cannot if-convert it back under the
// default -ftrapping-math. Every comparison with NaN is false, so NaN inputs are invalid, and
// max(+inf, NaN) is +inf in this argument order.
inline float ScaledUncertainty(float k, float amplitude, float intensity, float sqrt_intensity) {
  const float dl_m = k * sqrt_intensity / amplitude;
  const bool valid =
      (amplitude > 0.0f) & (amplitude < kInfinity) & (intensity >= 0.0f) & (intensity < kInfinity);
  const float bound_m = valid ? -kInfinity : kInfinity;
  return std::max(bound_m, dl_m);
}

}  // namespace

void UncertaintyOptions::Describe(OptionVisitor& v) {
  v.Number("threshold_m", threshold_m, kMinThreshold, kMaxThreshold, unit::kMetres,
           "dL (eq. 4.2) above this is unreliable (thesis 0.25-0.5)");
}

std::string UncertaintyOptions::Validate() const { return ValidateOptions(*this, "uncertainty"); }

float RangeUncertainty(float amplitude, float intensity, double unambiguous_range_m) {
  // The square root only for a valid intensity: std::sqrt of a negative number is a domain error.
  const float sqrt_intensity = intensity >= 0.0f ? std::sqrt(intensity) : 0.0f;
  return ScaledUncertainty(UncertaintyScale(unambiguous_range_m), amplitude, intensity,
                           sqrt_intensity);
}

void ComputeUncertainty(const cv::Mat_<float>& amplitude, const cv::Mat_<float>& intensity,
                        double unambiguous_range_m, cv::Mat_<float>* dl_m) {
  CV_Assert(amplitude.size() == intensity.size());
  dl_m->create(amplitude.size());
  // Written in place, the square-root pass would overwrite an input before it is read.
  CV_Assert(dl_m->data != amplitude.data && dl_m->data != intensity.data);
  const float k = UncertaintyScale(unambiguous_range_m);
  // Continuous images (the normal case) are processed as one long row.
  int rows = amplitude.rows;
  int cols = amplitude.cols;
  if (amplitude.isContinuous() && intensity.isContinuous() && dl_m->isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  for (int v = 0; v < rows; ++v) {
    const float* a = amplitude[v];
    const float* i = intensity[v];
    float* dl = (*dl_m)[v];
    // Two passes per row, both vectorised: OpenCV's SIMD square root into the output row
    // (NaN for negative intensities, discarded below), then the division and the validity
    // test. A scalar std::sqrt cannot be vectorised under the default -fmath-errno.
    cv::hal::sqrt32f(i, dl, cols);
    for (int u = 0; u < cols; ++u) dl[u] = ScaledUncertainty(k, a[u], i[u], dl[u]);
  }
}

}  // namespace tofguard::nodes
