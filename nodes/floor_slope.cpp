#include "nodes/floor_slope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace tofguard::nodes {

namespace {

// Reads the base-frame points of one image on the calibration-corrected range.
class PointReader {
 public:
  PointReader(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
              const PixelGeometry& geometry, const cv::Mat_<float>& calibrated_range_m,
              double dl_threshold_m)
      : distance_m_(distance_m),
        dl_m_(dl_m),
        geometry_(geometry),
        calibrated_(calibrated_range_m),
        dl_threshold_m_(static_cast<float>(dl_threshold_m)),
        origin_(static_cast<float>(geometry.origin_m.x()),
                static_cast<float>(geometry.origin_m.y()),
                static_cast<float>(geometry.origin_m.z())) {}

  // The point of pixel (v, u) into *p; false for a pixel outside the image or not valid.
  bool Point(int v, int u, cv::Vec3f* p) const {
    if (v < 0 || u < 0 || v >= distance_m_.rows || u >= distance_m_.cols) return false;
    float d = distance_m_(v, u);
    if (!std::isfinite(d) || !(dl_m_(v, u) <= dl_threshold_m_)) return false;
    if (!calibrated_.empty()) {
      const float g = geometry_.floor_range_m(v, u);
      const float c = calibrated_(v, u);
      if (std::isfinite(g) && std::isfinite(c) && c > 0.0f) d *= g / c;
    }
    *p = origin_ + geometry_.ray(v, u) * d;
    return true;
  }

  const cv::Vec3f& origin() const { return origin_; }

 private:
  const cv::Mat_<float>& distance_m_;
  const cv::Mat_<float>& dl_m_;
  const PixelGeometry& geometry_;
  const cv::Mat_<float>& calibrated_;
  float dl_threshold_m_;
  cv::Vec3f origin_;
};

// The tangent of the surface along one image axis through (v, u): the least-squares slope of
// the valid points at offsets j = -k..k along (dv, du) against j, sum (j - j_mean) (P_j -
// P_mean) / sum (j - j_mean)^2. Uses whatever side is valid (one-sided at the border or next to
// a hole); false with fewer than two valid points.
bool Tangent(const PointReader& reader, int v, int u, int dv, int du, int k, cv::Vec3f* t) {
  cv::Vec3f p, sum_p(0.0f, 0.0f, 0.0f), sum_jp(0.0f, 0.0f, 0.0f);
  float n = 0.0f, sum_j = 0.0f, sum_jj = 0.0f;
  for (int j = -k; j <= k; ++j) {
    if (!reader.Point(v + j * dv, u + j * du, &p)) continue;
    const float jf = static_cast<float>(j);
    n += 1.0f;
    sum_j += jf;
    sum_jj += jf * jf;
    sum_p += p;
    sum_jp += jf * p;
  }
  if (n < 2.0f) return false;
  const float var = sum_jj - sum_j * sum_j / n;
  if (!(var > 0.0f)) return false;
  *t = (sum_jp - sum_p * (sum_j / n)) * (1.0f / var);
  return true;
}

// The horizontal distance from the camera's foot point to the nearest floor point it sees: the
// robot stands on flat floor at least that far, so an incline can only start beyond it.
float NearestFloorDistance(const PixelGeometry& g) {
  float nearest = std::numeric_limits<float>::infinity();
  for (int v = 0; v < g.height; ++v) {
    const cv::Vec3f* ray = g.ray[v];
    const float* d_t = g.floor_range_m[v];
    for (int u = 0; u < g.width; ++u) {
      const float s = d_t[u] * std::sqrt(ray[u][0] * ray[u][0] + ray[u][1] * ray[u][1]);
      nearest = std::min(nearest, s);  // +inf for a ray above the horizon
    }
  }
  return std::isfinite(nearest) ? nearest : 0.0f;
}

}  // namespace

std::string SlopeFloorOptions::Validate() const {
  std::ostringstream s;
  if (!(max_incline_deg >= 0.0 && max_incline_deg <= kMaxInclineDeg)) {
    s << "floor.slope.max_incline_deg must be in [0, " << kMaxInclineDeg << "], got "
      << max_incline_deg;
  } else if (!(max_tilt_deg >= 0.0 && max_tilt_deg <= kMaxTiltDeg)) {
    s << "floor.slope.max_tilt_deg must be in [0, " << kMaxTiltDeg << "], got " << max_tilt_deg;
  } else if (!(baseline_px >= 1 && baseline_px <= kMaxBaselinePx)) {
    s << "floor.slope.baseline_px must be in [1, " << kMaxBaselinePx << "], got " << baseline_px;
  } else if (!(height_tolerance_m >= 0.0 && height_tolerance_m <= 0.5)) {
    s << "floor.slope.height_tolerance_m must be in [0, 0.5], got " << height_tolerance_m;
  }
  return s.str();
}

void AcceptDrivableInclines(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                            const PixelGeometry& geometry,
                            const cv::Mat_<float>& calibrated_range_m,
                            const SlopeFloorOptions& options, double dl_threshold_m,
                            cv::Mat_<uint8_t>* classes, std::array<int, kPixelClassCount>* count) {
  CV_Assert(dl_m.size() == distance_m.size() && classes->size() == distance_m.size() &&
            geometry.ray.size() == distance_m.size() &&
            geometry.floor_range_m.size() == distance_m.size() &&
            (calibrated_range_m.empty() || calibrated_range_m.size() == distance_m.size()));
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
  const double incline_rad = options.max_incline_deg * std::numbers::pi / 180.0;
  const float tan_incline = static_cast<float>(std::tan(incline_rad));
  // cos^2 of the steepest drivable tilt: a normal n is drivable when n_z^2 >= cos^2 |n|^2.
  const double tilt_rad = options.max_tilt_deg * std::numbers::pi / 180.0;
  const float cos2_tilt = static_cast<float>(std::cos(tilt_rad) * std::cos(tilt_rad));
  const float tolerance_m = static_cast<float>(options.height_tolerance_m);
  const int k = options.baseline_px;
  const PointReader reader(distance_m, dl_m, geometry, calibrated_range_m, dl_threshold_m);
  const float near_m = NearestFloorDistance(geometry);
  int moved = 0;
  for (int v = 0; v < distance_m.rows; ++v) {
    uint8_t* c = (*classes)[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      if (c[u] != kObstacle) continue;
      cv::Vec3f p0, t_u, t_v;
      if (!reader.Point(v, u, &p0)) continue;
      const float dx = p0[0] - reader.origin()[0];
      const float dy = p0[1] - reader.origin()[1];
      const float s = std::sqrt(dx * dx + dy * dy);
      if (!(p0[2] <= tan_incline * std::max(0.0f, s - near_m) + tolerance_m)) continue;
      if (!Tangent(reader, v, u, 0, 1, k, &t_u) || !Tangent(reader, v, u, 1, 0, k, &t_v)) {
        continue;
      }
      const cv::Vec3f n = t_u.cross(t_v);
      const float n2 = n.dot(n);
      if (!(n2 > 0.0f) || !(n[2] * n[2] >= cos2_tilt * n2)) continue;
      c[u] = kFloor;
      ++moved;
    }
  }
  (*count)[kObstacle] -= moved;
  (*count)[kFloor] += moved;
}

}  // namespace tofguard::nodes
