#include "nodes/floor_simple.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "nodes/pixel_classes.h"

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The window test d_T (1 - t) <= d_M <= d_T (1 + t) is eq. 4.5's dd <= t multiplied out, so
// there is no division per pixel. Every comparison is written so that a NaN falls to the safe
// side: a NaN dL is unreliable, never floor.
// floor_min and negative_min bound the window (d_T (1 -/+ t), or widened by the noise).
inline uint8_t PixelTests(float d_m, float dl_m, float d_t, float floor_min, float negative_min,
                          float negative_min_unreliable, float dl_threshold_m) {
  // d_T = +inf would make the window [+inf, +inf]; such a ray sees something above the floor.
  const bool floor = (d_t < kInfinity) & (d_m >= floor_min);
  const bool unreliable = !(dl_m <= dl_threshold_m);
  // d_T = +inf makes d_T (1 + t) = +inf, so a ray that never meets the floor is never negative.
  const bool negative =
      ((d_m > negative_min) & !unreliable) | ((d_m > negative_min_unreliable) & unreliable);
  const bool no_return = std::isnan(d_m);
  return (floor * kTestFloor) | (unreliable * kTestUnreliable) | (negative * kTestNegative) |
         (no_return * kTestNoReturn);
}

// std::lround of a float, inline rather than a library call per pixel: half-way cases away
// from zero. Exact for |x| < 2^23, where x - trunc(x) is exact, and for
// larger |x| too, which are whole numbers; |x| must fit an int.
inline int RoundHalfAway(float x) {
  const int t = static_cast<int>(x);  // toward zero
  const float frac = x - static_cast<float>(t);
  return t + (frac >= 0.5f) - (frac <= -0.5f);
}

}  // namespace

void FloorOptions::Describe(OptionVisitor& v) {
  v.Number("threshold", threshold, kMinThreshold, kMaxThreshold, unit::kNone,
           "relative deviation from the floor range above which a pixel is not floor");
  v.Number("unreliable_negative_threshold", unreliable_negative_threshold, kMinThreshold,
           kMaxThreshold, unit::kNone,
           "how far beyond the floor an unreliable pixel must read to be a drop");
  v.Number("noise_sigmas", noise_sigmas, 0.0, kMaxNoiseSigmas, unit::kNone,
           "window of at least this many calibrated noise sd; 0 = off");
  v.Number("frame_offset_max_m", frame_offset_max_m, 0.0, kMaxFrameOffset, unit::kMetres,
           "largest per-frame floor offset estimated and removed; 0 = off");
  v.Flag("extrapolate_reference", extrapolate_reference,
         "rarely reliable pixels compare with the floor their neighbours imply");
  v.Number("amplitude_correction_below", amplitude_correction_below, 0.0, 1.0, unit::kNone,
           "correct pixels darker than this share of their floor's amplitude; 0 = off");
  v.Number("amplitude_correction_above", amplitude_correction_above, 0.0, kMaxAmplitudeAbove,
           unit::kNone, "correct pixels brighter than this factor; 0 = off, else >= 1");
  v.Rule(amplitude_correction_above == 0.0 || amplitude_correction_above >= 1.0,
         "amplitude_correction_above", "must be 0 (off) or at least 1");
}

std::string FloorOptions::Validate() const { return ValidateOptions(*this, "floor"); }

float FrameFloorOffset(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                       const cv::Mat_<float>& floor_range_m, const FloorOptions& floor,
                       const UncertaintyOptions& uncertainty, const cv::Mat_<uint8_t>& exclude) {
  CV_Assert(dl_m.size() == distance_m.size() && floor_range_m.size() == distance_m.size() &&
            (exclude.empty() || exclude.size() == distance_m.size()));
  if (!(floor.frame_offset_max_m > 0.0)) return 0.0f;
  // 0.5 mm bins over +/- 0.25 m: wider than any window the options allow at these ranges;
  // a difference beyond is not counted.
  constexpr float kBin = FloorOptions::kFrameOffsetStep;
  constexpr int kHalfBins = 500;
  std::array<int, 2 * kHalfBins + 1> histogram{};
  const float t = static_cast<float>(floor.threshold);
  const float max_offset = static_cast<float>(floor.frame_offset_max_m);
  const float dl_threshold_m = static_cast<float>(uncertainty.threshold_m);
  int n = 0;
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    const float* d_t = floor_range_m[v];
    const uint8_t* excluded = exclude.empty() ? nullptr : exclude[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      if (excluded != nullptr && excluded[u] != 0) continue;
      const float diff = d[u] - d_t[u];
      // NaN readings and floors fail these comparisons, and so do infinite ones.
      if (!(dl[u] <= dl_threshold_m) || !(d_t[u] < kInfinity) ||
          !(std::abs(diff) <= t * d_t[u] + max_offset)) {
        continue;
      }
      const int bin = RoundHalfAway(diff / kBin);  // |diff| is within the window: fits
      if (bin < -kHalfBins || bin > kHalfBins) continue;
      ++histogram[bin + kHalfBins];
      ++n;
    }
  }
  const int pixels = distance_m.rows * distance_m.cols;
  if (n == 0 || n < FloorOptions::kFrameOffsetMinShare * pixels) return 0.0f;
  int below = 0;
  for (int i = 0; i < static_cast<int>(histogram.size()); ++i) {
    below += histogram[i];
    if (2 * below >= n) return std::clamp((i - kHalfBins) * kBin, -max_offset, max_offset);
  }
  return 0.0f;
}

std::array<int, kPixelClassCount> ClassifyFloorSimple(
    const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
    const cv::Mat_<float>& floor_range_m, const FloorOptions& floor,
    const UncertaintyOptions& uncertainty, cv::Mat_<uint8_t>* classes, const FloorNoise& noise,
    float* frame_offset_m) {
  const float offset = FrameFloorOffset(distance_m, dl_m, floor_range_m, floor, uncertainty);
  if (frame_offset_m != nullptr) *frame_offset_m = offset;
  return ClassifyFloorWindow(distance_m, dl_m, floor_range_m, floor, uncertainty, offset, classes,
                             noise);
}

std::array<int, kPixelClassCount> ClassifyFloorWindow(const cv::Mat_<float>& distance_m,
                                                      const cv::Mat_<float>& dl_m,
                                                      const cv::Mat_<float>& floor_range_m,
                                                      const FloorOptions& floor,
                                                      const UncertaintyOptions& uncertainty,
                                                      float offset, cv::Mat_<uint8_t>* classes,
                                                      const FloorNoise& noise) {
  CV_Assert(dl_m.size() == distance_m.size() && floor_range_m.size() == distance_m.size());
  const bool noise_aware = !noise.empty() && floor.noise_sigmas > 0.0;
  CV_Assert(!noise_aware || noise.sd_m->size() == distance_m.size());
  classes->create(distance_m.size());
  const float t = static_cast<float>(floor.threshold);
  const float lower = 1.0f - t;
  const float upper = 1.0f + t;
  const float upper_unreliable =
      static_cast<float>(1.0 + std::max(floor.threshold, floor.unreliable_negative_threshold));
  const float sigmas = static_cast<float>(floor.noise_sigmas);
  const float dl_threshold_m = static_cast<float>(uncertainty.threshold_m);

  int rows = distance_m.rows;
  int cols = distance_m.cols;
  if (distance_m.isContinuous() && dl_m.isContinuous() && floor_range_m.isContinuous() &&
      classes->isContinuous() && (!noise_aware || noise.sd_m->isContinuous())) {
    cols *= rows;
    rows = 1;
  }
  std::array<int, kPixelClassCount> count{};
  for (int v = 0; v < rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    const float* d_t = floor_range_m[v];
    uint8_t* c = (*classes)[v];
    if (noise_aware) {
      const float* sd = (*noise.sd_m)[v];
      for (int u = 0; u < cols; ++u) {
        const float half_width = noise.HalfWidth(sd[u], dl[u], dl_threshold_m, sigmas, t * d_t[u]);
        const float floor_m = d_t[u] + offset;
        c[u] = PixelTests(d[u], dl[u], d_t[u], floor_m - half_width, floor_m + half_width,
                          d_t[u] * upper_unreliable + offset, dl_threshold_m);
      }
    } else {
      for (int u = 0; u < cols; ++u) {
        c[u] = PixelTests(d[u], dl[u], d_t[u], d_t[u] * lower + offset, d_t[u] * upper + offset,
                          d_t[u] * upper_unreliable + offset, dl_threshold_m);
      }
    }
    for (int u = 0; u < cols; ++u) c[u] = ClassOfTests(c[u]);
    CountClasses(c, cols, &count);
  }
  return count;
}

}  // namespace tofguard::nodes
