// A simulated horizontal 2D laser scanner (SICK class, SPEC §2): LaserConfig.beams beams from
// first_angle_rad in steps of angle_step_rad (361 from -90 to +90 deg by default), cast in the
// horizontal plane at the laser's mount height, so it misses everything lower (a 15 cm box
// under a 30 cm scan plane). Each reading is the exact range plus Gaussian noise of
// noise_sd_m, a pure function of (seed, cycle, beam); +inf when nothing is hit within
// max_range_m (REP-117). Not thread-safe; the scene is shared read-only.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hw/scene.h"
#include "hw/sensors.h"

namespace tofguard::hw {

class SimLaser : public LaserScanner {
 public:
  // Throws std::invalid_argument for a null scene or a config without beams or range.
  SimLaser(const LaserConfig& config, std::shared_ptr<const Scene> scene);

  const LaserConfig& config() const override { return config_; }
  // Fills *scan; ranges_m is sized once and reused. Never throws.
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override;

  // The noise-free range of every beam (+inf = no return): what the scan would read without
  // noise, for ground truth.
  const std::vector<double>& exact_range_m() const { return exact_range_m_; }

 private:
  LaserConfig config_;
  std::shared_ptr<const Scene> scene_;
  std::vector<double> exact_range_m_;  // the robot and scene are static: cast once
};

// The base-frame origin and unit direction of beam i of a horizontal laser.
Eigen::Vector3d LaserOrigin(const LaserConfig& laser);
Eigen::Vector3d LaserBeamDirection(const LaserConfig& laser, int beam);

}  // namespace tofguard::hw
