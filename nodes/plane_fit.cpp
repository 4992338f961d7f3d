#include "nodes/plane_fit.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace tofguard::nodes::plane_fit {

uint64_t SplitMix64(uint64_t key, uint64_t c) {
  uint64_t z = key + (c + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

int UniformIndex(uint64_t random, int n) {
  return static_cast<int>(((random >> 32) * static_cast<uint64_t>(n)) >> 32);
}

float MsacScore(const Plane& p, const float* x, const float* y, const float* z, int n, float t2) {
  const Eigen::Map<const Eigen::ArrayXf> px(x, n), py(y, n), pz(z, n);
  return (t2 - (p.a * px + p.b * py + p.c * pz + p.d).square()).max(0.0f).sum();
}

int CountInliers(const Plane& p, const float* x, const float* y, const float* z, int n, float t2) {
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const float r = p.a * x[i] + p.b * y[i] + p.c * z[i] + p.d;
    count += r * r <= t2;
  }
  return count;
}

bool PlaneThrough(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2,
                  Plane* plane) {
  Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
  const float norm = n.norm();
  if (!(norm > 1e-4f)) return false;
  n /= norm;
  if (n.z() < 0.0f) n = -n;
  *plane = {n.x(), n.y(), n.z(), -n.dot(p0)};
  return true;
}

// Least-squares plane through the inliers of *plane (|r| <= t): their centroid and the
// eigenvector of the smallest eigenvalue of their covariance. False if fewer than 3 inliers.
// In float, as Eigen reductions over the 0 / 1 inlier weights in *weight (n entries), which
// vectorise; a scalar loop over the inliers in double took 15 us per refit at 3072 points, this
// about 3 us. The moments are central (about the weighted mean), so they do not cancel in float.
bool RefitPlane(const float* x, const float* y, const float* z, int n, float t2, float* weight,
                Plane* plane) {
  for (int i = 0; i < n; ++i) {
    const float r = plane->a * x[i] + plane->b * y[i] + plane->c * z[i] + plane->d;
    weight[i] = r * r <= t2 ? 1.0f : 0.0f;
  }
  const Eigen::Map<const Eigen::ArrayXf> px(x, n), py(y, n), pz(z, n), w(weight, n);
  const float count = w.sum();
  if (!(count >= 3)) return false;
  const Eigen::Vector3f mean((w * px).sum() / count, (w * py).sum() / count,
                             (w * pz).sum() / count);
  const auto qx = px - mean.x();
  const auto qy = py - mean.y();
  const auto qz = pz - mean.z();
  Eigen::Matrix3f covariance;
  covariance(0, 0) = (w * qx.square()).sum();
  covariance(1, 1) = (w * qy.square()).sum();
  covariance(2, 2) = (w * qz.square()).sum();
  covariance(0, 1) = covariance(1, 0) = (w * qx * qy).sum();
  covariance(0, 2) = covariance(2, 0) = (w * qx * qz).sum();
  covariance(1, 2) = covariance(2, 1) = (w * qy * qz).sum();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
  solver.computeDirect(covariance / count);  // eigenvalues in increasing order
  Eigen::Vector3f normal = solver.eigenvectors().col(0);
  if (!normal.allFinite()) return false;
  normal.normalize();
  if (normal.z() < 0.0f) normal = -normal;
  *plane = {normal.x(), normal.y(), normal.z(), -normal.dot(mean)};
  return true;
}

int GridStep(int width, int height, int max_points) {
  int k = 1;
  while (static_cast<int64_t>((width + k - 1) / k) * ((height + k - 1) / k) > max_points) ++k;
  return k;
}

}  // namespace tofguard::nodes::plane_fit
