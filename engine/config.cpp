#include "engine/config.h"

namespace tofguard::engine {

std::vector<std::string> EngineOptions::DisabledFailSafes() const {
  std::vector<std::string> off;
  if (input.max_invalid_share >= 1.0) {
    off.push_back("engine.max_invalid_share 1: a frame of nothing but invalid pixels is used");
  }
  if (input.max_saturated_share >= 1.0) {
    off.push_back("engine.max_saturated_share 1: saturated frames are never refused");
  }
  if (!input.reject_overlap) {
    off.push_back("engine.reject_overlap false: frames lit by the other camera are used");
  }
  if (input.laser_frozen_min_beams == 0) {
    off.push_back("engine.laser_frozen_min_beams 0: a laser repeating its ranges is not refused");
  }
  if (degraded_speed_factor >= 1.0) {
    off.push_back("engine.degraded_speed_factor 1: one camera out does not slow the robot");
  }
  return off;
}

std::string EngineOptions::Validate() const {
  if (std::string problem = input.Validate(); !problem.empty()) return problem;
  if (max_in_flight < 1 || max_in_flight > 64) {
    return "engine.max_in_flight must be in [1, 64], got " + std::to_string(max_in_flight);
  }
  if (pending_depth < 1 || pending_depth > 64) {
    return "engine.pending_depth must be in [1, 64], got " + std::to_string(pending_depth);
  }
  if (!(degraded_speed_factor >= 0.0 && degraded_speed_factor <= 1.0)) {
    return "engine.degraded_speed_factor must be in [0, 1], got " +
           std::to_string(degraded_speed_factor);
  }
  if (reaction_window_cycles < 1) return "engine.reaction_window_cycles must be at least 1";
  return "";
}

std::string ProcessingOptions::Validate() const {
  for (const std::string& problem :
       {smoothing.Validate(), uncertainty.Validate(), flying_pixels.Validate(), floor.Validate(),
        ransac.Validate(), slope.Validate(), projection.Validate(), temporal.Validate(),
        merge.Validate(), speed.Validate()}) {
    if (!problem.empty()) return problem;
  }
  return "";
}

}  // namespace tofguard::engine
