// What the monitor tells about one camera pixel of a snapshot: the raw measurements, the
// values the classification used and where the pixel's point is on the robot. Pure.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "core/robot_model.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::monitor {

struct PixelReadout {
  int camera = 0;
  int u = 0;                   // sensor column
  int v = 0;                   // sensor row
  float distance_m = kNaN;     // raw, as the camera measured (NaN = no reading)
  float smoothed_m = kNaN;     // what the classification used
  float amplitude = kNaN;      // raw sensor units
  float intensity = kNaN;      // raw sensor units
  float dl_m = kNaN;           // range uncertainty (eq. 4.2)
  float floor_range_m = kInf;  // expected distance to the floor along the ray (+inf: never)
  uint8_t pixel_class = 0;     // PixelClass
  // origin + ray * smoothed distance, base frame (robot, REP-103), metres; NaN without one.
  Eigen::Vector3d point_m = Eigen::Vector3d::Constant(kNaN);
};

// Nothing for an invalid snapshot, a camera out of range or (u, v) outside its images.
std::optional<PixelReadout> ReadPixel(const robot::CycleSnapshot& snapshot,
                                      const PixelGeometry& geometry, int camera, int u, int v);

}  // namespace tofguard::monitor
