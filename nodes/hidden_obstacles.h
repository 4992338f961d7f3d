// Obstacles the floor window cannot see (SPEC §7: transparent, semi-transparent and specular
// surfaces return little or misleading light). A see-through wall passes the floor's range
// with a share of its light (tau^4 for the floor behind a cup's two walls), a mirroring side
// shows the floor at the floor's range with R^2 of its light plus the LED's direct path, and a
// mirroring lid sends the light away, leaving a dim, unreliable pixel. Each keeps a trace the
// floor model can test: a reading at the floor's range with an amplitude the floor never had
// there, or an unreliable pixel where the floor was reliably seen whose neighbourhood reads,
// on average, well short of the floor. Pure, thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/options.h"

namespace tofguard::nodes {

struct HiddenObstacleOptions {
  // Amplitude test (0 = off): a floor pixel darker than this share of its floor's calibrated
  // amplitude, connected through such pixels to an obstacle pixel, is the see-through part of
  // that obstacle (its walls pass tau^4 of the floor's light), and becomes an obstacle where its
  // ray meets the floor: the obstacle's foot, for the lowest of them. Only darker: multipath
  // and scattered light, and the mirror image of the LED in a glossy wall, only add light to
  // the floor (a mirroring side, brighter than the floor, looks like the floor in front of a
  // glossy wall). A mat of another covering has no obstacle pixel to grow from.
  double amplitude_below = 0.0;
  // Unreliable test (0 = off): an unreliable pixel with a reading, where the calibration saw
  // the floor reliably, becomes an obstacle when the reliable-floor unreliable pixels of its
  // 5 x 5 window (at least kMinUnreliablePixels) read, on average and corrected to the
  // floor's amplitude, more than this share of the floor range short: a surface that high above
  // the floor (the share times the camera height). One such reading is noise; their mean is not.
  double unreliable_short = 0.0;

  static constexpr double kMaxAmplitudeBelow = 0.99;
  static constexpr double kMaxUnreliableShort = 0.5;
  static constexpr int kWindowRadius = 2;
  static constexpr int kMinUnreliablePixels = 9;
  // An obstacle pixel the amplitude test grows from has at least this many obstacle pixels
  // among its 8 neighbours inside the image: an object is a blob, while a lone pixel or a thin
  // line of them is a mixed pixel at the edge of a mat or the image's border.
  static constexpr int kSeedNeighbours = 4;
  // The feet grown from a blob stay within the bearings of its pixels' rays, widened by this
  // many pixel pitches (its edge pixels, mixed with the floor beside it, are not obstacles): a
  // see-through wall stands under the top it holds, while a mat of another covering spreads
  // beside the mixed pixels at its edge.
  static constexpr float kBearingMarginPixels = 2.0f;

  bool enabled() const { return amplitude_below > 0.0 || unreliable_short > 0.0; }
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// What the tests compare with: one camera's floor model and geometry, images of the frame's
// size. reference_m is the calibrated floor range the window used, frame_offset_m its frame
// offset; geometric_m the range at which each ray meets the floor plane (+inf if never);
// floor_amplitude the calibrated amplitude (NaN = unknown); reliable_floor non-NaN where the
// calibration saw the floor reliably (the model's reliable_sd_m); slope_m the amplitude slope
// (0 = none: no amplitude correction).
struct HiddenObstacleFloor {
  const cv::Mat_<float>* reference_m = nullptr;
  float frame_offset_m = 0.0f;
  const cv::Mat_<float>* geometric_m = nullptr;
  const cv::Mat_<float>* floor_amplitude = nullptr;
  const cv::Mat_<float>* reliable_floor = nullptr;
  float slope_m = 0.0f;
  // Each pixel's ray bearing in the base frame and the angular size of a pixel
  // (PixelGeometry::azimuth_rad, pixel_pitch_rad).
  const cv::Mat_<float>* azimuth_rad = nullptr;
  float pixel_pitch_rad = 0.0f;
};

// Reused buffers of MarkHiddenObstacles.
struct HiddenObstacleScratch {
  cv::Mat_<float> deviation;  // per pixel, the unreliable test's e (NaN where not a candidate)
  std::vector<int> stack, front;
  cv::Mat_<uint8_t> seen;
};

// Marks the hidden obstacles of one classified frame, in this order:
//   1. unreliable test (options.unreliable_short > 0): each kUnreliable pixel with a finite raw
//      reading and a reliable floor, whose window mean relative deviation e (over the same kind
//      of pixels, each (d - slope * ln(A_floor / A)) / (d_T + offset) - 1, the log clamped to
//      +-3) is below -unreliable_short, becomes kObstacle at d_T,geometric + e * (d_T + offset):
//      the mean reading with the calibrated floor error taken out;
//   2. amplitude test (options.amplitude_below > 0): each kFloor pixel with a positive
//      amplitude below amplitude_below times its finite calibrated amplitude, and a finite
//      geometric range, 8-connected through such pixels to a blob of 8-connected kObstacle
//      pixels (after step 1) of which one has at least kSeedNeighbours kObstacle neighbours,
//      and whose ray's bearing (atan2 of its y and x) is within the blob's bearings widened by
//      kBearingMarginPixels pixel pitches, becomes kObstacle at d_T,geometric.
// *classes is changed in place, and *projected_m (the ranges the projection uses, sized like
// the classes) is written at the marked pixels only. raw_m is the frame's unsmoothed distance
// (an unreliable pixel is not smoothed). Every image must have the classes' size
// (CV_Assert). Returns the number of pixels marked.
int MarkHiddenObstacles(const cv::Mat_<float>& raw_m, const cv::Mat_<float>& amplitude,
                        const HiddenObstacleFloor& floor, const HiddenObstacleOptions& options,
                        HiddenObstacleScratch* scratch, cv::Mat_<uint8_t>* classes,
                        cv::Mat_<float>* projected_m);

}  // namespace tofguard::nodes
