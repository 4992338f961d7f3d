#include "hw/drive_model.h"

#include <algorithm>
#include <cmath>

#include "hw/counter_noise.h"

namespace tofguard::hw {

namespace {

// Moves `current` toward `target` by at most `up` (away from 0) or `down` (toward 0) per step.
double Approach(double current, double target, double up, double down) {
  const bool slowing = std::abs(target) < std::abs(current) || target * current < 0.0;
  const double step = slowing ? down : up;
  return current + std::clamp(target - current, -step, step);
}

// The pose after driving ds with the turn dyaw along a circular arc.
Pose2 AlongArc(const Pose2& p, double ds, double dyaw) {
  double dx = ds, dy = 0.0;
  if (std::abs(dyaw) > 1e-12) {
    const double r = ds / dyaw;
    dx = r * std::sin(dyaw);
    dy = r * (1.0 - std::cos(dyaw));
  }
  return Compose(p, Pose2{dx, dy, dyaw});
}

}  // namespace

Pose2 Compose(const Pose2& pose, const Pose2& local) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return Pose2{pose.x_m + c * local.x_m - s * local.y_m, pose.y_m + s * local.x_m + c * local.y_m,
               std::remainder(pose.yaw_rad + local.yaw_rad, 2.0 * M_PI)};
}

Pose2 Relative(const Pose2& pose, const Pose2& world) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const double dx = world.x_m - pose.x_m, dy = world.y_m - pose.y_m;
  return Pose2{c * dx + s * dy, -s * dx + c * dy,
               std::remainder(world.yaw_rad - pose.yaw_rad, 2.0 * M_PI)};
}

DiffDrive::DiffDrive(const Pose2& start, const DriveLimits& limits)
    : pose_(start), limits_(limits) {}

void DiffDrive::Step(double v_cmd, double w_cmd, double dt, double* ds_out, double* dyaw_out) {
  const double v0 = v_, w0 = w_;
  v_ = Approach(v_, v_cmd, limits_.acceleration_mps2 * dt, limits_.deceleration_mps2 * dt);
  w_ = Approach(w_, w_cmd, limits_.yaw_acceleration_radps2 * dt,
                limits_.yaw_acceleration_radps2 * dt);
  const double ds = 0.5 * (v0 + v_) * dt;
  const double dyaw = 0.5 * (w0 + w_) * dt;
  pose_ = AlongArc(pose_, ds, dyaw);
  if (ds_out != nullptr) *ds_out = ds;
  if (dyaw_out != nullptr) *dyaw_out = dyaw;
}

WheelOdometry::WheelOdometry(const Pose2& start, const OdometryDrift& drift)
    : pose_(start), drift_(drift) {}

void WheelOdometry::Update(double ds, double dyaw) {
  const double read = ds * (1.0 + drift_.scale_error);
  const double noise = drift_.heading_noise_rad_per_m * std::sqrt(std::abs(ds)) *
                       CounterGaussian(drift_.seed, NoiseStream::kOdometry, step_++, 0);
  pose_ = AlongArc(pose_, read, dyaw + noise);
  distance_m_ += std::abs(read);
}

Contact FootprintContact(const Scene& scene, const Pose2& pose, const Footprint& f,
                         const ContactOptions& o) {
  Contact c;
  const int nx = std::max(1, static_cast<int>(std::ceil((f.front_m + f.rear_m) / o.grid_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil(2.0 * f.half_width_m / o.grid_m)));
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const Pose2 local{-f.rear_m + (f.front_m + f.rear_m) * i / nx,
                        -f.half_width_m + 2.0 * f.half_width_m * j / ny, 0.0};
      const Pose2 p = Compose(pose, local);
      const double h = scene.HazardHeightAt(p.x_m, p.y_m);
      if (h >= o.clearance_m) return Contact{true, false, p.x_m, p.y_m, h};
    }
  }
  const Pose2 supports[] = {{0.0, 0.5 * o.track_m, 0.0},
                            {0.0, -0.5 * o.track_m, 0.0},
                            {f.front_m, 0.0, 0.0},
                            {-f.rear_m, 0.0, 0.0}};
  for (const Pose2& local : supports) {
    const Pose2 p = Compose(pose, local);
    const double g = scene.GroundHeightAt(p.x_m, p.y_m);
    if (g <= -o.wheel_drop_m) return Contact{true, true, p.x_m, p.y_m, g};
  }
  return c;
}

}  // namespace tofguard::hw
