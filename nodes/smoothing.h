// Smoothing of the distance image (SPEC §3 step 2, thesis 3.3 and Table 4.2): a mean, Gaussian
// or median filter of 3 x 3, 5 x 5 or 7 x 7 pixels, or none, that averages only over VALID
// pixels, those with a finite distance and dL <= the uncertainty threshold (step 3). Pure,
// thread-safe as long as each caller has its own SmoothingScratch.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

namespace tofguard::nodes {

struct SmoothingOptions {
  enum class Kind { kOff, kMean, kGaussian, kMedian };

  Kind kind = Kind::kMean;
  int kernel = 5;  // side of the square window in pixels: 3, 5 or 7
  // Standard deviation of the Gaussian in pixels; 0 = OpenCV's default for the kernel size,
  // 0.3 * ((kernel - 1) / 2 - 1) + 0.8 (cv::getGaussianKernel), i.e. 0.8, 1.1 and 1.4 px.
  double gaussian_sigma_px = 0.0;
  // Mean and Gaussian only: a neighbour counts only if its distance is within this fraction of
  // the centre pixel's, |d_n - d_c| <= edge_window * d_c (0.1 = 10 %), so that a near object is
  // not averaged into the floor behind it (which would add flying pixels between the two) nor
  // the floor into the object; 0 disables the window. An isolated reading further off than the
  // window from all its neighbours is then kept as it is. The median, edge-preserving by
  // construction and meant to remove exactly such isolated spikes, ignores it.
  double edge_window = 0.1;

  static constexpr double kMaxSigma = 10.0;
  static constexpr double kMaxEdgeWindow = 1.0;
  // The first problem with these options, or "" if they are valid. The kernel is checked even
  // when the filter is off, so that a config that turns smoothing on later is already valid.
  std::string Validate() const;
};

// "off", "mean", "gaussian", "median" (the config file's names).
const char* KindName(SmoothingOptions::Kind kind);
// Sets *kind and returns true for one of KindName's names (exact, lower case); false otherwise,
// *kind unchanged.
bool ParseKind(const std::string& name, SmoothingOptions::Kind* kind);

// Buffers SmoothDistance reuses from call to call: created when the image size or the kernel
// changes, never in steady state. One per caller; not to be shared between threads.
struct SmoothingScratch {
  cv::Mat_<float> padded;  // valid distances, NaN elsewhere, with a NaN border of kernel / 2
  int padded_radius = -1;  // the border's width
  // Filter weights of the window, row-major kernel x kernel, for weights_kind / weights_kernel /
  // weights_sigma_px (recomputed when those change).
  std::array<float, 49> weights{};
  SmoothingOptions::Kind weights_kind = SmoothingOptions::Kind::kOff;
  int weights_kernel = 0;
  double weights_sigma_px = -1.0;
};

// Smooths distance_m into *out (created only if its size differs; may be distance_m itself):
//   - a VALID pixel (finite distance and dl_m <= dl_threshold_m; a NaN dL is not valid) becomes
//     the filter of its VALID neighbours only: for mean and Gaussian the normalised convolution
//     sum(w * d) / sum(w) over them, for the median the median of their distances (for an
//     even count the lower of the two middle ones, the nearer reading, so that the result is
//     always one of the measured distances). Neighbours outside the image do not count,
//     as with OpenCV's BORDER_CONSTANT 0 applied to both d * mask and mask. Mean and Gaussian
//     also skip neighbours outside options.edge_window. The pixel itself always counts, so the
//     result lies between the smallest and the largest of the distances it was computed from;
//   - any other pixel keeps its input value: a hole stays NaN, and an unreliable pixel keeps
//     its raw reading, which the floor step still needs for the drop rule (an unreliable pixel
//     reading beyond the floor is a negative obstacle);
//   - kOff copies the input.
// distance_m and dl_m must have one size and options.kernel must be 3, 5 or 7 (CV_Assert, throws
// cv::Exception otherwise); the other options are used as given (call Validate first).
void SmoothDistance(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                    double dl_threshold_m, const SmoothingOptions& options,
                    SmoothingScratch* scratch, cv::Mat_<float>* out);

}  // namespace tofguard::nodes
