#include "core/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tofguard {

Eigen::Matrix3d Mount::Rotation() const {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d Mount::BaseFromSensor() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Rotation();
  t.translation() = Translation();
  return t;
}

double CameraIntrinsics::fx() const { return 0.5 * width / std::tan(0.5 * fov_h_rad); }
double CameraIntrinsics::fy() const { return 0.5 * height / std::tan(0.5 * fov_v_rad); }

namespace {

// Rotation of the sensor about its own optical axis (portrait mounting).
Eigen::Matrix3d SensorRotation(int rotation_deg) {
  return Eigen::AngleAxisd(rotation_deg * M_PI / 180.0, Eigen::Vector3d::UnitX())
      .toRotationMatrix();
}

}  // namespace

Eigen::Vector3d PixelRayBody(const CameraIntrinsics& in, double u, double v) {
  const double cx = 0.5 * (in.width - 1);
  const double cy = 0.5 * (in.height - 1);
  const double un = in.mirror ? (in.width - 1) - u : u;
  // Native sensor frame: x along the optical axis, columns grow to the right (-y), rows grow
  // downwards (-z).
  const Eigen::Vector3d native(1.0, -(un - cx) / in.fx(), -(v - cy) / in.fy());
  return SensorRotation(in.rotation_deg) * native.normalized();
}

bool BodyDirectionToPixel(const CameraIntrinsics& in, const Eigen::Vector3d& dir, double* u,
                          double* v) {
  const Eigen::Vector3d native = SensorRotation(in.rotation_deg).transpose() * dir;
  if (native.x() <= 1e-9) return false;
  const double cx = 0.5 * (in.width - 1);
  const double cy = 0.5 * (in.height - 1);
  const double un = cx - in.fx() * native.y() / native.x();
  *v = cy - in.fy() * native.z() / native.x();
  *u = in.mirror ? (in.width - 1) - un : un;
  return true;
}

double FloorRange(double h_m, const Eigen::Vector3d& ray_base) {
  if (ray_base.z() >= -1e-9) return std::numeric_limits<double>::infinity();
  return h_m / -ray_base.z();
}

double ThesisFloorDistance(double h_m, double pitch_down_rad, double pixel_tilt_down_rad,
                           double pixel_pan_rad) {
  return h_m /
         (std::cos(M_PI / 2.0 - (pitch_down_rad + pixel_tilt_down_rad)) * std::cos(pixel_pan_rad));
}

PixelGeometry ComputePixelGeometry(const CameraIntrinsics& in, const Mount& mount) {
  PixelGeometry g;
  g.width = in.width;
  g.height = in.height;
  g.origin_m = mount.Translation();
  g.ray.create(in.height, in.width);
  g.floor_range_m.create(in.height, in.width);
  g.pixel_pitch_rad = static_cast<float>(
      2.0 * std::atan(0.5 / std::min(in.fx(), in.fy())));  // the larger angle: the smaller f
  const Eigen::Matrix3d r = mount.Rotation();
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const Eigen::Vector3d ray = r * PixelRayBody(in, u, v);
      g.ray(v, u) = cv::Vec3f(static_cast<float>(ray.x()), static_cast<float>(ray.y()),
                              static_cast<float>(ray.z()));
      g.floor_range_m(v, u) = static_cast<float>(FloorRange(mount.z_m, ray));
    }
  }
  return g;
}

}  // namespace tofguard
