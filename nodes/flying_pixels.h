// Flying (mixed) pixels at depth edges (SPEC §7): a pixel whose footprint covers a near
// surface and the far one behind it sums both returns and reads a range between them, where
// nothing is. Such a pixel stands out as a step down AND a step up along one image axis.
// Marking it unreliable keeps it out of the smoothing and out of the obstacle points (the
// thesis's "grown" objects, 5.1). Pure, thread-safe.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/types.h"

namespace tofguard::nodes {

struct FlyingPixelOptions {
  bool enabled = false;
  // A pixel is flying when, along the image rows or columns, it lies strictly between its two
  // neighbours and differs from each by more than this share of its own range. The floor's
  // range grows by at most 2 % per pixel at the far edge of the default view; a mixed pixel
  // between a 15 cm object and the floor behind it differs by 10 % or more on both sides.
  double jump_fraction = 0.06;
  // After the classification, independent of `enabled`: an obstacle pixel between an obstacle
  // neighbour and a floor neighbour on the opposite side (along a row, a column or a
  // diagonal), nearer than the floor and farther than the obstacle by more than this share of
  // its range each, is a mixed pixel at the near object's outline: its range lies in the
  // object's shadow, where nothing is (a thin leg's streak behind it). It becomes unreliable.
  // A continuous surface's neighbours differ by at most the floor's 2-3 % per pixel; a
  // grazing face loses only its last pixel before the floor behind. 0 = off.
  double outline_fraction = 0.0;

  static constexpr double kMinJump = 0.005;
  static constexpr double kMaxJump = 1.0;
  static constexpr double kMinOutline = 0.01;
  // The first problem, naming the option (flying_pixels.*), or "".
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Sets *dl_m to +inf (unreliable, eq. 4.2's "no usable measurement") at every flying pixel of
// distance_m (the raw reading): finite, with both neighbours along u or along v finite, and
// (d - a) and (b - d) of one sign and both larger than jump_fraction * d for the neighbours a
// and b. Pixels on the image border and next to a hole are never flying. Does nothing when
// not enabled. Returns the number of pixels marked. distance_m and *dl_m must have one size
// (CV_Assert).
int RejectFlyingPixels(const cv::Mat_<float>& distance_m, const FlyingPixelOptions& options,
                       cv::Mat_<float>* dl_m);

// Marks the outline pixels of options.outline_fraction (above) in *classes as kUnreliable, by
// the ranges the projection uses (distance_m) and *classes as classified; pixels off the image
// are neither. Updates *class_count (obstacle to unreliable) when not null. Does nothing at 0.
// Returns the number marked. distance_m and *classes must have one size (CV_Assert).
int RejectOutlinePixels(const cv::Mat_<float>& distance_m, const FlyingPixelOptions& options,
                        cv::Mat_<uint8_t>* classes, std::array<int, kPixelClassCount>* class_count);

}  // namespace tofguard::nodes
