// Floor classification by distance (SPEC §3 steps 3-5, thesis 4.5.5.1): each pixel's measured
// range d_M is compared with the range d_T at which its ray meets the floor plane the robot
// stands on, using the relative deviation dd = |d_T - d_M| / d_T (eq. 4.5). Pure, thread-safe.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/types.h"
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
  // A noise-aware window (beyond the thesis; off at 0): where the floor model knows each pixel's
  // floor noise (the sd of its calibration readings, PooledFloorNoise), a reliable pixel is
  // floor while it reads within max(threshold * d_T, noise_sigmas * sd) of d_T. The relative
  // window alone is a fixed height above the floor (a point z above it on a ray reads z / h_C
  // short), which the dark, far corners of the view cross by noise; there the window widens to
  // the noise, and where the floor is bright and near it stays threshold * d_T.
  double noise_sigmas = 0.0;
  static constexpr double kMaxNoiseSigmas = 20.0;
  // Per-frame floor offset (beyond the thesis; off at 0): the whole image's range jitters from
  // frame to frame (modulation clock, illumination temperature), which no spatial filter
  // removes and which moves every floor pixel by the same distance, at the near edge a larger
  // share of the window. Up to this magnitude, the frame's median d_M - d_T over its floor-like
  // pixels (FrameFloorOffset) is added to d_T before the tests. The median assumes most of
  // those pixels are floor: a low step (window < height < window + this) filling most of the
  // view would be read as the floor shifted (docs/evaluation.md); keep this near the jitter.
  double frame_offset_max_m = 0.0;
  static constexpr double kMaxFrameOffset = 0.1;
  // The offset is estimated only when at least this share of the image is floor-like
  // (reliable and within threshold * d_T + frame_offset_max_m of d_T), else it is 0.
  static constexpr double kFrameOffsetMinShare = 0.2;
  static constexpr float kFrameOffsetStep = 0.0005f;  // the estimate's resolution, metres
  // For the pixels the calibration saw reliable in fewer than half of its frames (beyond the
  // thesis; off: the model's mean reading, as the thesis): compare a reading with the floor
  // range and noise the reliably calibrated pixels imply there (ExtrapolatedFloorRange,
  // FloorNoisePerDl) instead of the mean of the raw readings. The caller (the engine) picks the
  // reference and the noise this says; the tests here use what they are given.
  bool extrapolate_reference = false;
  // Compare readings corrected for the amplitude-dependent error (beyond the thesis; 0 = off, as
  // read): where the floor model carries an amplitude slope (a calibration with the card,
  // nodes/amplitude_correction.h), a reliable pixel whose amplitude is below `below` times its
  // floor's calibrated amplitude, or above `above` times it, is corrected for the error beyond
  // that margin (CorrectAmplitude), then smoothed, and the classification compares that. A dark
  // mat on the calibrated floor reads short by the error's change with amplitude, and without
  // this looks like an obstacle (thesis Table 4.7); a white object reads long, toward the
  // floor, and its lowest part at the far edge of the view is lost in the window. The
  // projection keeps the readings as read. The caller (the engine) does it. below in [0, 1],
  // above 0 or in [1, kMaxAmplitudeAbove].
  double amplitude_correction_below = 0.0;
  double amplitude_correction_above = 0.0;
  static constexpr double kMaxAmplitudeAbove = 20.0;

  static constexpr double kMinThreshold = 0.005;
  static constexpr double kMaxThreshold = 0.5;
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// The floor noise the noise-aware window uses (FloorOptions::noise_sigmas).
struct FloorNoise {
  // Per pixel (PooledFloorNoise), NaN = unknown; null or empty = none: no noise-aware window.
  const cv::Mat_<float>* sd_m = nullptr;
  // For a reliable pixel whose sd is unknown, its noise is per_dl times its dL in this frame
  // (FloorNoisePerDl); 0 leaves such a pixel the relative window.
  float per_dl = 0.0f;

  bool empty() const { return sd_m == nullptr || sd_m->empty(); }
  // The noise of a pixel with sd `sd` and dL `dl`, NaN where unknown.
  float At(float sd, float dl, float dl_threshold_m) const {
    if (!std::isnan(sd)) return sd;
    return per_dl > 0.0f && dl <= dl_threshold_m ? per_dl * dl : sd;
  }
  // The window's half-width there: relative_m (the relative window at that range), or sigmas
  // times the pixel's noise where that is wider; unknown noise leaves relative_m.
  float HalfWidth(float sd, float dl, float dl_threshold_m, float sigmas, float relative_m) const {
    const float width = sigmas * At(sd, dl, dl_threshold_m);
    return width > relative_m ? width : relative_m;
  }
};

// The frame's common range offset against floor_range_m (see frame_offset_max_m): the median,
// to 0.5 mm, of d_M - d_T over the reliable pixels with finite d_M and d_T reading within
// threshold * d_T + frame_offset_max_m of d_T, clamped to +/- frame_offset_max_m; 0 when the
// option is off or fewer than kFrameOffsetMinShare of the pixels count. Pixels where `exclude`
// (if not empty) is not 0 are not counted: those known to see something other than the floor.
// No allocation. The inputs must have one size (CV_Assert).
float FrameFloorOffset(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                       const cv::Mat_<float>& floor_range_m, const FloorOptions& floor,
                       const UncertaintyOptions& uncertainty,
                       const cv::Mat_<uint8_t>& exclude = cv::Mat_<uint8_t>());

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
// A NaN dL counts as unreliable. With floor.frame_offset_max_m > 0, d_T is d_T +
// FrameFloorOffset throughout (the window's width stays threshold * d_T), and the offset is
// written to *frame_offset_m if given (0 otherwise). With a noise (not empty) and
// floor.noise_sigmas > 0, "threshold * d_T" above is max(threshold * d_T, noise_sigmas * sd) for
// the floor and reliable-negative tests, sd = noise.At(...) (unknown: the relative window). The
// inputs must have one size (CV_Assert, throws cv::Exception otherwise); *classes is created only
// if its size differs. Returns the number of pixels per class, indexed by PixelClass.
std::array<int, kPixelClassCount> ClassifyFloorSimple(
    const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
    const cv::Mat_<float>& floor_range_m, const FloorOptions& floor,
    const UncertaintyOptions& uncertainty, cv::Mat_<uint8_t>* classes, const FloorNoise& noise = {},
    float* frame_offset_m = nullptr);

// ClassifyFloorSimple with the frame offset given instead of estimated: d_T is d_T +
// frame_offset_m throughout (0: the plain window).
std::array<int, kPixelClassCount> ClassifyFloorWindow(
    const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
    const cv::Mat_<float>& floor_range_m, const FloorOptions& floor,
    const UncertaintyOptions& uncertainty, float frame_offset_m, cv::Mat_<uint8_t>* classes,
    const FloorNoise& noise = {});

}  // namespace tofguard::nodes
