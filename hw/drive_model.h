// The simulated robot's motion for the closed-loop drive (docs/drive.md): a differential drive
// that follows commanded (v, w) within its acceleration limits, its wheel odometry with drift,
// and the contact check of its footprint against a course's objects and drops. The simulator's
// side: it knows the truth; the planner (planner/) never sees it. Deterministic (the drift is
// a pure function of seed and step). Not thread-safe.
#pragma once

#include <cstdint>
#include <string>

#include "core/robot_model.h"
#include "hw/scene.h"

namespace tofguard::hw {

// A pose on the floor plane: x, y in metres, yaw counter-clockwise (REP 103).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// `local` (in the frame of `pose`) in the frame `pose` is given in.
Pose2 Compose(const Pose2& pose, const Pose2& local);
// `world` in the frame of `pose`.
Pose2 Relative(const Pose2& pose, const Pose2& world);

struct DriveLimits {
  double acceleration_mps2 = 0.5;
  double deceleration_mps2 = 0.5;
  double yaw_acceleration_radps2 = 3.0;
};

class DiffDrive {
 public:
  DiffDrive(const Pose2& start, const DriveLimits& limits);
  // Moves `dt_s` toward the commanded speeds, each changed at most by its limit, along the arc
  // of the mean speeds (exact for constant v and w). Returns the travel and the turn this step.
  void Step(double v_cmd_mps, double w_cmd_radps, double dt_s, double* ds_m = nullptr,
            double* dyaw_rad = nullptr);
  const Pose2& pose() const { return pose_; }
  double v_mps() const { return v_; }
  double w_radps() const { return w_; }

 private:
  Pose2 pose_;
  DriveLimits limits_;
  double v_ = 0.0;
  double w_ = 0.0;
};

// Wheel odometry's errors: a wheel-radius scale error and a random heading error that grows
// with the square root of the distance driven (encoder slip on a real floor).
struct OdometryDrift {
  double scale_error = 0.01;              // distance read 1 % long
  double heading_noise_rad_per_m = 0.01;  // standard deviation per sqrt(metre)
  uint64_t seed = 1;
};

class WheelOdometry {
 public:
  WheelOdometry(const Pose2& start, const OdometryDrift& drift);
  // Integrates one step of true travel `ds_m` and turn `dyaw_rad`, with the drift's errors.
  void Update(double ds_m, double dyaw_rad);
  const Pose2& pose() const { return pose_; }
  double distance_m() const { return distance_m_; }

 private:
  Pose2 pose_;
  OdometryDrift drift_;
  uint64_t step_ = 0;
  double distance_m_ = 0.0;
};

struct Contact {
  bool any = false;
  bool drop = false;  // a wheel over a drop (else an object touched)
  double x_m = 0.0;   // where, in the scene's frame
  double y_m = 0.0;
  double height_m = 0.0;  // of what was touched, or the ground under the wheel (< 0)
};

struct ContactOptions {
  // Objects lower than this are driven over (the ground truth's minimum hazard height).
  double clearance_m = 0.03;
  // A wheel whose ground is lower than this drops.
  double wheel_drop_m = 0.02;
  double track_m = 0.32;  // wheels at (0, +/- track / 2) in the robot frame
  double grid_m = 0.01;   // the footprint is sampled on this grid
};

// Whether the footprint at `pose` overlaps an object at least clearance_m high, or one of the
// two wheels (or the front or rear edge's middle, where a caster runs) stands over a drop deeper
// than wheel_drop_m. The first contact found, objects before drops.
Contact FootprintContact(const Scene& scene, const Pose2& pose, const Footprint& footprint,
                         const ContactOptions& options = {});

}  // namespace tofguard::hw
