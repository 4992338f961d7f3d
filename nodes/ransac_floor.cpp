#include "nodes/ransac_floor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "nodes/pixel_classes.h"
#include "nodes/plane_fit.h"
#include "nodes/ransac_iterations.h"

namespace tofguard::nodes {

namespace {

using plane_fit::CountInliers;
using plane_fit::GridStep;
using plane_fit::MsacScore;
using plane_fit::Plane;
using plane_fit::PlaneThrough;
using plane_fit::RefitPlane;
using plane_fit::SplitMix64;
using plane_fit::UniformIndex;

constexpr int kSampleSize = 3;  // points per plane hypothesis

// Higher is better in both modes: the MSAC score sum(t^2 - min(r^2, t^2)) = N t^2 - MSAC cost,
// and the inlier count. Only the one that ranks is computed for every hypothesis; the inlier
// count of an MSAC hypothesis only when it becomes a best one (below any real score: -1).
struct Score {
  float msac = -1.0f;
  int inliers = -1;
};

bool Better(const Score& s, const Score& than, bool msac) {
  return msac ? s.msac > than.msac : s.inliers > than.inliers;
}

// The valid, reliable pixels of the sampling grid as base-frame points into scratch; returns
// their number.
int GatherPoints(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                 const PixelGeometry& geometry, int max_points, float dl_threshold_m,
                 RansacScratch* scratch) {
  const int width = distance_m.cols;
  const int height = distance_m.rows;
  const int k = GridStep(width, height, max_points);
  const size_t capacity = static_cast<size_t>((width + k - 1) / k) * ((height + k - 1) / k);
  scratch->Reserve(capacity);
  float* x = scratch->x.data();
  float* y = scratch->y.data();
  float* z = scratch->z.data();
  const Eigen::Vector3f origin = geometry.origin_m.cast<float>();
  int n = 0;
  for (int v = (k - 1) / 2; v < height; v += k) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    const cv::Vec3f* ray = geometry.ray[v];
    for (int u = (k - 1) / 2; u < width; u += k) {
      if (!(std::isfinite(d[u]) && dl[u] <= dl_threshold_m)) continue;
      x[n] = origin.x() + ray[u][0] * d[u];
      y[n] = origin.y() + ray[u][1] * d[u];
      z[n] = origin.z() + ray[u][2] * d[u];
      ++n;
    }
  }
  return n;
}

// Eq. 3.5 at the inlier ratio of the best plane so far: the hypotheses enough for it.
int IterationsFor(const RansacFloorOptions& options, int inliers, int points) {
  const double outlier_ratio = 1.0 - static_cast<double>(inliers) / points;
  if (!(outlier_ratio < 1.0)) return options.max_iterations;  // no inlier at all yet
  return RansacIterations(options.success_probability, std::max(outlier_ratio, 0.0), kSampleSize);
}

// The acceptance test of a plane: normal within max_tilt_deg of vertical, height below the
// optical centre within height_tolerance_m of z = 0, support of at least min_inliers points and
// min_inlier_ratio of them.
class Acceptance {
 public:
  Acceptance(const RansacFloorOptions& options, const Eigen::Vector3f& origin_m, int points)
      : cos_max_tilt_(
            static_cast<float>(std::cos(options.max_tilt_deg * std::numbers::pi / 180.0))),
        height_tolerance_m_(static_cast<float>(options.height_tolerance_m)),
        min_inliers_(std::max(options.min_inliers,
                              static_cast<int>(std::ceil(options.min_inlier_ratio * points)))),
        origin_m_(origin_m) {}

  // Tilt and height only: whether the plane could be the floor, given enough support.
  bool Admissible(const Plane& p) const {
    return p.c >= cos_max_tilt_ && std::abs(SignedOffset(p)) <= height_tolerance_m_ * p.c;
  }

  bool Supported(int inliers) const { return inliers >= min_inliers_; }

  RansacFloorFit::Reason ReasonFor(const Plane& p, int inliers) const {
    if (inliers < 0) return RansacFloorFit::Reason::kTooFewPoints;  // no plane at all
    if (!(p.c >= cos_max_tilt_)) return RansacFloorFit::Reason::kTilted;
    if (!(std::abs(SignedOffset(p)) <= height_tolerance_m_ * p.c)) {
      return RansacFloorFit::Reason::kWrongHeight;
    }
    if (!Supported(inliers)) return RansacFloorFit::Reason::kTooFewPoints;
    return RansacFloorFit::Reason::kAccepted;
  }

  static float TiltRad(const Plane& p) { return std::acos(std::clamp(p.c, -1.0f, 1.0f)); }
  // z of the plane at the optical centre's (x, y); +inf for a vertical plane, which has none.
  float HeightM(const Plane& p) const {
    return p.c > 0.0f ? -SignedOffset(p) / p.c : std::numeric_limits<float>::infinity();
  }

 private:
  // a x + b y + d at the optical centre's (x, y): -c times the plane's z there.
  float SignedOffset(const Plane& p) const {
    return p.a * origin_m_.x() + p.b * origin_m_.y() + p.d;
  }

  float cos_max_tilt_;
  float height_tolerance_m_;
  int min_inliers_;
  Eigen::Vector3f origin_m_;
};

}  // namespace

void RansacScratch::Reserve(size_t points) {
  if (x.size() >= points) return;
  x.resize(points);
  y.resize(points);
  z.resize(points);
  weight.resize(points);
}

void RansacFloorOptions::Describe(OptionVisitor& v) {
  v.Number("inlier_distance_m", inlier_distance_m, 1e-4, kMaxInlierDistance, unit::kMetres,
           "distance to the plane of a floor point (thesis set C: 0.01)");
  v.Int("max_iterations", max_iterations, 1, kMaxIterations, "",
        "cap on eq. 3.5's iterations (thesis set C: 50)");
  v.Number("success_probability", success_probability, 0.01, 0.999999, unit::kNone, "p of eq. 3.5");
  v.Number("outlier_ratio", outlier_ratio, 0.0, 0.99, unit::kNone,
           "e of eq. 3.5, the a-priori outlier share");
  v.Number("max_tilt_deg", max_tilt_deg, 0.1, 89.0, unit::kDegrees,
           "an accepted plane's normal is this close to vertical");
  v.Number("height_tolerance_m", height_tolerance_m, 0.001, 1.0, unit::kMetres,
           "an accepted plane passes this close to the floor");
  v.Int("max_points", max_points, kSampleSize, kMaxPoints, "",
        "points scored; beyond, the image is sampled on a grid");
  v.Int("min_inliers", min_inliers, kSampleSize, kMaxPoints, "", "inliers an accepted plane needs");
  v.Rule(min_inliers <= max_points, "min_inliers", "must not exceed max_points");
  v.Number("min_inlier_ratio", min_inlier_ratio, 0.0, 1.0, unit::kNone,
           "share of the points an accepted plane needs as inliers");
  v.Flag("msac", msac, "score by MSAC's truncated quadratic cost instead of the inlier count");
  v.Flag("mount_prior", mount_prior, "the nominal floor is the first hypothesis");
  v.Flag("refit", refit, "least-squares refit of the best plane on its inliers");
  v.Flag("early_stop", early_stop, "stop once eq. 3.5 holds at the best plane's inlier ratio");
  v.Int("seed", seed, 0, 1 << 30, "", "seed of the hypothesis sampler");
}

std::string RansacFloorOptions::Validate() const { return ValidateOptions(*this, "floor.ransac"); }

const char* ReasonName(RansacFloorFit::Reason reason) {
  switch (reason) {
    case RansacFloorFit::Reason::kAccepted:
      return "accepted";
    case RansacFloorFit::Reason::kTooFewPoints:
      return "too_few_points";
    case RansacFloorFit::Reason::kTilted:
      return "tilted";
    case RansacFloorFit::Reason::kWrongHeight:
      return "wrong_height";
  }
  return "unknown";
}

RansacFloorFit FitFloorPlane(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                             const PixelGeometry& geometry, const RansacFloorOptions& options,
                             double dl_threshold_m, uint64_t stream, RansacScratch* scratch) {
  CV_Assert(dl_m.size() == distance_m.size() && geometry.ray.size() == distance_m.size());
  RansacFloorFit fit;
  const int n = GatherPoints(distance_m, dl_m, geometry, options.max_points,
                             static_cast<float>(dl_threshold_m), scratch);
  fit.points = n;
  if (n < options.min_inliers) return fit;  // kTooFewPoints, no hypothesis drawn

  const float* x = scratch->x.data();
  const float* y = scratch->y.data();
  const float* z = scratch->z.data();
  const float t = static_cast<float>(options.inlier_distance_m);
  const float t2 = t * t;
  const Acceptance acceptance(options, geometry.origin_m.cast<float>(), n);
  const uint64_t key = SplitMix64(SplitMix64(options.seed, 0), stream);
  uint64_t counter = 0;

  int iterations =
      std::min(options.max_iterations,
               RansacIterations(options.success_probability, options.outlier_ratio, kSampleSize));
  // The best of all hypotheses, which explains a refusal, and the best floor candidate: with
  // mount_prior only a plane that could be accepted as the floor competes (the mount says where
  // the floor is, so a lower level filling the view past a drop, or a table top, is not the
  // floor however large); without it, the dominant plane is the candidate, as in the thesis.
  Plane best_any{0.0f, 0.0f, 1.0f, 0.0f};
  Score best_any_score;  // below any real score
  Plane best = best_any;
  Score best_score;
  int it = 0;
  for (; it < iterations; ++it) {
    Plane hypothesis{0.0f, 0.0f, 1.0f, 0.0f};  // the nominal floor z = 0
    if (!(options.mount_prior && it == 0)) {
      int i[kSampleSize];
      bool distinct = true;
      for (int k = 0; k < kSampleSize; ++k) {
        i[k] = UniformIndex(SplitMix64(key, counter++), n);
        for (int j = 0; j < k; ++j) distinct &= i[j] != i[k];
      }
      if (!distinct || !PlaneThrough({x[i[0]], y[i[0]], z[i[0]]}, {x[i[1]], y[i[1]], z[i[1]]},
                                     {x[i[2]], y[i[2]], z[i[2]]}, &hypothesis)) {
        continue;  // a degenerate sample: drawn and counted, not scored
      }
    }
    const bool candidate = !options.mount_prior || acceptance.Admissible(hypothesis);
    // Once a floor candidate has the support to be accepted, the dominant plane can no longer
    // change the outcome, and a plane that cannot be the floor need not be scored: in a cluttered
    // view most samples hold an obstacle point and fail the tilt or height test.
    if (!candidate && acceptance.Supported(best_score.inliers)) continue;
    Score score;
    if (options.msac) {
      score.msac = MsacScore(hypothesis, x, y, z, n, t2);
    } else {
      score.inliers = CountInliers(hypothesis, x, y, z, n, t2);
    }
    const bool best_of_all = Better(score, best_any_score, options.msac);
    const bool best_candidate = candidate && Better(score, best_score, options.msac);
    if (score.inliers < 0 && (best_of_all || best_candidate)) {
      score.inliers = CountInliers(hypothesis, x, y, z, n, t2);
    }
    if (best_of_all) {
      best_any = hypothesis;
      best_any_score = score;
    }
    if (!best_candidate) continue;
    best = hypothesis;
    best_score = score;
    if (options.early_stop) {
      iterations = std::min(iterations, IterationsFor(options, score.inliers, n));
    }
  }
  fit.iterations = it;

  // One refit: a second one on the refitted plane's inliers changed the accuracy of the
  // cluttered test view by less than 0.1 % and cost another 5 us.
  Plane refitted = best;
  if (options.refit && best_score.inliers >= kSampleSize &&
      RefitPlane(x, y, z, n, t2, scratch->weight.data(), &refitted) &&
      (!options.mount_prior || acceptance.Admissible(refitted))) {
    const Score score{MsacScore(refitted, x, y, z, n, t2), CountInliers(refitted, x, y, z, n, t2)};
    if (!Better(best_score, score, options.msac)) {  // kept unless the refit made it worse
      best = refitted;
      best_score = score;
    }
  }

  fit.reason = acceptance.ReasonFor(best, best_score.inliers);
  if (fit.reason != RansacFloorFit::Reason::kAccepted) {
    // No floor: report the dominant plane and why it is not the floor (kTooFewPoints when it
    // would pass but for its support, or when every sample was degenerate).
    best = best_any;
    best_score = best_any_score;
    fit.reason = acceptance.ReasonFor(best, best_score.inliers);
    if (fit.reason == RansacFloorFit::Reason::kAccepted) {
      fit.reason = RansacFloorFit::Reason::kTooFewPoints;  // cannot happen; be safe
    }
  }
  fit.accepted = fit.reason == RansacFloorFit::Reason::kAccepted;
  fit.plane.normal = Eigen::Vector3f(best.a, best.b, best.c);
  fit.plane.offset = best.d;
  fit.inliers = std::max(best_score.inliers, 0);
  fit.tilt_rad = acceptance.TiltRad(best);
  fit.height_m = acceptance.HeightM(best);
  return fit;
}

std::array<int, kPixelClassCount> ClassifyFloorPlane(
    const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m, const PixelGeometry& geometry,
    const FloorPlane& plane, const FloorOptions& floor, const RansacFloorOptions& ransac,
    const UncertaintyOptions& uncertainty, cv::Mat_<uint8_t>* classes) {
  CV_Assert(dl_m.size() == distance_m.size() && geometry.ray.size() == distance_m.size());
  classes->create(distance_m.size());
  const Eigen::Vector3f n = plane.normal;
  // Height of the optical centre above the plane, h0 > 0. Along a ray r the measured point's
  // signed height is s = h0 + d_M (n . r), and the ray meets the plane at d_P = h0 / -(n . r)
  // when n . r < 0, so d_M > d_P (1 + t) is -d_M (n . r) > h0 (1 + t): no division per pixel,
  // and a ray with n . r >= 0 is never negative.
  const float h0 = n.dot(geometry.origin_m.cast<float>()) + plane.offset;
  const float negative_reliable = h0 * static_cast<float>(1.0 + floor.threshold);
  const float negative_unreliable =
      h0 * static_cast<float>(1.0 + std::max(floor.threshold, floor.unreliable_negative_threshold));
  const float band = static_cast<float>(ransac.inlier_distance_m);
  const float dl_threshold_m = static_cast<float>(uncertainty.threshold_m);

  const float nx = n.x();
  const float ny = n.y();
  const float nz = n.z();

  // Locals, not the Mat's members, for the loop bounds: the class bytes may alias anything, so
  // GCC would reload them after every store and not vectorise.
  int rows = distance_m.rows;
  int cols = distance_m.cols;
  if (distance_m.isContinuous() && dl_m.isContinuous() && geometry.ray.isContinuous() &&
      classes->isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  std::array<int, kPixelClassCount> count{};
  for (int v = 0; v < rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    const float* ray = geometry.ray[v][0].val;  // x, y, z of each pixel in turn
    uint8_t* c = (*classes)[v];
    for (int u = 0; u < cols; ++u) {
      const float nr = nx * ray[3 * u] + ny * ray[3 * u + 1] + nz * ray[3 * u + 2];
      const float depth = -d[u] * nr;  // d_M (-n . r): how far below the optical centre
      // Comparisons written so that a NaN falls to the safe side, as in ClassifyFloorSimple:
      // s = h0 - depth is NaN for d_M = +inf on a ray parallel to the plane, never floor.
      const bool is_floor = h0 - depth <= band;
      const bool unreliable = !(dl[u] <= dl_threshold_m);
      const bool negative = ((depth > negative_reliable) & !unreliable) |
                            ((depth > negative_unreliable) & unreliable);
      const bool no_return = std::isnan(d[u]);
      c[u] = (is_floor * kTestFloor) | (unreliable * kTestUnreliable) | (negative * kTestNegative) |
             (no_return * kTestNoReturn);
    }
    for (int u = 0; u < cols; ++u) c[u] = ClassOfTests(c[u]);
    CountClasses(c, cols, &count);
  }
  return count;
}

}  // namespace tofguard::nodes
