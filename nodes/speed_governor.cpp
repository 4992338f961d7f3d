#include "nodes/speed_governor.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tofguard::nodes {

void SpeedGovernorOptions::Describe(OptionVisitor& v) {
  v.Number("detection_distance_m", detection_distance_m, 0.01, 10.0, unit::kMetres,
           "distance at which an obstacle is reliably detected (thesis 5.3)");
  v.Number("deceleration_mps2", deceleration_mps2, 0.01, 20.0, unit::kMps2,
           "braking deceleration (thesis 4.1)");
}

std::string SpeedGovernorOptions::Validate() const { return ValidateOptions(*this, "speed"); }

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
