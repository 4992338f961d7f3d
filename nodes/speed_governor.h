// The maximum safe speed (SPEC §4, thesis eq. 4.1): the speed from which the robot still stops
// within the detection distance s, given its reaction time t_r and braking deceleration a:
//   v = -t_r a + sqrt((t_r a)^2 + 2 a s),
// the stopping-distance quadratic v t_r + v^2 / (2 a) = s solved for v. Pure.
#pragma once

#include <string>

#include "core/options.h"

namespace tofguard::nodes {

struct SpeedGovernorOptions {
  // Distance at which an obstacle is reliably detected (thesis 5.3: 0.25 m for small objects,
  // 0.5 m for 15 cm ones).
  double detection_distance_m = 0.25;
  double deceleration_mps2 = 0.5;  // braking deceleration (thesis 4.1)

  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Eq. 4.1; 0 for a non-positive distance, +inf never (finite inputs give a finite speed).
double MaxSafeSpeed(double reaction_time_s, double detection_distance_m, double deceleration_mps2);

// The fail-safe limit on `speed_mps` (SPEC §8, docs/safety.md): 0 (stop) when the laser is out
// or every camera is; `degraded_factor` * speed_mps when some camera is out; else speed_mps.
double GovernedSpeed(double speed_mps, int cameras_out, int camera_count, bool laser_out,
                     double degraded_factor);

}  // namespace tofguard::nodes
