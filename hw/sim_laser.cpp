#include "hw/sim_laser.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include "hw/counter_noise.h"

namespace tofguard::hw {

Eigen::Vector3d LaserOrigin(const LaserConfig& laser) { return laser.mount.Translation(); }

Eigen::Vector3d LaserBeamDirection(const LaserConfig& laser, int beam) {
  const double angle = laser.mount.yaw_rad + laser.BeamAngle(beam);
  return {std::cos(angle), std::sin(angle), 0.0};
}

SimLaser::SimLaser(const LaserConfig& config, std::shared_ptr<const Scene> scene)
    : config_(config), scene_(std::move(scene)) {
  if (!scene_) throw std::invalid_argument("SimLaser: no scene");
  if (config_.beams < 1 || !(config_.max_range_m > 0.0) || !(config_.noise_sd_m >= 0.0)) {
    throw std::invalid_argument("SimLaser: needs beams >= 1, max_range_m > 0, noise_sd_m >= 0");
  }
  // The scene is static, so the exact ranges are too; only the noise changes per cycle.
  exact_range_m_.resize(config_.beams);
  const Eigen::Vector3d origin = LaserOrigin(config_);
  for (int i = 0; i < config_.beams; ++i) {
    const RayHit hit = scene_->Cast(origin, LaserBeamDirection(config_, i), config_.max_range_m);
    exact_range_m_[i] = hit.hit ? hit.range_m : std::numeric_limits<double>::infinity();
  }
}

bool SimLaser::Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) {
  scan->cycle = cycle;
  scan->stamp_ns = stamp_ns;
  scan->angle_min_rad = static_cast<float>(config_.first_angle_rad);
  scan->angle_increment_rad = static_cast<float>(config_.angle_step_rad);
  scan->range_max_m = static_cast<float>(config_.max_range_m);
  try {
    scan->ranges_m.resize(config_.beams);
  } catch (const std::exception&) {
    return false;  // out of memory: no scan
  }
  for (int i = 0; i < config_.beams; ++i) {
    const double exact = exact_range_m_[i];
    if (!std::isfinite(exact)) {
      scan->ranges_m[i] = kInf;
      continue;
    }
    const double noise =
        config_.noise_sd_m * CounterGaussian(config_.seed, NoiseStream::kLaserNoise, cycle, i);
    // A reading cannot come out behind the laser; past the maximum it reads as no return.
    const double r = std::max(0.0, exact + noise);
    scan->ranges_m[i] = r <= config_.max_range_m ? static_cast<float>(r) : kInf;
  }
  return true;
}

}  // namespace tofguard::hw
