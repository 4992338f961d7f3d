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
inline uint8_t PixelTests(float d_m, float dl_m, float d_t, float lower, float upper,
                          float upper_unreliable, float dl_threshold_m) {
  // d_T = +inf would make the window [+inf, +inf]; such a ray sees something above the floor.
  const bool floor = (d_t < kInfinity) & (d_m >= d_t * lower);
  const bool unreliable = !(dl_m <= dl_threshold_m);
  // d_T = +inf makes d_T (1 + t) = +inf, so a ray that never meets the floor is never negative.
  const bool negative =
      ((d_m > d_t * upper) & !unreliable) | ((d_m > d_t * upper_unreliable) & unreliable);
  const bool no_return = std::isnan(d_m);
  return (floor * kTestFloor) | (unreliable * kTestUnreliable) | (negative * kTestNegative) |
         (no_return * kTestNoReturn);
}

}  // namespace

std::string FloorOptions::Validate() const {
  if (!(threshold >= kMinThreshold && threshold <= kMaxThreshold)) {
    std::ostringstream s;
    s << "floor.threshold must be in [" << kMinThreshold << ", " << kMaxThreshold << "], got "
      << threshold;
    return s.str();
  }
  if (!(unreliable_negative_threshold >= kMinThreshold &&
        unreliable_negative_threshold <= kMaxThreshold)) {
    std::ostringstream s;
    s << "floor.unreliable_negative_threshold must be in [" << kMinThreshold << ", "
      << kMaxThreshold << "], got " << unreliable_negative_threshold;
    return s.str();
  }
  return "";
}

std::array<int, kPixelClassCount> ClassifyFloorSimple(const cv::Mat_<float>& distance_m,
                                                      const cv::Mat_<float>& dl_m,
                                                      const cv::Mat_<float>& floor_range_m,
                                                      const FloorOptions& floor,
                                                      const UncertaintyOptions& uncertainty,
                                                      cv::Mat_<uint8_t>* classes) {
  CV_Assert(dl_m.size() == distance_m.size() && floor_range_m.size() == distance_m.size());
  classes->create(distance_m.size());
  const float lower = static_cast<float>(1.0 - floor.threshold);
  const float upper = static_cast<float>(1.0 + floor.threshold);
  const float upper_unreliable =
      static_cast<float>(1.0 + std::max(floor.threshold, floor.unreliable_negative_threshold));
  const float dl_threshold_m = static_cast<float>(uncertainty.threshold_m);

  int rows = distance_m.rows;
  int cols = distance_m.cols;
  if (distance_m.isContinuous() && dl_m.isContinuous() && floor_range_m.isContinuous() &&
      classes->isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  std::array<int, kPixelClassCount> count{};
  for (int v = 0; v < rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    const float* d_t = floor_range_m[v];
    uint8_t* c = (*classes)[v];
    for (int u = 0; u < cols; ++u) {
      c[u] = PixelTests(d[u], dl[u], d_t[u], lower, upper, upper_unreliable, dl_threshold_m);
    }
    for (int u = 0; u < cols; ++u) c[u] = ClassOfTests(c[u]);
    CountClasses(c, cols, &count);
  }
  return count;
}

}  // namespace tofguard::nodes
