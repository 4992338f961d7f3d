// Smoothing of the distance image (SPEC §3 step 2, thesis 3.3 and Table 4.2): a mean, Gaussian
// or median filter of 3 x 3, 5 x 5 or 7 x 7 pixels, or none, that averages only over VALID
// pixels, those with a finite distance and dL <= the uncertainty threshold (step 3). Pure,
// thread-safe as long as each caller has its own SmoothingScratch.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "core/options.h"

namespace tofguard::nodes {

struct SmoothingOptions {
  enum class Kind { kOff, kMean, kGaussian, kMedian };

  Kind kind = Kind::kMean;
  int kernel = 5;  // side of the square window in pixels: 3, 5 or 7
  // Standard deviation of the Gaussian in pixels; 0 = OpenCV's default for the kernel size
  // (cv::getGaussianKernel with sigma <= 0: for 3, 5 and 7 its fixed binomial-like tables, close
  // to sigma = 0.3 * ((kernel - 1) / 2 - 1) + 0.8, i.e. 0.8, 1.1 and 1.4 px).
  double gaussian_sigma_px = 0.0;
  // Mean and Gaussian: a neighbour whose distance differs by more than this share from the
  // pixel's reference (the median of its valid 3 x 3, or its own distance where that is nearer
  // than the gate below the median) is left out
  // of the pixel's window, like an invalid one, so that a depth edge (a thin leg before the floor
  // behind it) is not smeared into ranges between the two sides. 0 = off. The floor's range grows
  // by at most 2 % per pixel at the far edge of the default view and its noise is 1-3 %: a gate
  // well above both leaves the floor's windows whole.
  double edge_fraction = 0.0;
  // Mean and Gaussian: before smoothing, a mixed pixel, between its two neighbours along the
  // rows or the columns and more than this share of its distance from each, takes the nearer
  // neighbour's distance (SnapMixedPixels). 0 = off.
  double mixed_fraction = 0.0;

  static constexpr double kMaxSigma = 10.0;
  static constexpr double kMaxEdgeFraction = 1.0;
  static constexpr double kMinMixedFraction = 0.005;  // below, the floor's own gradient
  static constexpr double kMaxMixedFraction = 1.0;
  // The first problem with these options, or "" if they are valid. The kernel is checked even
  // when the filter is off, so that a config that turns smoothing on later is already valid.
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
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
  // With mixed_fraction: the input with its mixed pixels snapped (SnapMixedPixels).
  cv::Mat_<float> snapped;
  // The 1-D filter weights K, kernel values, for weights_kind / weights_kernel /
  // weights_sigma_px (recomputed when those change).
  std::array<float, 7> weights{};
  SmoothingOptions::Kind weights_kind = SmoothingOptions::Kind::kOff;
  int weights_kernel = 0;
  double weights_sigma_px = -1.0;
};

// Mixed pixels at depth edges (SPEC §7): a pixel whose footprint covers a near surface and the
// far one behind it sums both returns and reads between them, where nothing is (a thin leg's
// silhouette against the floor behind it). It belongs to neither side; it takes the nearer
// one's distance, the safe side, so that it still counts as evidence of the near surface
// (unlike flying_pixels, which makes it unreliable). Copies distance_m into *out, where every
// VALID pixel (as in SmoothDistance) whose two VALID neighbours along the rows or the columns
// lie on either side of it, each more than mixed_fraction of its distance away, takes the
// nearer of them (of all four if both axes qualify). Pixels on the image border and next to an
// invalid one keep their distance. Returns the number of pixels changed. distance_m and dl_m
// must have one size (CV_Assert); *out must not be distance_m.
int SnapMixedPixels(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                    double dl_threshold_m, double mixed_fraction, cv::Mat_<float>* out);

// Smooths distance_m into *out (created only if its size differs; may be distance_m itself):
// a VALID pixel (finite distance and dl_m <= dl_threshold_m; a NaN dL is not valid) becomes
// the mean, Gaussian or median of its VALID neighbours and itself, so the result stays within
// their distances; where a mean or Gaussian window is cut (image border, invalid neighbour) it
// takes a clamped least-squares plane through them instead, since a one-sided mean would read
// the range gradient as an obstacle or a dip. With edge_fraction, a neighbour beyond that share
// from the pixel's reference (the median of its valid 3 x 3, or its own distance where that is
// nearer than the gate below the median)
// counts as invalid for that pixel, and with mixed_fraction the mixed pixels are snapped first
// (SnapMixedPixels). Any other pixel keeps its input (an unreliable pixel's raw reading feeds the
// drop rule); kOff copies the input. Each rule and why: docs/method.md, 'Smoothing'. distance_m and
// dl_m must have one size and options.kernel must be 3, 5 or 7 (CV_Assert, throws cv::Exception
// otherwise); the other options are used as given (call Validate first).
void SmoothDistance(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                    double dl_threshold_m, const SmoothingOptions& options,
                    SmoothingScratch* scratch, cv::Mat_<float>* out);

}  // namespace tofguard::nodes
