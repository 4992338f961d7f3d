// Plane-fitting primitives shared by the RANSAC floor (nodes/ransac_floor.h) and the incline
// test of the slope floor method (nodes/floor_slope.h): a plane in float, a counter-based
// sampler, inlier counting and a least-squares refit over points stored as x, y, z arrays.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace tofguard::nodes::plane_fit {

// A plane a x + b y + c z + d = 0 in float, as the scoring loops use it; (a, b, c) is a unit
// normal with c >= 0 (up), so a x + b y + c z + d is the signed distance, positive above.
struct Plane {
  float a, b, c, d;
};

// The SplitMix64 generator (Steele et al. 2014) as a counter-based function: value c of the
// sequence whose state starts at key, so any hypothesis can be drawn without the ones before.
uint64_t SplitMix64(uint64_t key, uint64_t c);

// Uniform in [0, n) from the upper 32 bits (n < 2^32; the bias of the multiply-shift is below
// n / 2^32).
int UniformIndex(uint64_t random, int n);

// The scoring loops, the hot spot of a RANSAC fit: at 3072 points about 0.7 us per hypothesis
// each. MsacScore is sum(t2 - min(r^2, t2)) over the n points, r = a x + b y + c z + d, higher
// for a better plane (N t^2 minus the MSAC cost), through Eigen, whose reductions vectorise
// (GCC keeps a float sum serial without -ffast-math); CountInliers counts r^2 <= t2 in a plain
// loop, which GCC vectorises as it is. Both in one loop with 8 hand-made lanes came out slower
// than the two apart (GCC interleaves the lanes with shuffles).
float MsacScore(const Plane& p, const float* x, const float* y, const float* z, int n, float t2);
int CountInliers(const Plane& p, const float* x, const float* y, const float* z, int n, float t2);

// The plane through three points with its normal up, or false for a (nearly) collinear sample:
// the triangle's doubled area |n| under 1 cm^2.
bool PlaneThrough(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2,
                  Plane* plane);

// The side k of a sampling grid of a width x height image, every k-th column of every k-th
// row: the smallest k with ceil(width / k) * ceil(height / k) <= max_points.
int GridStep(int width, int height, int max_points);

// Least-squares plane through the inliers of *plane (|r|^2 <= t2): their centroid and the
// eigenvector of the smallest eigenvalue of their covariance, normal up. False (plane unchanged)
// with fewer than 3 inliers. *weight (n entries) is scratch: 1 for an inlier, else 0.
bool RefitPlane(const float* x, const float* y, const float* z, int n, float t2, float* weight,
                Plane* plane);

}  // namespace tofguard::nodes::plane_fit
