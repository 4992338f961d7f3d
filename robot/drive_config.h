// The closed-loop drive's own settings (config/drive.yaml, docs/drive.md): the planner's
// options, the simulated base's motion limits, its odometry's drift and the contact check.
// The robot config (engine/config.h) stays the perception's; this file is the drive's.
#pragma once

#include <string>

#include "core/options.h"
#include "hw/drive_model.h"
#include "planner/cdl_planner.h"

namespace tofguard::robot {

struct DriveConfig {
  planner::PlannerOptions planner;  // acceleration and deceleration: from `motion`
  hw::DriveLimits motion;
  hw::OdometryDrift odometry;
  hw::ContactOptions contact;
  // The processing part of each cycle's latency, as the speed governor reads it
  // (engine::RunSettings::modeled_processing_s): the drive renders slower than real time.
  double processing_s = 0.010;
  // A stop counts as needless when no part of the course is this near the footprint.
  double needless_stop_clearance_m = 0.3;

  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Reads `yaml_text` (`source` names it in errors) over the defaults. Throws ConfigError naming
// file, line and key.
DriveConfig ParseDriveConfig(const std::string& yaml_text, const std::string& source);
// `path` "" = the embedded config/drive.yaml.
DriveConfig LoadDriveConfig(const std::string& path);

}  // namespace tofguard::robot
