#include "core/robot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>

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

double CameraIntrinsics::fx() const {
  return fx_px > 0.0 ? fx_px : 0.5 * width / std::tan(0.5 * fov_h_rad);
}
double CameraIntrinsics::fy() const {
  return fy_px > 0.0 ? fy_px : 0.5 * height / std::tan(0.5 * fov_v_rad);
}
bool CameraIntrinsics::distorted() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

namespace {

// Rotation of the sensor about its own optical axis (portrait mounting).
Eigen::Matrix3d SensorRotation(int rotation_deg) {
  return Eigen::AngleAxisd(rotation_deg * M_PI / 180.0, Eigen::Vector3d::UnitX())
      .toRotationMatrix();
}

}  // namespace

Eigen::Vector3d PixelRayBody(const CameraIntrinsics& in, double u, double v) {
  const double un = in.mirror ? (in.width - 1) - u : u;
  // Normalised image coordinates (x right, y down, per unit of depth), undistorted.
  double xn = (un - in.cx()) / in.fx();
  double yn = (v - in.cy()) / in.fy();
  if (in.distorted()) {
    const cv::Matx33d k(in.fx(), 0.0, in.cx(), 0.0, in.fy(), in.cy(), 0.0, 0.0, 1.0);
    const cv::Vec<double, 5> d(in.distortion.data());
    std::vector<cv::Point2d> pixel{{un, v}}, ideal;
    cv::undistortPoints(pixel, ideal, k, d);
    xn = ideal[0].x;
    yn = ideal[0].y;
  }
  // Native sensor frame: x along the optical axis, columns grow to the right (-y), rows grow
  // downwards (-z).
  const Eigen::Vector3d native(1.0, -xn, -yn);
  return SensorRotation(in.rotation_deg) * native.normalized();
}

bool BodyDirectionToPixel(const CameraIntrinsics& in, const Eigen::Vector3d& dir, double* u,
                          double* v) {
  const Eigen::Vector3d native = SensorRotation(in.rotation_deg).transpose() * dir;
  if (native.x() <= 1e-9) return false;
  double xn = -native.y() / native.x();
  double yn = -native.z() / native.x();
  if (in.distorted()) {
    const auto& k = in.distortion;  // plumb_bob: radial k1 k2 k3, tangential p1 p2
    const double r2 = xn * xn + yn * yn;
    const double radial = 1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    const double xd = xn * radial + 2.0 * k[2] * xn * yn + k[3] * (r2 + 2.0 * xn * xn);
    const double yd = yn * radial + k[2] * (r2 + 2.0 * yn * yn) + 2.0 * k[3] * xn * yn;
    xn = xd;
    yn = yd;
  }
  const double un = in.cx() + in.fx() * xn;
  *v = in.cy() + in.fy() * yn;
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
  g.azimuth_rad.create(in.height, in.width);
  g.pixel_pitch_rad = static_cast<float>(
      2.0 * std::atan(0.5 / std::min(in.fx(), in.fy())));  // the larger angle: the smaller f
  const Eigen::Matrix3d r = mount.Rotation();
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const Eigen::Vector3d ray = r * PixelRayBody(in, u, v);
      g.ray(v, u) = cv::Vec3f(static_cast<float>(ray.x()), static_cast<float>(ray.y()),
                              static_cast<float>(ray.z()));
      g.floor_range_m(v, u) = static_cast<float>(FloorRange(mount.z_m, ray));
      g.azimuth_rad(v, u) = std::atan2(g.ray(v, u)[1], g.ray(v, u)[0]);
    }
  }
  float nearest = std::numeric_limits<float>::infinity();
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const cv::Vec3f& ray = g.ray(v, u);
      const float s = g.floor_range_m(v, u) * std::sqrt(ray[0] * ray[0] + ray[1] * ray[1]);
      nearest = std::min(nearest, s);  // +inf for a ray above the horizon
    }
  }
  g.nearest_floor_m = std::isfinite(nearest) ? nearest : 0.0f;
  return g;
}

void Mount::Describe(OptionVisitor& v, bool planar) {
  v.Required("x_m");
  v.Number("x_m", x_m, -5.0, 5.0, unit::kMetres, "forward of the base frame's origin");
  v.Required("y_m");
  v.Number("y_m", y_m, -5.0, 5.0, unit::kMetres, "left of the origin");
  v.Required("z_m");
  v.Number("z_m", z_m, 0.0, 5.0, unit::kMetres, "above the floor");
  v.Number("yaw_deg", yaw_rad, -180.0, 180.0, unit::kRadAsDeg, "turned left about z");
  if (planar) return;
  v.Number("pitch_deg", pitch_rad, -90.0, 90.0, unit::kRadAsDeg, "tilted down (positive)");
  v.Number("roll_deg", roll_rad, -180.0, 180.0, unit::kRadAsDeg, "about the optical axis");
}

void CameraIntrinsics::Describe(OptionVisitor& v) {
  v.Int("width", width, 2, 4096, "px", "columns as delivered");
  v.Int("height", height, 2, 4096, "px", "rows as delivered");
  v.Number("fov_h_deg", fov_h_rad, 1.0, 170.0, unit::kRadAsDeg, "field of view across columns");
  v.Number("fov_v_deg", fov_v_rad, 1.0, 170.0, unit::kRadAsDeg, "field of view across rows");
  v.Int("rotation_deg", rotation_deg, 0, 270, "deg", "sensor turned about its axis: 0/90/180/270");
  v.Rule(rotation_deg % 90 == 0, "rotation_deg", "must be 0, 90, 180 or 270");
  v.Flag("mirror", mirror, "the driver delivers the image mirrored left-right");
  v.Number("fx_px", fx_px, 0.0, 1e5, unit::kPixels, "focal length across columns; 0 = from fov_h");
  v.Number("fy_px", fy_px, 0.0, 1e5, unit::kPixels, "focal length across rows; 0 = from fov_v");
  v.Number("cx_px", cx_px, -1.0, 1e5, unit::kPixels, "principal point column; -1 = centre");
  v.Number("cy_px", cy_px, -1.0, 1e5, unit::kPixels, "principal point row; -1 = centre");
  static const char* const kDistortionKeys[] = {"k1", "k2", "p1", "p2", "k3"};
  for (int i = 0; i < 5; ++i) {
    v.Number(kDistortionKeys[i], distortion[i], -100.0, 100.0, unit::kNone,
             "plumb_bob lens distortion (OpenCV, ROS CameraInfo d); 0 = none");
  }
}

void CameraConfig::Describe(OptionVisitor& v) {
  v.Text("name", name, "shown in messages and the monitor; default A, B, C, D");
  intrinsics.Describe(v);
  v.Required("mount");
  v.BeginSection("mount", true);
  mount.Describe(v, false);
  v.EndSection();
  v.Number("integration_us", integration_s, 1.0, 5000.0, unit::kSecAsUs,
           "integration time per phase image");
  v.Number("modulation_mhz", modulation_hz, 1.0, 100.0, unit::kHzAsMHz, "modulation frequency");
  v.Int("seed", seed, 0, 1 << 30, "", "fixed-pattern and noise stream of the simulated camera");
  v.Number("min_object_height_m", min_object_height_m, 0.0, 0.5, unit::kMetres,
           "lower objects and shallower drops are floor; 0 = floor.threshold x camera height");
  // The window it makes must be one floor.threshold allows.
  v.Rule(
      min_object_height_m == 0.0 || (mount.z_m > 0.0 && min_object_height_m >= 0.005 * mount.z_m &&
                                     min_object_height_m <= 0.5 * mount.z_m),
      "min_object_height_m", "must lie within 0.5 % and 50 % of the camera's mount height");
}

void LaserConfig::Describe(OptionVisitor& v) {
  v.Text("name", name, "shown in messages");
  v.Required("mount");
  v.BeginSection("mount", true);
  mount.Describe(v, true);
  v.EndSection();
  v.Number("first_angle_deg", first_angle_rad, -180.0, 180.0, unit::kRadAsDeg,
           "bearing of the first beam");
  v.Number("angle_step_deg", angle_step_rad, 0.01, 10.0, unit::kRadAsDeg, "between beams");
  v.Int("beams", beams, 1, 100000, "", "beams per scan (also the virtual scan's)");
  v.Rule((beams - 1) * angle_step_rad <= 2.0 * 3.14159265358979323846 + 1e-8, "beams",
         "beams * angle_step_deg exceeds 360 deg");
  v.Number("max_range_m", max_range_m, 0.1, 100.0, unit::kMetres, "the laser's range limit");
  v.Number("noise_sd_m", noise_sd_m, 0.0, 1.0, unit::kMetres, "simulated range noise sd");
  v.Int("seed", seed, 0, 1 << 30, "", "noise stream of the simulated laser");
}

void Footprint::Describe(OptionVisitor& v) {
  v.Number("front_m", front_m, 0.0, 5.0, unit::kMetres, "outline ahead of the origin");
  v.Number("rear_m", rear_m, 0.0, 5.0, unit::kMetres, "outline behind the origin");
  v.Number("half_width_m", half_width_m, 0.0, 5.0, unit::kMetres, "outline to each side");
}

}  // namespace tofguard
