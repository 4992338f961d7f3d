// Merge of the laser scan and the cameras' nearest obstacles into the virtual laser scan
// (SPEC §3 step 7, thesis Fig. 4.23). Pure, thread-safe.
#pragma once

#include <span>
#include <string>

#include "core/options.h"
#include "core/types.h"

namespace tofguard::nodes {

struct MergeOptions {
  // Range reported for a beam the laser could not measure (NaN): blocked at the near edge of
  // the laser's view, never free, because planners read NaN as free space (SPEC §8).
  double laser_blocked_range_m = 0.05;

  // Positive, because 0 is no range (REP-117) and many consumers drop it; at most 1 m, because
  // this is meant to be the near edge of the laser's view.
  static constexpr double kMinBlockedRange = 0.01;
  static constexpr double kMaxBlockedRange = 1.0;
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Fills *out (vectors resized to the laser's beam count, buffers reused): laser_range_m as
// scanned (NaN kept), tof_range_m / tof_sensor the nearest camera entry per beam over `cameras`
// (+inf / -1 if none; between cameras a tie goes to the earlier one), range_m the smaller of the
// two with source the winner:
//   - a laser beam that is no measurement (IsInvalidLaserRange: NaN, negative, beyond
//     range_max_m) counts as laser_blocked_range_m, source kLaser;
//   - the camera wins only if strictly nearer (ties go to the laser), source
//   CameraSource(sensor_id)
//     by its CameraResult::sensor_id;
//   - laser +inf and no camera entry: range_m +inf, source kNone;
//   - degraded 1 for such a laser beam and for every beam a camera with source_failed reports
//     (finite beam_range_m: its blocked placeholder), else 0; degraded_any if any is 1.
// Copies cycle, stamp and beam layout from the laser scan. Every CameraResult must be non-null,
// have a sensor_id below kMaxCameras (what BeamSource can name) and a beam_range_m of the laser's
// beam count (CV_Assert, throws cv::Exception otherwise).
void MergeScan(const LaserScan& laser, std::span<const CameraResult* const> cameras,
               const MergeOptions& options, VirtualScan* out);

}  // namespace tofguard::nodes
