// Merge of the laser scan and the cameras' nearest obstacles into the virtual laser scan
// (SPEC §3 step 7, thesis Fig. 4.23). Pure, thread-safe.
#pragma once

#include <span>
#include <string>

#include "engine/types.h"

namespace tofguard::nodes {

struct MergeOptions {
  // Range reported for a beam the laser could not measure (NaN): blocked at the near edge of
  // the laser's view, never free, because planners read NaN as free space (SPEC §8).
  double laser_blocked_range_m = 0.05;

  std::string Validate() const;
};

// Fills *out (vectors resized to the laser's beam count, buffers reused): laser_range_m as
// scanned, tof_range_m / tof_sensor the nearest camera entry per beam over `cameras`, range_m the
// smaller of the two with source the winner (a NaN laser beam counts as laser_blocked_range_m;
// ties go to the laser). Copies cycle, stamp and beam layout from the laser scan. Every
// CameraResult::beam_range_m must have the laser's beam count.
void MergeScan(const LaserScan& laser, std::span<const CameraResult* const> cameras,
               const MergeOptions& options, VirtualScan* out);

}  // namespace tofguard::nodes
