// Smoothing of the distance image (SPEC §3 step 2, thesis 3.3 and Table 4.2): a mean, Gaussian
// or median filter of 3 x 3, 5 x 5 or 7 x 7 pixels, or none, that averages only over VALID
// pixels, those with a finite distance and dL <= the uncertainty threshold (step 3). Pure,
// thread-safe as long as each caller has its own SmoothingScratch.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace tofguard::nodes {

struct SmoothingOptions {
  enum class Kind { kOff, kMean, kGaussian, kMedian };

  Kind kind = Kind::kMean;
  int kernel = 5;  // side of the square window in pixels: 3, 5 or 7
  // Standard deviation of the Gaussian in pixels; 0 = OpenCV's default for the kernel size
  // (cv::getGaussianKernel with sigma <= 0: for 3, 5 and 7 its fixed binomial-like tables, close
  // to sigma = 0.3 * ((kernel - 1) / 2 - 1) + 0.8, i.e. 0.8, 1.1 and 1.4 px).
  double gaussian_sigma_px = 0.0;

  static constexpr double kMaxSigma = 10.0;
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
  // Median: the valid distances, NaN elsewhere, with a NaN border of kernel / 2 (padded_radius).
  cv::Mat_<float> padded;
  int padded_radius = -1;
  // Mean and Gaussian, the separable normalised convolution: one image row of d * m and of m
  // (m = 1 where valid, 0 elsewhere) with a zero border of kernel / 2 columns, and their
  // horizontal sums K * (d * m) and K * m for all rows with a zero border of kernel / 2 rows
  // (sums_radius), which the vertical pass then filters.
  cv::Mat_<float> row_dm, row_m;
  cv::Mat_<float> sum_dm, sum_m;
  int sums_radius = -1;
  // Mean and Gaussian: the weight K * m each pixel's window had (below the full window's where
  // it was cut), and the valid distances in `padded` for recomputing those pixels.
  cv::Mat_<float> den;
  // The 1-D filter weights K, kernel values, for weights_kind / weights_kernel /
  // weights_sigma_px (recomputed when those change).
  std::array<float, 7> weights{};
  SmoothingOptions::Kind weights_kind = SmoothingOptions::Kind::kOff;
  int weights_kernel = 0;
  double weights_sigma_px = -1.0;
};

// Smooths distance_m into *out (created only if its size differs; may be distance_m itself):
//   - a VALID pixel (finite distance and dl_m <= dl_threshold_m; a NaN dL is not valid) becomes
//     the filter of its VALID neighbours only: for mean and Gaussian the normalised convolution
//     (K * (d * m)) / (K * m), m = 1 where valid and 0 elsewhere, K the box or OpenCV's
//     Gaussian kernel (cv::getGaussianKernel, sigma_y = sigma_x), i.e. sum(w * d) / sum(w) over
//     the valid neighbours, computed as two 1-D passes. Where the window is cut (within
//     kernel / 2 of the image border, or next to an invalid pixel), the pixel becomes instead
//     the value at the pixel of the weighted least-squares plane d = a + b dx + c dy through
//     its valid neighbours, clamped to their smallest and largest distance (the mean where
//     they cannot fix a plane, or when the window lost at most 10 % of its weight, where the
//     mean's pull is small). A one-sided mean would pull the pixel toward one side of the
//     range gradient (a floor's range grows by 2 cm per row at the far edge of the view), and
//     that bias reads as an obstacle or a dip; the plane follows any linear gradient. For
//     the median the median of their
//     distances (for an even count the lower of the two middle ones, the nearer reading, so
//     that the result is always one of the measured distances). Neighbours outside the image do
//     not count, as with OpenCV's BORDER_CONSTANT 0 applied to both d * m and m. The pixel
//     itself always counts, so the result lies between the smallest and the largest of the
//     distances it was computed from (up to float rounding for mean and Gaussian). There is no
//     edge-preserving window: a valid outlier is averaged with its neighbours like any pixel,
//     so a single short reading on the floor does not survive as an obstacle;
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
