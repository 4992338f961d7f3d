// The robot's sensors as configured: camera intrinsics and mounts, the laser, and the
// per-pixel geometry derived from them once per camera and mount.
//
// Frames (REP-103): base frame on the floor between the wheels, x forward, y left, z up.
// A camera's body frame has x along the optical axis, y left and z up in the image of an
// unrotated, unmirrored sensor; its mount rotates body into base as
// R = Rz(yaw) * Ry(pitch) * Rx(roll). Positive pitch tilts the optical axis down, as the
// thesis's beta_C (SPEC §8).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/options.h"

namespace tofguard {

struct Mount {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  // positive = looking down
  double roll_rad = 0.0;

  Eigen::Matrix3d Rotation() const;
  Eigen::Vector3d Translation() const { return {x_m, y_m, z_m}; }
  // Maps a point from the mounted frame into the base frame.
  Eigen::Isometry3d BaseFromSensor() const;
  // x, y, z are required; `planar` (a laser) has no pitch or roll.
  void Describe(OptionVisitor& v, bool planar);
};

struct CameraIntrinsics {
  int width = 64;                                            // columns as delivered
  int height = 48;                                           // rows as delivered
  double fov_h_rad = 40.0 * 3.14159265358979323846 / 180.0;  // across the sensor's columns
  double fov_v_rad = 30.0 * 3.14159265358979323846 / 180.0;  // across the sensor's rows
  int rotation_deg = 0;  // 0, 90, 180 or 270: the sensor turned about its optical axis
  bool mirror = false;   // the SDK delivers the image mirrored left-right
  // A calibrated pinhole instead of the fields of view (a driver's CameraInfo K): focal lengths
  // in pixels (0 = from fov_*) and the principal point (-1 = the image centre, (size - 1) / 2).
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = -1.0;
  double cy_px = -1.0;
  // Lens distortion, OpenCV's / ROS's plumb_bob: k1, k2, p1, p2, k3 (all 0: none).
  std::array<double, 5> distortion{};

  // Pinhole focal lengths and principal point in pixels.
  double fx() const;
  double fy() const;
  double cx() const { return cx_px >= 0.0 ? cx_px : 0.5 * (width - 1); }
  double cy() const { return cy_px >= 0.0 ? cy_px : 0.5 * (height - 1); }
  bool distorted() const;
  void Describe(OptionVisitor& v);
};

struct CameraConfig {
  std::string name;
  int sensor_id = 0;
  CameraIntrinsics intrinsics;
  Mount mount;
  double integration_s = 450e-6;  // per phase image
  double modulation_hz = 20e6;
  uint64_t seed = 1;  // fixed-pattern and noise stream of this simulated camera
  // The minimum object height (docs/method.md, "Minimum object height"): an object lower than
  // this above the floor, or a drop shallower, is floor; a higher one is an obstacle wherever
  // the pixel's calibrated noise allows (floor.noise_sigmas can only widen it). Every floor
  // method honours it through its own floor reference. 0 = floor.threshold's relative window
  // (a fixed height too: threshold x the camera's height above the floor).
  double min_object_height_m = 0.0;

  void Describe(OptionVisitor& v);
};

struct LaserConfig {
  std::string name = "laser";
  Mount mount;  // only x, y, z and yaw are used: the scan plane is horizontal
  double first_angle_rad = -3.14159265358979323846 / 2.0;
  double angle_step_rad = 0.5 * 3.14159265358979323846 / 180.0;
  int beams = 361;
  double max_range_m = 8.0;
  double noise_sd_m = 0.01;
  uint64_t seed = 7;

  double BeamAngle(int i) const { return first_angle_rad + i * angle_step_rad; }
  void Describe(OptionVisitor& v);
};

// The robot's outline in the base frame, for the blind-spot and blocked-sector logic and the
// monitor.
struct Footprint {
  double front_m = 0.25;
  double rear_m = 0.25;
  double half_width_m = 0.19;

  void Describe(OptionVisitor& v);
};

// Unit ray of pixel (u, v) in the camera body frame; u, v may be fractional (sub-pixel
// samples), with pixel centres at integers.
Eigen::Vector3d PixelRayBody(const CameraIntrinsics& in, double u, double v);

// Inverse of PixelRayBody: the pixel position a body-frame direction falls on. Returns false
// for directions behind the camera.
bool BodyDirectionToPixel(const CameraIntrinsics& in, const Eigen::Vector3d& dir, double* u,
                          double* v);

// Everything about a camera's pixels that does not change from frame to frame.
struct PixelGeometry {
  int width = 0;
  int height = 0;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  // optical centre, base frame
  cv::Mat_<cv::Vec3f> ray;                             // unit ray per pixel, base frame
  cv::Mat_<float> azimuth_rad;    // each ray's bearing in the base frame, atan2(y, x) of `ray`
  cv::Mat_<float> floor_range_m;  // range along the ray to the z = 0 floor, +inf if never
  // Angular size of one pixel, the larger of its two axes, for the beam footprint of a
  // projected point (0 = a point). That of the central pixel, 2 atan(1 / (2 f)), the largest in
  // a pinhole image: fov / width, the average, is 4 % smaller at 40 deg and would leave gaps
  // between the footprints of neighbouring pixels near the image centre.
  float pixel_pitch_rad = 0.0f;
  // The horizontal distance from the optical centre's foot point to the nearest floor point
  // any pixel sees (0 if none): the robot stands on flat floor at least that far.
  float nearest_floor_m = 0.0f;
};

PixelGeometry ComputePixelGeometry(const CameraIntrinsics& in, const Mount& mount);

// Range to the floor along a ray from height h_m: h / (-ray_z), +inf if the ray does not
// descend. For a pixel on the optical axis this is eq. 4.4, h_C / cos(90 deg - beta_C).
double FloorRange(double h_m, const Eigen::Vector3d& ray_base);

// Thesis eq. 4.4, d_T = h_C / (cos(90deg - depression) * cos(alpha_P)), where the ray's
// depression below the horizon is the camera's downward pitch plus the pixel's downward tilt
// beta_P from the optical axis (the thesis writes the tilts with opposite signs), and alpha_P
// is the pixel's pan. An approximation off the axes; FloorRange is exact.
double ThesisFloorDistance(double h_m, double pitch_down_rad, double pixel_tilt_down_rad,
                           double pixel_pan_rad);

}  // namespace tofguard
