// The amplitude-dependent range error (thesis 3.1.3.2 and Table 4.7: a floor calibrated on one
// covering reads wrong on another). A PMD pixel's range error depends on how much light it
// receives: a darker surface reads shorter than a brighter one at the same distance. The floor
// calibration takes out the error at the floor's own amplitude, pixel by pixel; a dark mat on
// that floor still reads short, by the error's change between the two amplitudes, and looks
// like an obstacle. Measured as one number per camera, the range change per e-fold of amplitude
// (the log of the amplitude, as the error grows with the amplitude's ratio, not its difference),
// from the same floor calibrated a second time under a darker card, it lets each reading be
// brought to what it would read at the floor's calibrated amplitude at that pixel.
#pragma once

#include <opencv2/core.hpp>

#include "nodes/floor_calibration.h"
#include "nodes/floor_simple.h"
#include "nodes/projection.h"

namespace tofguard::nodes {

struct AmplitudeSlopeEstimate {
  float slope_m = 0.0f;    // range change per e-fold of amplitude, 0 when not estimated
  int pixels = 0;          // pixels it was estimated from
  float log_ratio = 0.0f;  // their median ln(A_floor / A_card)
};

// A pixel takes part when both models have its log_amplitude and a reliable_sd_m (reliable in at
// least half of each calibration's frames) and the card changed its amplitude by at least
// kMinLogRatio (either way).
inline constexpr float kMinLogRatio = 0.2f;
// At least this share of the image's pixels must take part, or the slope is 0 (not estimated).
inline constexpr double kMinSlopeShare = 0.1;

// The slope from two calibrations of one camera on the same floor, `floor` on the bare floor and
// `card` under the card (same key): the median over the pixels of (d_card - d_floor) /
// (ln A_floor - ln A_card). The median, because the card's far pixels are dim and noisy. Both
// calibrations carry their frames' common offset (the frame jitter averaged over the frames:
// 2 mm for 15 frames of 8 mm sd), which the uniform card cannot tell from the slope: it is the
// estimate's main error (about 10 % for a card a third as bright as the floor).
AmplitudeSlopeEstimate EstimateAmplitudeSlope(const FloorModel& floor, const FloorModel& card);

// Whether `options` ask for the correction (FloorOptions::amplitude_correction_below or _above)
// and `model` can give it (a log_amplitude and a non-zero amplitude_slope_m).
bool CorrectsAmplitude(const FloorOptions& options, const FloorModel& model);

// The floor's calibrated amplitude per pixel, exp(log_amplitude) (NaN where that is NaN), what
// CorrectAmplitude compares with.
cv::Mat_<float> FloorAmplitude(const FloorModel& model);

// A reading corrected toward what it would read at the floor's calibrated amplitude A_floor
// (FloorAmplitude) at its pixel, for the part of its darkening beyond `below` (in [0, 1]; 0 =
// none) or its brightening beyond `above` (0 = none, else >= 1) of that amplitude
// (CV_Assert):
//   r = clamp(ln(A_floor / A), +-kMaxLogRatio)
//   d' = d - slope * (r - ln(1 / below))  where A < below * A_floor  (darker: moved farther)
//   d' = d - slope * (r + ln(above))      where A > above * A_floor  (brighter: moved nearer)
//   d' = d elsewhere.
// Only beyond the margins: a semi-transparent or transparent object returns less light than
// the floor behind it and reads short (the cup: 0.67-0.80 of the floor's amplitude,
// docs/evaluation.md), and that short lean is what shows it; the floor in front of bright
// walls returns more than calibrated (their multipath and scattered light) and, pulled nearer,
// would read as obstacles. Far darker than the floor is a dark mat, far brighter a white object,
// whose reading the error moved toward the floor. A pixel without a finite reading, a reliable
// dL (<= dl_threshold_m: an unreliable pixel's amplitude is mostly noise, and it keeps its raw
// reading), a positive amplitude or a calibrated amplitude keeps its reading. The clamp bounds
// the correction where the linear model is extrapolated far beyond the card's ratio. Returns
// the number of pixels it moved (0: *out is distance_m). *out is created only if its size
// differs; it must not be an input.
inline constexpr float kMaxLogRatio = 3.0f;
int CorrectAmplitude(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& amplitude,
                     const cv::Mat_<float>& dl_m, double dl_threshold_m,
                     const cv::Mat_<float>& floor_amplitude, float slope_m, double below,
                     double above, cv::Mat_<float>* out);

// Whether `options` ask for CorrectObstacleRanges (ProjectionOptions::range_correction_above)
// and `model` can give it (a log_amplitude; without an amplitude slope the correction is the
// floor's and the frame's offsets alone).
bool CorrectsObstacleRanges(const ProjectionOptions& options, const FloorModel& model);

// The range an obstacle pixel much brighter than its floor is projected at
// (ProjectionOptions::range_correction_above and _margin_m). The floor calibration measures each
// pixel's systematic error at the floor's range and amplitude (d_T,reference - d_T,geometry:
// latency, fixed pattern, wiggling and amplitude terms, most of the thesis's 6-13 % short), the
// window takes out the frame's common offset, and the card the amplitude slope; an obstacle
// pixel is projected at its reading all the same, short by that error. Where the pixel returns
// at least `above` times its floor's calibrated amplitude it sees an opaque surface facing the
// camera (a wall, a box face): a see-through or mirroring object (the cup, the bottle, the tin)
// returns what lies behind it or what it mirrors, and reads long for reasons no calibration of
// the floor holds, so it keeps its reading and its short lean. For those bright pixels, of class
// kObstacle in `classes`,
//   c = (d_T,geometry - d_T,reference) - frame_offset_m + slope * ln(A / A_floor)
//   d' = d + max(0, c - margin_m)
// (ln(A / A_floor) clamped to kMaxLogRatio): moved farther by the calibrated error beyond the
// margin, never nearer. Every other pixel, and one without a finite reading, a finite
// geometric range and reference, a positive amplitude or a calibrated amplitude, keeps d.
// `above` must be >= 1 and margin_m >= 0 (CV_Assert). Returns the number of pixels it moved
// (0: *out is distance_m). *out is created only if its size differs; it must not be an input.
int CorrectObstacleRanges(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& amplitude,
                          const cv::Mat_<uint8_t>& classes,
                          const cv::Mat_<float>& geometric_range_m,
                          const cv::Mat_<float>& reference_range_m, float frame_offset_m,
                          const cv::Mat_<float>& floor_amplitude, float slope_m, double above,
                          double margin_m, cv::Mat_<float>* out);

}  // namespace tofguard::nodes
