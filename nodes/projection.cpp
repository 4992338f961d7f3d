#include "nodes/projection.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <sstream>

#include <opencv2/core/hal/hal.hpp>

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// `a` with its sign flipped where flip is true: as a multiplication by -1, also for NaN, but one
// bit operation, and branch-free.
inline float FlipSign(bool flip, float a) {
  return std::bit_cast<float>(std::bit_cast<uint32_t>(a) ^
                              (-static_cast<uint32_t>(flip) & 0x80000000u));
}

// atan2 in (-pi, pi], to within 1e-7 rad (float rounding; the polynomial, Abramowitz & Stegun
// 4.4.49, is good to 2e-8 on [0, 1]), against a beam spacing of 8.7e-3 rad. Unlike std::atan2
// it has no branches, so the loop calling it vectorises: the octant corrections are applied
// as selected constants and sign flips (p -> offset +- p), never as a select between two
// computed values, which GCC would turn back into a branch. atan2(0, 0) is NaN here, not 0.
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
  p = (steep ? kHalfPi : 0.0f) + FlipSign(steep, p);
  const bool back = x < 0.0f;  // second quadrant: pi - angle
  p = (back ? kPi : 0.0f) + FlipSign(back, p);
  return FlipSign(y < 0.0f, p);
}

// `a` where mask is all ones, `b` where it is zero. On the bits rather than with ?: because GCC
// moves a load used in only one arm of a ?: into a branch, which cannot be vectorised.
inline float BitSelect(uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) |
                              (std::bit_cast<uint32_t>(b) & ~mask));
}

// Pixels per test of AnyProjected.
constexpr int kGroup = 8;

// Whether any of the kGroup class bytes at c is kObstacle or kNegative, on all eight at once:
// x ^ (c * 0x01..01) has a zero byte where x's byte is c, and (y - 0x01..01) & ~y & 0x80..80 is
// non-zero if and only if y has a zero byte (a borrow can mark a byte above a zero one as well,
// never one without a zero below it).
inline bool AnyProjected(const uint8_t* c) {
  constexpr uint64_t kOnes = 0x0101010101010101u;
  constexpr uint64_t kHighs = 0x8080808080808080u;
  uint64_t x;
  std::memcpy(&x, c, sizeof(x));
  const uint64_t obstacle = x ^ (kOnes * static_cast<uint8_t>(PixelClass::kObstacle));
  const uint64_t negative = x ^ (kOnes * static_cast<uint8_t>(PixelClass::kNegative));
  return (((obstacle - kOnes) & ~obstacle) | ((negative - kOnes) & ~negative)) & kHighs;
}

// Projected pixels per chunk: a multiple of kGroup.
constexpr int kChunk = 256;

// The constants of one camera's projection into one scan, in float; see ProjectToBeams.
struct Projector {
  // Eqs. 4.6-4.13 collapsed: the mount rotation is already in the base-frame rays, so a point is
  // origin + ray * d; it then goes into the laser frame by subtracting the laser's origin
  // (ox, oy) and rotating by -yaw. z only decides whether the point is kept (eq. 4.13 drops it).
  float cos_yaw, sin_yaw, ox, oy, oz;
  float max_height_m, range_max_sq;
  // Beam positions as in BeamIndex: the lower edge of beam 0, within [-pi, pi), and beams per
  // radian.
  float lower_edge_rad, per_rad;
  int beam_count;
  float beams_f;
  // The footprint: half_width = 0.5 * pitch * d / r rad, in beams footprint_scale * d / r,
  // capped at max_half_width.
  float footprint_scale, max_half_width;
  // The beam indices a footprint may reach, unwrapped: beyond [0, beams) only for a full turn.
  int first_allowed, last_allowed;
  // Floats are taken to beam indices by truncation, which is floor only for non-negative values:
  // footprint edges are shifted up by `shift` beams first and clamped to [0, top_f], and shifted
  // back after.
  int shift;
  float shift_f, top_f;
};

// The pixels to project, packed one array per coordinate, and the per-point results.
struct Chunk {
  int n = 0;
  float d_m[kChunk], ray_x[kChunk], ray_y[kChunk], ray_z[kChunk];
  float range_sq[kChunk], range[kChunk];
  // The range a point's virtual obstacle may have at most: its drop's edge (DropEdgeRange) for a
  // kNegative pixel, +inf otherwise.
  float cap[kChunk];
  float position[kChunk];  // in beams from the lower edge of beam 0
  // All ones where the point is kept; 4 bytes like the floats, so that pass 2 vectorises 4 wide.
  uint32_t keep[kChunk];
  // The first and last beam of each footprint, unwrapped.
  int32_t first[kChunk], last[kChunk];
};

// Passes 2-4 of ProjectToBeams on the chunk's points, into nearest; empties the chunk.
void ProjectChunk(const Projector& projector, Chunk* chunk, float* nearest) {
  const Projector p = projector;  // local, so that no store below can be taken to change it
  Chunk& c = *chunk;
  const int n = c.n;
  constexpr float kTwoPiF = 2.0f * std::numbers::pi_v<float>;
  for (int j = 0; j < n; ++j) {
    const float d = c.d_m[j];
    const float z = p.oz + c.ray_z[j] * d;
    const float bx = p.ox + c.ray_x[j] * d;
    const float by = p.oy + c.ray_y[j] * d;
    const float x = p.cos_yaw * bx + p.sin_yaw * by;
    const float y = p.cos_yaw * by - p.sin_yaw * bx;
    c.range_sq[j] = x * x + y * y;  // eq. 4.14
    float offset = FastAtan2(y, x) - p.lower_edge_rad;
    offset += offset < 0.0f ? kTwoPiF : 0.0f;
    c.position[j] = offset * p.per_rad;
    // Every test fails for NaN, so NaN or infinite d from an inconsistent classifier (or a point
    // straight above the laser) never becomes an obstacle at a made-up place.
    c.keep[j] = -static_cast<uint32_t>((z <= p.max_height_m) & (c.range_sq[j] <= p.range_max_sq) &
                                       (c.position[j] <= p.beams_f));
  }
  cv::hal::sqrt32f(c.range_sq, c.range, n);
  for (int j = 0; j < n; ++j) {
    // Beam i's centre is at position i + 1/2, so the footprint covers the beams i with
    // pos - hw - 1/2 <= i <= pos + hw - 1/2, and always the nearest, floor(pos). The lower bound
    // is taken as floor(pos - hw + 1/2), which differs from the ceiling only when a beam centre
    // is exactly on the edge (written as a ceiling, the loop does not vectorise). Written so
    // that NaN (points not kept) lands on a bound: std::min(c, NaN) is c, and every float is
    // finite and non-negative before it is truncated to an int. So first <= nearest <= last,
    // all within the allowed range, for every point, kept or not.
    const float pos = c.position[j];
    const float half_width = std::min(p.max_half_width, p.footprint_scale * c.d_m[j] / c.range[j]);
    const float low = std::max(0.0f, std::min(p.top_f, pos - half_width + 0.5f + p.shift_f));
    const float high = std::max(0.0f, std::min(p.top_f, pos + half_width - 0.5f + p.shift_f));
    const int nearest_beam =
        std::min(static_cast<int>(std::max(0.0f, std::min(p.beams_f, pos))), p.beam_count - 1);
    c.first[j] = std::max(p.first_allowed, std::min(nearest_beam, static_cast<int>(low) - p.shift));
    c.last[j] = std::min(p.last_allowed, std::max(nearest_beam, static_cast<int>(high) - p.shift));
    // Capped after the footprint, which is the pixel's own (pitch * d at its own range).
    c.range[j] = BitSelect(c.keep[j], std::min(c.range[j], c.cap[j]), kInfinity);  // +inf: none
  }
  const int beam_count = p.beam_count;
  for (int j = 0; j < n; ++j) {
    const float r = c.range[j];
    const int first = c.first[j];
    const int last = c.last[j];
    for (int i = first; i <= last; ++i) {
      // Only a full-circle scan has indices outside [0, beams).
      const int beam = i < 0 ? i + beam_count : (i >= beam_count ? i - beam_count : i);
      nearest[beam] = std::min(nearest[beam], r);
    }
  }
  c.n = 0;
}

// The laser-frame range at which the drop that kNegative pixel (v, u) looks into begins on the
// pixel's own bearing, seen from its own camera: from the pixel, step along its line of sight
// toward the near edge of the view as long as the next pixel is kNegative too; the floor point
// of the last is the drop's near edge along that line of sight. The pixel's own floor point lies
// beyond the edge by the run's length: where the view's side edge runs obliquely past the drop, the
// beams beside it see only the run's far pixels, which would put the drop where the view ends, not
// where it begins.
float DropEdgeRange(const cv::Mat_<uint8_t>& classes, const PixelGeometry& geometry, int v, int u,
                    const Projector& p) {
  constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);
  const cv::Mat_<float>& floor = geometry.floor_range_m;
  // The pixel's own floor point, relative to the laser origin (the yaw changes no range).
  const cv::Vec3f own_ray = geometry.ray(v, u);
  const float own_x = p.ox + own_ray[0] * floor(v, u);
  const float own_y = p.oy + own_ray[1] * floor(v, u);
  // The line of sight runs along the image axis on which the floor range changes most at the
  // pixel (one-sided at the border), toward the smaller range.
  const auto at = [&](int vv, int uu) {
    return vv < 0 || uu < 0 || vv >= floor.rows || uu >= floor.cols ? floor(v, u) : floor(vv, uu);
  };
  const float along_u = at(v, u + 1) - at(v, u - 1);
  const float along_v = at(v + 1, u) - at(v - 1, u);
  const bool on_u = std::abs(along_u) >= std::abs(along_v);
  const int step = (on_u ? along_u : along_v) > 0.0f ? -1 : 1;
  for (;;) {
    const int nv = on_u ? v : v + step;
    const int nu = on_u ? u + step : u;
    if (nv < 0 || nu < 0 || nv >= floor.rows || nu >= floor.cols) break;
    if (classes(nv, nu) != kNegative) break;
    v = nv;
    u = nu;
  }
  const cv::Vec3f ray = geometry.ray(v, u);
  const float d = floor(v, u);
  const float edge_x = p.ox + ray[0] * d;
  const float edge_y = p.oy + ray[1] * d;
  // The edge's depth along the pixel's own bearing (its projection onto the bearing): where a
  // straight edge through it across the line of sight meets that beam, so an oblique beam at the
  // side of the view is not given the edge's nearer range from the laser.
  const float own = std::sqrt(own_x * own_x + own_y * own_y);
  const float along = (edge_x * own_x + edge_y * own_y) / own;
  return along > 0.0f ? along : kInfinity;  // NaN (no floor point) and behind: no cap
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

void ProjectionOptions::Describe(OptionVisitor& v) {
  v.Number("max_height_m", max_height_m, kMinMaxHeight, kMaxMaxHeight, unit::kMetres,
           "points above this height cannot hit the robot and are not projected");
  v.Number("range_correction_above", range_correction_above, 0.0, kMaxRangeCorrectionAbove,
           unit::kNone,
           "obstacles this many times their floor's amplitude take its range; 0 = off, else >= 1");
  v.Rule(range_correction_above == 0.0 || range_correction_above >= 1.0, "range_correction_above",
         "must be 0 (off) or at least 1");
  v.Number("range_correction_margin_m", range_correction_margin_m, 0.0, kMaxRangeCorrectionMargin,
           unit::kMetres, "a corrected range is moved this much toward the robot");
}

std::string ProjectionOptions::Validate() const { return ValidateOptions(*this, "projection"); }

void ProjectToBeams(const cv::Mat_<float>& distance_m, const cv::Mat_<uint8_t>& classes,
                    const PixelGeometry& geometry, const BeamGeometry& beams,
                    const ProjectionOptions& options, std::vector<float>* beam_range_m) {
  CV_Assert(classes.size() == distance_m.size() && geometry.ray.size() == distance_m.size() &&
            geometry.floor_range_m.size() == distance_m.size());
  beam_range_m->assign(std::max(beams.beams, 0), kInfinity);
  if (beams.beams < 1 || !(beams.angle_increment_rad > 0.0)) return;
  float* nearest = beam_range_m->data();

  Projector p;
  p.cos_yaw = static_cast<float>(std::cos(beams.yaw_rad));
  p.sin_yaw = static_cast<float>(std::sin(beams.yaw_rad));
  p.ox = static_cast<float>(geometry.origin_m.x() - beams.origin_x_m);
  p.oy = static_cast<float>(geometry.origin_m.y() - beams.origin_y_m);
  p.oz = static_cast<float>(geometry.origin_m.z());
  p.max_height_m = static_cast<float>(options.max_height_m);
  p.range_max_sq = static_cast<float>(beams.range_max_m * beams.range_max_m);
  // The lower edge of beam 0 is taken into [-pi, pi), so that atan2's angle minus it is within
  // one turn of [0, 2 pi).
  const double lower_edge = beams.angle_min_rad - 0.5 * beams.angle_increment_rad;
  p.lower_edge_rad = static_cast<float>(
      lower_edge - kTwoPi * std::floor((lower_edge + std::numbers::pi) / kTwoPi));
  p.per_rad = static_cast<float>(1.0 / beams.angle_increment_rad);
  p.beam_count = beams.beams;
  p.beams_f = static_cast<float>(beams.beams);
  // The footprint is capped at half the scan (a point almost at the laser origin would cover
  // everything), which keeps the beam indices within one turn of the scan: the wrap of a
  // full-circle scan needs to add or subtract one turn at most.
  p.footprint_scale = 0.5f * geometry.pixel_pitch_rad * p.per_rad;
  p.max_half_width = 0.5f * p.beams_f;
  // A scan that closes the circle wraps its footprints round from the last beam to the first;
  // any other is cut at its ends.
  const bool full_turn = beams.angle_increment_rad * beams.beams >= kTwoPi - 1e-6;
  p.first_allowed = full_turn ? -beams.beams : 0;
  p.last_allowed = full_turn ? 2 * beams.beams - 1 : beams.beams - 1;
  // Footprint edges, within [-beams / 2 - 1/2, 3 beams / 2 + 1/2] for a kept point, are shifted
  // by `beams` and clamped to [0, 3 beams], which also makes NaN and inf of points not kept
  // finite.
  p.shift = beams.beams;
  p.shift_f = p.beams_f;
  p.top_f = 3.0f * p.beams_f;

  // The image in chunks of up to kChunk projected pixels, across rows, four passes per chunk,
  // so that the arithmetic vectorises whatever the scene: (1) the pixels to project are found
  // kGroup at a time (a group of only floor, unreliable or missing pixels costs one test) and
  // packed into the chunk, one array per coordinate (the rays are interleaved x, y, z, which
  // SSE2 cannot load four at a time); (2) a branch-free pass computes their laser-frame polar
  // coordinates, then OpenCV's SIMD square root the ranges (std::sqrt stays scalar under
  // -fmath-errno), and a third branch-free pass the first and last beam of each footprint, with
  // the range of a point not kept set to +inf; (4) a scalar pass keeps the nearest per beam.
  // Passes 2-3 are branch-free, so their cost does not depend on how the classes are scattered
  // over the image; pass 4 visits 1-3 beams per point at the O3's resolution.
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);
  Chunk chunk;
  for (int v = 0; v < distance_m.rows; ++v) {
    const uint8_t* c_row = classes[v];
    const float* d_row = distance_m[v];
    const float* floor_row = geometry.floor_range_m[v];
    const float* ray_row = geometry.ray[v][0].val;  // x, y, z interleaved
    for (int g = 0; g < distance_m.cols; g += kGroup) {
      const int g_end = std::min(g + kGroup, distance_m.cols);
      // Most pixels are floor: a group of them is skipped on one test of its class bytes.
      if (g_end - g == kGroup && !AnyProjected(c_row + g)) continue;
      if (chunk.n > kChunk - kGroup) ProjectChunk(p, &chunk, nearest);
      int n = chunk.n;
      for (int u = g; u < g_end; ++u) {
        // kObstacle at d_M, kNegative at d_T: the virtual obstacle at the edge of the drop
        // (Fig. 4.18). Written every time, kept by advancing n.
        const bool negative = c_row[u] == kNegative;
        chunk.d_m[n] = BitSelect(-static_cast<uint32_t>(negative), floor_row[u], d_row[u]);
        chunk.cap[n] = negative ? DropEdgeRange(classes, geometry, v, u, p) : kInfinity;
        chunk.ray_x[n] = ray_row[3 * u];
        chunk.ray_y[n] = ray_row[3 * u + 1];
        chunk.ray_z[n] = ray_row[3 * u + 2];
        n += (c_row[u] == kObstacle) | negative;
      }
      chunk.n = n;
    }
  }
  if (chunk.n > 0) ProjectChunk(p, &chunk, nearest);
}

}  // namespace tofguard::nodes
