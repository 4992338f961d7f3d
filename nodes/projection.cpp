#include "nodes/projection.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <opencv2/core/hal/hal.hpp>
#include <sstream>

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// atan2 in (-pi, pi], to within 1e-7 rad (float rounding; the polynomial, Abramowitz & Stegun
// 4.4.49, is good to 2e-8 on [0, 1]), against a beam spacing of 8.7e-3 rad. Unlike std::atan2
// it has no branches, so the loop calling it vectorises: the octant corrections are applied
// as selected constants (p -> offset + sign * p), never as a select between two computed
// values, which GCC would turn back into a branch. atan2(0, 0) is NaN here, not 0.
inline float FastAtan2(float y, float x) {
  const float ax = std::abs(x);
  const float ay = std::abs(y);
  const float a = std::min(ax, ay) / std::max(ax, ay);  // in [0, 1]
  const float s = a * a;
  float p = -0.0028662257f;
  p = p * s + 0.0161657367f;
  p = p * s - 0.0429096138f;
  p = p * s + 0.0752896400f;
  p = p * s - 0.1065626393f;
  p = p * s + 0.1420889944f;
  p = p * s - 0.1999355085f;
  p = p * s + 0.3333314528f;
  p = a - a * s * p;  // atan(a)
  constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0f;
  constexpr float kPi = std::numbers::pi_v<float>;
  const bool steep = ay > ax;  // atan(y / x) = pi / 2 - atan(x / y)
  p = (steep ? kHalfPi : 0.0f) + (steep ? -1.0f : 1.0f) * p;
  const bool back = x < 0.0f;  // second quadrant: pi - angle
  p = (back ? kPi : 0.0f) + (back ? -1.0f : 1.0f) * p;
  return (y < 0.0f ? -1.0f : 1.0f) * p;
}

// `a` where mask is all ones, `b` where it is zero. On the bits rather than with ?: because GCC
// moves a load used in only one arm of a ?: into a branch, which cannot be vectorised.
inline float BitSelect(uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) |
                              (std::bit_cast<uint32_t>(b) & ~mask));
}

}  // namespace

BeamGeometry BeamGeometry::FromLaser(const LaserConfig& laser) {
  BeamGeometry g;
  g.origin_x_m = laser.mount.x_m;
  g.origin_y_m = laser.mount.y_m;
  g.yaw_rad = laser.mount.yaw_rad;
  g.angle_min_rad = laser.first_angle_rad;
  g.angle_increment_rad = laser.angle_step_rad;
  g.beams = laser.beams;
  g.range_max_m = laser.max_range_m;
  return g;
}

std::string BeamGeometry::Validate() const {
  // Named after the robot file's laser keys, which are in degrees.
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  std::ostringstream s;
  if (beams < 1) {
    s << "laser.beams must be at least 1, got " << beams;
  } else if (!(angle_increment_rad > 0.0 && angle_increment_rad * beams <= kTwoPi + 1e-9)) {
    s << "laser.angle_step_deg must be positive and beams x angle_step_deg at most 360, got "
      << beams << " x " << angle_increment_rad * kDegPerRad;
  } else if (!std::isfinite(angle_min_rad)) {
    s << "laser.first_angle_deg must be finite, got " << angle_min_rad * kDegPerRad;
  } else if (!(range_max_m > 0.0 && range_max_m < kInfinity)) {
    s << "laser.max_range_m must be positive and finite, got " << range_max_m;
  }
  return s.str();
}

int BeamGeometry::BeamIndex(double angle_rad) const {
  // Beam i covers [angle_min + (i - 1/2) inc, angle_min + (i + 1/2) inc). The angle is first
  // wrapped into the turn that starts at the lower edge of beam 0, so that a full-circle scan
  // (or one given as [0, 2 pi)) bins atan2's (-pi, pi] correctly.
  if (beams < 1 || !(angle_increment_rad > 0.0)) return -1;
  const double lower_edge = angle_min_rad - 0.5 * angle_increment_rad;
  double offset = angle_rad - lower_edge;
  offset -= kTwoPi * std::floor(offset / kTwoPi);
  if (!(offset <= beams * angle_increment_rad)) return -1;  // also NaN
  // The upper edge of the last beam is inside the scan, hence the clamp.
  return std::min(static_cast<int>(offset / angle_increment_rad), beams - 1);
}

std::string ProjectionOptions::Validate() const {
  if (!(max_height_m >= kMinMaxHeight && max_height_m <= kMaxMaxHeight)) {
    std::ostringstream s;
    s << "projection.max_height_m must be in [" << kMinMaxHeight << ", " << kMaxMaxHeight
      << "], got " << max_height_m;
    return s.str();
  }
  return "";
}

void ProjectToBeams(const cv::Mat_<float>& distance_m, const cv::Mat_<uint8_t>& classes,
                    const PixelGeometry& geometry, const BeamGeometry& beams,
                    const ProjectionOptions& options, std::vector<float>* beam_range_m) {
  CV_Assert(classes.size() == distance_m.size() && geometry.ray.size() == distance_m.size() &&
            geometry.floor_range_m.size() == distance_m.size());
  beam_range_m->assign(std::max(beams.beams, 0), kInfinity);
  if (beams.beams < 1 || !(beams.angle_increment_rad > 0.0)) return;
  float* nearest = beam_range_m->data();

  // Eqs. 4.6-4.13 collapsed: the mount rotation is already in the base-frame rays, so a point is
  // origin + ray * d; it then goes into the laser frame by subtracting the laser's origin and
  // rotating by -yaw. z only decides whether the point is kept (eq. 4.13 drops it).
  const float cos_yaw = static_cast<float>(std::cos(beams.yaw_rad));
  const float sin_yaw = static_cast<float>(std::sin(beams.yaw_rad));
  const float ox = static_cast<float>(geometry.origin_m.x() - beams.origin_x_m);
  const float oy = static_cast<float>(geometry.origin_m.y() - beams.origin_y_m);
  const float oz = static_cast<float>(geometry.origin_m.z());
  const float max_height_m = static_cast<float>(options.max_height_m);
  const float range_max_sq = static_cast<float>(beams.range_max_m * beams.range_max_m);
  // Beam positions as in BeamIndex, in float: the lower edge of beam 0, taken into [-pi, pi) so
  // that atan2's angle minus it is within one turn of [0, 2 pi).
  const double lower_edge = beams.angle_min_rad - 0.5 * beams.angle_increment_rad;
  const float lower_edge_rad = static_cast<float>(
      lower_edge - kTwoPi * std::floor((lower_edge + std::numbers::pi) / kTwoPi));
  const float per_rad = static_cast<float>(1.0 / beams.angle_increment_rad);
  const int beam_count = beams.beams;
  const float beams_f = static_cast<float>(beam_count);
  constexpr float kTwoPiF = 2.0f * std::numbers::pi_v<float>;
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);

  // The footprint: half_width = 0.5 * pitch * d / r rad, in beams footprint_scale * d / r. It is
  // capped at half the scan (a point almost at the laser origin would cover everything), which
  // keeps the beam indices within one turn of the scan: the wrap of a full-circle scan below
  // needs to add or subtract one turn at most.
  const float footprint_scale = 0.5f * geometry.pixel_pitch_rad * per_rad;
  const float max_half_width = 0.5f * beams_f;
  // A scan that closes the circle wraps its footprints round from the last beam to the first;
  // any other is cut at its ends.
  const bool full_turn = beams.angle_increment_rad * beam_count >= kTwoPi - 1e-6;
  const int first_allowed = full_turn ? -beam_count : 0;
  const int last_allowed = full_turn ? 2 * beam_count - 1 : beam_count - 1;
  // Floats are taken to beam indices by truncation, which is floor only for non-negative
  // values: footprint edges, within [-beams / 2 - 1/2, 3 beams / 2 + 1/2] for a kept point, are
  // shifted up by `beams` first and clamped to [0, 3 beams] (which also makes NaN and inf of
  // points not kept finite), and shifted back after.
  const int shift = beam_count;
  const float shift_f = beams_f;
  const float top_f = 3.0f * beams_f;

  // Each row in chunks, four passes per chunk, so that the arithmetic vectorises whatever the
  // scene: (1) the pixels to project are packed into small stack buffers, one array per
  // coordinate (the rays are interleaved x, y, z, which SSE2 cannot load four at a time);
  // (2) a branch-free pass computes their laser-frame polar coordinates, then OpenCV's SIMD
  // square root the ranges (std::sqrt stays scalar under -fmath-errno), and a third branch-free
  // pass the first and last beam of each footprint; (4) a scalar pass keeps the nearest per
  // beam. Passes 1-3 are branch-free, so their cost does not depend on how the classes are
  // scattered over the image; pass 4 visits 1-3 beams per point at the O3's resolution.
  constexpr int kChunk = 256;
  float d_m[kChunk], ray_x[kChunk], ray_y[kChunk], ray_z[kChunk];
  float range_sq[kChunk], range[kChunk];
  float position[kChunk];  // in beams from the lower edge of beam 0
  uint32_t keep[kChunk];   // 4 bytes like the floats, so that pass 2 vectorises 4 wide
  // The first and last beam of each footprint, unwrapped.
  int32_t first[kChunk], last[kChunk];
  for (int v = 0; v < distance_m.rows; ++v) {
    const uint8_t* c_row = classes[v];
    const float* d_row = distance_m[v];
    const float* floor_row = geometry.floor_range_m[v];
    const float* ray_row = geometry.ray[v][0].val;  // x, y, z interleaved
    for (int u0 = 0; u0 < distance_m.cols; u0 += kChunk) {
      const int u_end = std::min(u0 + kChunk, distance_m.cols);
      int n = 0;
      for (int u = u0; u < u_end; ++u) {
        // kObstacle at d_M, kNegative at d_T: the virtual obstacle at the edge of the drop
        // (Fig. 4.18). Written every time, kept by advancing n.
        const bool negative = c_row[u] == kNegative;
        d_m[n] = BitSelect(-static_cast<uint32_t>(negative), floor_row[u], d_row[u]);
        ray_x[n] = ray_row[3 * u];
        ray_y[n] = ray_row[3 * u + 1];
        ray_z[n] = ray_row[3 * u + 2];
        n += (c_row[u] == kObstacle) | negative;
      }
      if (n == 0) continue;
      for (int j = 0; j < n; ++j) {
        const float d = d_m[j];
        const float z = oz + ray_z[j] * d;
        const float bx = ox + ray_x[j] * d;
        const float by = oy + ray_y[j] * d;
        const float x = cos_yaw * bx + sin_yaw * by;
        const float y = cos_yaw * by - sin_yaw * bx;
        range_sq[j] = x * x + y * y;  // eq. 4.14
        float offset = FastAtan2(y, x) - lower_edge_rad;
        offset += offset < 0.0f ? kTwoPiF : 0.0f;
        position[j] = offset * per_rad;
        // Every test fails for NaN, so NaN or infinite d from an inconsistent classifier (or a
        // point straight above the laser) never becomes an obstacle at a made-up place.
        keep[j] = (z <= max_height_m) & (range_sq[j] <= range_max_sq) & (position[j] <= beams_f);
      }
      cv::hal::sqrt32f(range_sq, range, n);
      for (int j = 0; j < n; ++j) {
        // Beam i's centre is at position i + 1/2, so the footprint covers the beams i with
        // pos - hw - 1/2 <= i <= pos + hw - 1/2, and always the nearest, floor(pos). The lower
        // bound is taken as floor(pos - hw + 1/2), which differs from the ceiling only when a beam
        // centre is exactly on the edge (written as a ceiling, the loop does not vectorise).
        // Written so that NaN (points not kept) lands on a bound: std::min(c, NaN) is c, and every
        // float is finite and non-negative before it is truncated to an int.
        const float pos = position[j];
        const float half_width = std::min(max_half_width, footprint_scale * d_m[j] / range[j]);
        const float low = std::max(0.0f, std::min(top_f, pos - half_width + 0.5f + shift_f));
        const float high = std::max(0.0f, std::min(top_f, pos + half_width - 0.5f + shift_f));
        const int nearest_beam =
            std::min(static_cast<int>(std::max(0.0f, std::min(beams_f, pos))), beam_count - 1);
        first[j] = std::max(first_allowed, std::min(nearest_beam, static_cast<int>(low) - shift));
        last[j] = std::min(last_allowed, std::max(nearest_beam, static_cast<int>(high) - shift));
      }
      for (int j = 0; j < n; ++j) {
        if (!keep[j]) continue;
        const float r = range[j];
        for (int i = first[j]; i <= last[j]; ++i) {
          // Only a full-circle scan has indices outside [0, beams).
          const int beam = i < 0 ? i + beam_count : (i >= beam_count ? i - beam_count : i);
          nearest[beam] = std::min(nearest[beam], r);
        }
      }
    }
  }
}

}  // namespace tofguard::nodes
