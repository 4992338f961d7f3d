// Floor classification by a RANSAC plane (SPEC §3 step 4, thesis 3.2 and 4.5.5.3, set C of
// §5): fit the dominant plane to a camera's 3D points, accept it as the floor only if it lies
// where the mount says the floor is (the thesis's fatal case: a table top or box top filling
// the view taken for floor), then classify every pixel against it with the precedence of
// ClassifyFloorSimple, drops included (the thesis's RANSAC made no negative obstacles). Pure
// functions, thread-safe as long as each caller has its own RansacScratch.
//
// Frame: the robot's base frame (REP-103, z up, the floor the robot stands on is z = 0). The 3D
// point of pixel (u, v) is geometry.origin_m + geometry.ray(v, u) * distance_m(v, u).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/options.h"
#include "core/robot_model.h"
#include "core/types.h"
#include "nodes/floor_simple.h"
#include "nodes/uncertainty.h"

namespace tofguard::nodes {

// Plain RANSAC, the thesis's method, is msac = mount_prior = refit = early_stop = false.
struct RansacFloorOptions {
  double inlier_distance_m = 0.01;    // |distance to the plane| of a floor point (thesis set C)
  int max_iterations = 50;            // cap on eq. 3.5 (thesis set C: 50)
  double success_probability = 0.99;  // p of eq. 3.5
  double outlier_ratio = 0.5;         // e of eq. 3.5, the a-priori estimate: 35 iterations
  double max_tilt_deg = 10.0;         // an accepted plane's normal is this close to vertical
  double height_tolerance_m = 0.05;   // an accepted plane passes this close to z = 0 below the
                                      // camera's optical centre
  // Points the hypotheses are scored on: above this many pixels the image is sampled on a
  // regular grid (every k-th column of every k-th row, the smallest k that fits), so the cost of
  // a fit stops growing with the resolution. The default is the O3's full 64 x 48.
  int max_points = 3072;
  // Support an accepted plane needs: at least min_inliers inliers and min_inlier_ratio of the
  // points. Below that (a floor hidden by a wall, a frame of no returns) the plane is refused
  // and the engine falls back to the simple distance test.
  int min_inliers = 30;
  double min_inlier_ratio = 0.1;
  bool msac = true;  // score by the truncated quadratic cost (MSAC) instead of the inlier count
  // The mount says where the floor is: hypothesis 1 is the nominal floor z = 0, and only planes
  // that pass the tilt and height tests compete for the floor (see FitFloorPlane).
  bool mount_prior = true;
  bool refit = true;       // least-squares refit of the best plane on its inliers
  bool early_stop = true;  // stop once eq. 3.5 at the best plane's inlier ratio is satisfied
  uint64_t seed = 1;       // of the hypothesis sampler, combined with the caller's stream

  static constexpr double kMaxInlierDistance = 0.2;
  static constexpr int kMaxIterations = 10000;
  static constexpr int kMaxPoints = 1 << 20;
  // The first problem with these options, naming the option, or "" if they are valid.
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// The plane n . p + offset = 0 in the base frame, n a unit vector with n.z >= 0 (up), so that
// n . p + offset is the signed distance of p from the plane, positive above it.
struct FloorPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float offset = 0.0f;
};

struct RansacFloorFit {
  enum class Reason { kAccepted, kTooFewPoints, kTilted, kWrongHeight };

  bool accepted = false;
  Reason reason = Reason::kTooFewPoints;
  FloorPlane plane;    // the floor, or when refused the dominant plane (for diagnostics)
  int iterations = 0;  // hypotheses drawn, the mount prior and degenerate samples included
  int inliers = 0;     // points within inlier_distance_m of plane
  int points = 0;      // candidate points scored: valid, reliable, on the sampling grid
  float tilt_rad = 0;  // angle between plane.normal and the vertical
  float height_m = 0;  // z of the plane below the camera's optical centre (0 = nominal floor)
};

// "accepted", "too_few_points", "tilted", "wrong_height".
const char* ReasonName(RansacFloorFit::Reason reason);

// Buffers FitFloorPlane reuses from call to call: they grow to the largest point count seen and
// never shrink, so in steady state a fit allocates nothing. One per caller; not to be shared
// between threads.
struct RansacScratch {
  std::vector<float> x, y, z;  // the candidate points, base frame, metres
  std::vector<float> weight;   // 1 for an inlier of the plane being refitted, else 0
  cv::Mat_<uint8_t> mask;      // the slope floor test's pixels on an accepted incline
  // The slope test's obstacle pixels as points (NaN x where a pixel has none), computed once
  // per incline search and read by its later passes.
  cv::Mat_<cv::Vec3f> points;
  // Grows every buffer to at least `points` entries.
  void Reserve(size_t points);
};

// Fits a plane to the candidate points (pixels with a finite distance and dl_m <= dl_threshold_m;
// a NaN dL is not a candidate) of the sampling grid and accepts it as the floor when its normal
// is within max_tilt_deg of vertical, its height below the optical centre within
// height_tolerance_m of 0, and it has the support of min_inliers and min_inlier_ratio. At most
// eq. 3.5's iterations (fewer with early_stop); with mount_prior the nominal floor is the first
// hypothesis and only planes passing the tilt and height tests compete; scored by MSAC or by
// inlier count; refitted by least squares with refit. A refused fit reports the dominant plane
// and the first test it fails (tilt, height, support). Each rule: docs/method.md, 'RANSAC floor
// plane'. The sampler is counter-based on (seed, stream), e.g. stream = cycle * 16 + camera: the
// same inputs and stream give the same fit on any thread. geometry must match the images, and
// distance_m and dl_m must have one size (CV_Assert, throws cv::Exception otherwise); options
// are used as given (call Validate first).
RansacFloorFit FitFloorPlane(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                             const PixelGeometry& geometry, const RansacFloorOptions& options,
                             double dl_threshold_m, uint64_t stream, RansacScratch* scratch);

// Classifies every pixel into *classes (PixelClass values) against an accepted plane, with the
// precedence of ClassifyFloorSimple; s = n . p + offset is the signed height of the measured
// point above the plane and d_P the range along the pixel's ray to the plane (+inf if the ray
// never meets it):
//   - NaN distance                                   -> kNoReturn
//   - d_M > d_P * (1 + floor.threshold) for a reliable pixel, or d_M > d_P * (1 +
//     floor.unreliable_negative_threshold) for an unreliable one -> kNegative (looks past an
//     edge into a drop; a ray that never meets the plane is never negative)
//   - dL > uncertainty.threshold_m (or NaN)          -> kUnreliable
//   - s <= inlier_distance_m                         -> kFloor: within the band, and also below
//     it but not far enough for a drop. The drop test is the simple method's relative window,
//     which grows with range as the noise does; a pixel a little beyond the plane is floor
//     noise or a shallow dip, never something the robot can hit, and a band of 1 cm on both
//     sides would make phantom drops of every noisy floor pixel
//   - otherwise (above the band, or a ray that never meets the plane and reads something)
//                                                    -> kObstacle
// plane must lie below the optical centre (every accepted plane does). The inputs must have the
// geometry's size (CV_Assert, throws cv::Exception otherwise); *classes is created only if its
// size differs. Returns the number of pixels per class, indexed by PixelClass.
std::array<int, kPixelClassCount> ClassifyFloorPlane(
    const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m, const PixelGeometry& geometry,
    const FloorPlane& plane, const FloorOptions& floor, const RansacFloorOptions& ransac,
    const UncertaintyOptions& uncertainty, cv::Mat_<uint8_t>* classes);

}  // namespace tofguard::nodes
