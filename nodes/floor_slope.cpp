#include "nodes/floor_slope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "nodes/plane_fit.h"

namespace tofguard::nodes {

namespace {

// Reads the base-frame points of one image on the calibration-corrected range.
class PointReader {
 public:
  PointReader(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
              const PixelGeometry& geometry, const cv::Mat_<float>& calibrated_range_m,
              double dl_threshold_m, float frame_offset_m)
      : distance_m_(distance_m),
        dl_m_(dl_m),
        geometry_(geometry),
        calibrated_(calibrated_range_m),
        dl_threshold_m_(static_cast<float>(dl_threshold_m)),
        frame_offset_m_(frame_offset_m),
        origin_(static_cast<float>(geometry.origin_m.x()),
                static_cast<float>(geometry.origin_m.y()),
                static_cast<float>(geometry.origin_m.z())) {}

  // The point of pixel (v, u) into *p; false for a pixel outside the image or not valid.
  bool Point(int v, int u, cv::Vec3f* p) const {
    if (v < 0 || u < 0 || v >= distance_m_.rows || u >= distance_m_.cols) return false;
    float d = distance_m_(v, u);
    if (!std::isfinite(d) || !(dl_m_(v, u) <= dl_threshold_m_)) return false;
    d -= frame_offset_m_;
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
  float frame_offset_m_;
  cv::Vec3f origin_;
};

// The plane's height z over (x, y), and a point's signed distance above it (c > 0, unit normal).
float PlaneHeight(const plane_fit::Plane& plane, float x, float y) {
  return -(plane.a * x + plane.b * y + plane.d) / plane.c;
}
float PlaneResidual(const plane_fit::Plane& plane, const cv::Vec3f& p) {
  return plane.a * p[0] + plane.b * p[1] + plane.c * p[2] + plane.d;
}

}  // namespace

void SlopeFloorOptions::Describe(OptionVisitor& v) {
  v.Number("max_incline_deg", max_incline_deg, 0.0, kMaxInclineDeg, unit::kDegrees,
           "steepest incline the robot drives");
  v.Number("height_tolerance_m", height_tolerance_m, 0.0, 0.5, unit::kMetres,
           "how far a candidate may lie above the steepest incline");
  v.Number("inlier_distance_m", inlier_distance_m, 0.001, 0.2, unit::kMetres,
           "band around a plane hypothesis whose points support it");
  v.Number("min_support", min_support, 0.001, 1.0, unit::kNone,
           "share of the image an accepted plane needs as inliers");
  v.Number("support_to_carry", support_to_carry, 0.001, 1.0, unit::kNone,
           "below this support a plane must be bare (max_above_share)");
  v.Number("max_above_share", max_above_share, 0.0, kMaxAboveShare, unit::kNone,
           "obstacle pixels above a small plane, per inlier, it may carry");
  v.Number("min_width_m", min_width_m, 0.0, kMaxWidth, unit::kMetres,
           "width an accepted plane spans across its incline; 0 = any");
  v.Number("plane_threshold", plane_threshold, 0.0, 0.5, unit::kNone,
           "relative window around an accepted plane; 0 = floor.threshold");
  v.Int("iterations", iterations, 1, kMaxIterations, "", "plane hypotheses per frame");
  v.Int("max_points", max_points, 3, RansacFloorOptions::kMaxPoints, "",
        "candidates scored; beyond, sampled on a grid");
}

std::string SlopeFloorOptions::Validate() const { return ValidateOptions(*this, "floor.slope"); }

InclineFit AcceptDrivableInclines(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                                  const PixelGeometry& geometry,
                                  const cv::Mat_<float>& calibrated_range_m,
                                  const SlopeFloorOptions& options, const FloorOptions& floor,
                                  const FloorNoise& noise, double dl_threshold_m, uint64_t stream,
                                  RansacScratch* scratch, cv::Mat_<uint8_t>* classes,
                                  std::array<int, kPixelClassCount>* count, float frame_offset_m) {
  CV_Assert(dl_m.size() == distance_m.size() && classes->size() == distance_m.size() &&
            geometry.ray.size() == distance_m.size() &&
            geometry.floor_range_m.size() == distance_m.size() &&
            (calibrated_range_m.empty() || calibrated_range_m.size() == distance_m.size()) &&
            (noise.empty() || noise.sd_m->size() == distance_m.size()));
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
  InclineFit fit;
  const int width = distance_m.cols;
  const int height = distance_m.rows;
  const double incline_rad = options.max_incline_deg * std::numbers::pi / 180.0;
  const float tan_incline = static_cast<float>(std::tan(incline_rad));
  const float cos_incline = static_cast<float>(std::cos(incline_rad));
  const float tolerance_m = static_cast<float>(options.height_tolerance_m);
  const PointReader reader(distance_m, dl_m, geometry, calibrated_range_m, dl_threshold_m,
                           frame_offset_m);
  const cv::Vec3f origin = reader.origin();
  // An incline can only start beyond the flat floor the robot stands on.
  const float near_m = geometry.nearest_floor_m;

  // 1. The candidates of the sampling grid, and their count on the whole image.
  const int k = plane_fit::GridStep(width, height, options.max_points);
  const int grid_pixels = ((width + k - 1) / k) * ((height + k - 1) / k);
  scratch->Reserve(static_cast<size_t>(grid_pixels));
  float* x = scratch->x.data();
  float* y = scratch->y.data();
  float* z = scratch->z.data();
  int n = 0;
  cv::Mat_<cv::Vec3f>& points = scratch->points;
  points.create(distance_m.size());
  for (int v = 0; v < height; ++v) {
    const uint8_t* c = (*classes)[v];
    cv::Vec3f* point = points[v];
    for (int u = 0; u < width; ++u) {
      if (c[u] != kObstacle) continue;
      cv::Vec3f& p = point[u];
      if (!reader.Point(v, u, &p)) {
        p[0] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const float dx = p[0] - origin[0];
      const float dy = p[1] - origin[1];
      const float s = std::sqrt(dx * dx + dy * dy);
      if (!(p[2] <= tan_incline * std::max(0.0f, s - near_m) + tolerance_m)) continue;
      ++fit.candidates;
      if (v % k != (k - 1) / 2 || u % k != (k - 1) / 2) continue;
      x[n] = p[0];
      y[n] = p[1];
      z[n] = p[2];
      ++n;
    }
  }
  const int min_inliers =
      std::max(3, static_cast<int>(std::ceil(options.min_support * grid_pixels)));
  const int carry_inliers = static_cast<int>(std::ceil(options.support_to_carry * grid_pixels));
  if (n < min_inliers) return fit;

  // 2. RANSAC (MSAC scores: among the planes a short strip of ramp fits within the band, the
  // one that fits it best) among the planes no steeper than the incline.
  const float t = static_cast<float>(options.inlier_distance_m);
  const float t2 = t * t;
  const uint64_t key = plane_fit::SplitMix64(plane_fit::SplitMix64(0x51094E, 0), stream);
  uint64_t counter = 0;
  plane_fit::Plane best{0.0f, 0.0f, 1.0f, 0.0f};
  float best_score = -1.0f;  // below any real score
  for (int it = 0; it < options.iterations; ++it) {
    int i[3];
    for (int& index : i) index = plane_fit::UniformIndex(plane_fit::SplitMix64(key, counter++), n);
    if (i[0] == i[1] || i[0] == i[2] || i[1] == i[2]) continue;
    plane_fit::Plane h;
    if (!plane_fit::PlaneThrough({x[i[0]], y[i[0]], z[i[0]]}, {x[i[1]], y[i[1]], z[i[1]]},
                                 {x[i[2]], y[i[2]], z[i[2]]}, &h) ||
        !(h.c >= cos_incline)) {
      continue;
    }
    const float score = plane_fit::MsacScore(h, x, y, z, n, t2);
    if (score > best_score) {
      best = h;
      best_score = score;
    }
  }
  if (!(best_score >= 0.0f)) return fit;
  // The least-squares refit is kept when it is still a drivable incline and scores no worse
  // (on a short strip of ramp seen past an object on it, the object's foot can tip it over).
  plane_fit::Plane refit = best;
  if (plane_fit::RefitPlane(x, y, z, n, t2, scratch->weight.data(), &refit) &&
      refit.c >= cos_incline && plane_fit::MsacScore(refit, x, y, z, n, t2) >= best_score) {
    best = refit;
  }
  fit.plane = best;
  fit.inliers = plane_fit::CountInliers(best, x, y, z, n, t2);
  fit.tilt_deg =
      static_cast<float>(std::acos(std::clamp(best.c, -1.0f, 1.0f)) * 180.0 / std::numbers::pi);

  // 3. Accepted only as an incline that rises from the floor at the near edge of the view.
  const auto plane_z = [&](float px, float py) { return PlaneHeight(best, px, py); };
  if (!(best.c >= cos_incline) || fit.inliers < min_inliers) return fit;
  const auto residual = [&](const cv::Vec3f& p) { return PlaneResidual(best, p); };
  // The inliers on the whole image: their centroid, their bounding box in the image and their
  // extent across the incline (horizontally at right angles to its gradient, the normal's
  // (a, b); y for a level plane); and the obstacles standing above the plane.
  const float gradient = std::hypot(best.a, best.b);
  const float across_x = gradient > 1e-6f ? -best.b / gradient : 0.0f;
  const float across_y = gradient > 1e-6f ? best.a / gradient : 1.0f;
  float cx = 0.0f, cy = 0.0f, w = 0.0f;
  int above = 0;
  float s0 = std::numeric_limits<float>::infinity(), s1 = -s0;
  int u0 = width, u1 = -1, v0 = height, v1 = -1;
  // The obstacle pixels' points as the candidates' pass left them (the classes are unchanged).
  const auto point_of = [&](const uint8_t* c, int v, int u, cv::Vec3f* p) {
    if (c[u] != kObstacle) return false;
    *p = points(v, u);
    return !std::isnan((*p)[0]);
  };
  for (int v = 0; v < height; ++v) {
    const uint8_t* c = (*classes)[v];
    for (int u = 0; u < width; ++u) {
      cv::Vec3f p;
      if (!point_of(c, v, u, &p)) continue;
      const float r = residual(p);
      if (r > t) {
        ++above;
        continue;
      }
      if (!(std::abs(r) <= t)) continue;
      cx += p[0];
      cy += p[1];
      w += 1.0f;
      const float s = across_x * p[0] + across_y * p[1];
      s0 = std::min(s0, s);
      s1 = std::max(s1, s);
      u0 = std::min(u0, u);
      u1 = std::max(u1, u);
      v0 = std::min(v0, v);
      v1 = std::max(v1, v);
    }
  }
  if (!(w > 0.0f)) return fit;
  fit.width_m = s1 - s0;
  if (!(fit.width_m >= options.min_width_m)) return fit;
  fit.above = above;
  if (fit.inliers < carry_inliers &&
      !(static_cast<float>(above) <= static_cast<float>(options.max_above_share) * w)) {
    return fit;
  }
  cx /= w;
  cy /= w;
  const float ox = cx - origin[0], oy = cy - origin[1];
  const float reach = std::sqrt(ox * ox + oy * oy);
  if (!(reach > near_m)) return fit;
  const float near_z =
      plane_z(origin[0] + ox * (near_m / reach), origin[1] + oy * (near_m / reach));
  if (!(near_z <= tolerance_m) || !(plane_z(cx, cy) > near_z)) return fit;
  // A surface is not there where the camera sees the floor beneath it: among the inliers'
  // image region, the pixels the window calls floor that lie more than inlier_distance_m below
  // the plane where it stands above the floor (the floor between and around a few low objects
  // whose tops and feet happen to fit a plane) must not be more than a tenth of its inliers.
  int contradictions = 0;
  for (int v = v0; v <= v1; ++v) {
    const uint8_t* c = (*classes)[v];
    for (int u = u0; u <= u1; ++u) {
      cv::Vec3f p;
      if (c[u] != kFloor || !reader.Point(v, u, &p)) continue;
      contradictions += plane_z(p[0], p[1]) > t && residual(p) < -t;
    }
  }
  fit.contradictions = contradictions;
  if (!(contradictions * 10 <= w)) return fit;
  fit.accepted = true;

  // 4. The plane as the window's reference for every obstacle pixel.
  const float threshold =
      static_cast<float>(options.plane_threshold > 0.0 ? options.plane_threshold : floor.threshold);
  const float sigmas = noise.empty() ? 0.0f : static_cast<float>(floor.noise_sigmas);
  const float dl_max = static_cast<float>(dl_threshold_m);
  const float plane_at_origin =
      best.a * origin[0] + best.b * origin[1] + best.c * origin[2] + best.d;
  for (int v = 0; v < height; ++v) {
    uint8_t* c = (*classes)[v];
    const cv::Vec3f* ray = geometry.ray[v];
    for (int u = 0; u < width; ++u) {
      cv::Vec3f p;
      if (!point_of(c, v, u, &p)) continue;
      const float descent = best.a * ray[u][0] + best.b * ray[u][1] + best.c * ray[u][2];
      if (!(descent < 0.0f)) continue;  // the ray never meets the plane
      const float d_p = -plane_at_origin / descent;
      const float d = cv::norm(p - origin);
      const float half_width = sigmas > 0.0f ? noise.HalfWidth((*noise.sd_m)(v, u), dl_m(v, u),
                                                               dl_max, sigmas, threshold * d_p)
                                             : threshold * d_p;
      if (!(std::abs(d - d_p) <= half_width)) continue;
      c[u] = kFloor;
      ++fit.moved;
    }
  }
  (*count)[kObstacle] -= fit.moved;
  (*count)[kFloor] += fit.moved;
  return fit;
}

void MarkInclinePixels(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                       const PixelGeometry& geometry, const cv::Mat_<float>& calibrated_range_m,
                       const SlopeFloorOptions& options, double dl_threshold_m,
                       const plane_fit::Plane& plane, float frame_offset_m,
                       cv::Mat_<uint8_t>* mask) {
  CV_Assert(dl_m.size() == distance_m.size() && geometry.ray.size() == distance_m.size() &&
            geometry.floor_range_m.size() == distance_m.size() &&
            (calibrated_range_m.empty() || calibrated_range_m.size() == distance_m.size()) &&
            plane.c > 0.0f);
  mask->create(distance_m.size());
  const PointReader reader(distance_m, dl_m, geometry, calibrated_range_m, dl_threshold_m,
                           frame_offset_m);
  const float t = static_cast<float>(options.inlier_distance_m);
  for (int v = 0; v < distance_m.rows; ++v) {
    uint8_t* m = (*mask)[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      cv::Vec3f p;
      const bool on_plane = reader.Point(v, u, &p) && std::abs(PlaneResidual(plane, p)) <= t &&
                            PlaneHeight(plane, p[0], p[1]) > 0.0f;
      m[u] = on_plane ? 1 : 0;
    }
  }
}

}  // namespace tofguard::nodes
