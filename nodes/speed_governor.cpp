#include "nodes/speed_governor.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tofguard::nodes {

std::string SpeedGovernorOptions::Validate() const {
  std::ostringstream s;
  if (!(detection_distance_m > 0.0 && detection_distance_m <= 10.0)) {
    s << "speed.detection_distance_m must be in (0, 10], got " << detection_distance_m;
  } else if (!(deceleration_mps2 > 0.0 && deceleration_mps2 <= 20.0)) {
    s << "speed.deceleration_mps2 must be in (0, 20], got " << deceleration_mps2;
  }
  return s.str();
}

double MaxSafeSpeed(double reaction_time_s, double detection_distance_m, double deceleration_mps2) {
  if (!(detection_distance_m > 0.0) || !(deceleration_mps2 > 0.0)) return 0.0;
  const double ta = std::max(0.0, reaction_time_s) * deceleration_mps2;
  return -ta + std::sqrt(ta * ta + 2.0 * deceleration_mps2 * detection_distance_m);
}

double GovernedSpeed(double speed_mps, int cameras_out, int camera_count, bool laser_out,
                     double degraded_factor) {
  if (laser_out || cameras_out >= camera_count) return 0.0;
  if (cameras_out > 0) return std::clamp(degraded_factor, 0.0, 1.0) * speed_mps;
  return speed_mps;
}

}  // namespace tofguard::nodes
