#include "nodes/merge.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

BeamSource SourceOf(int sensor_id) { return CameraSource(sensor_id); }

}  // namespace

void MergeOptions::Describe(OptionVisitor& v) {
  v.Number("laser_blocked_range_m", laser_blocked_range_m, kMinBlockedRange, kMaxBlockedRange,
           unit::kMetres, "range reported where the laser measured nothing (never free)");
}

std::string MergeOptions::Validate() const { return ValidateOptions(*this, "merge"); }

void MergeScan(const LaserScan& laser, std::span<const CameraResult* const> cameras,
               const MergeOptions& options, VirtualScan* out) {
  const size_t n = laser.ranges_m.size();
  for (const CameraResult* camera : cameras) {
    CV_Assert(camera != nullptr && camera->beam_range_m.size() == n && camera->sensor_id >= 0 &&
              camera->sensor_id < kMaxCameras);
  }
  out->cycle = laser.cycle;
  out->stamp_ns = laser.stamp_ns;
  out->angle_min_rad = laser.angle_min_rad;
  out->angle_increment_rad = laser.angle_increment_rad;
  out->range_max_m = laser.range_max_m;
  // resize() keeps the buffers of the previous cycle when the beam count is unchanged.
  out->laser_range_m.resize(n);
  out->tof_range_m.resize(n);
  out->tof_sensor.resize(n);
  out->range_m.resize(n);
  out->source.resize(n);
  out->degraded.resize(n);
  out->remembered.assign(n, uint8_t{0});

  // Nearest camera entry per beam; on a tie the earlier camera in `cameras` keeps the beam.
  // A NaN entry never compares nearer, so it is ignored.
  std::fill(out->tof_range_m.begin(), out->tof_range_m.end(), kInfinity);
  std::fill(out->tof_sensor.begin(), out->tof_sensor.end(), int8_t{-1});
  for (const CameraResult* camera : cameras) {
    const float* range = camera->beam_range_m.data();
    const int8_t id = static_cast<int8_t>(camera->sensor_id);
    for (size_t i = 0; i < n; ++i) {
      if (range[i] < out->tof_range_m[i]) {
        out->tof_range_m[i] = range[i];
        out->tof_sensor[i] = id;
      }
    }
  }

  // A beam in the view of a camera that is out may be its blocked placeholder: degraded.
  std::fill(out->degraded.begin(), out->degraded.end(), uint8_t{0});
  for (const CameraResult* camera : cameras) {
    if (!camera->source_failed) continue;
    const float* range = camera->beam_range_m.data();
    for (size_t i = 0; i < n; ++i) {
      if (range[i] < kInfinity) out->degraded[i] = 1;
    }
  }

  const float blocked_m = static_cast<float>(options.laser_blocked_range_m);
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    const float scanned = laser.ranges_m[i];
    const bool invalid = IsInvalidLaserRange(scanned, laser.range_max_m);
    if (invalid) out->degraded[i] = 1;
    any = any || out->degraded[i] != 0;
    out->laser_range_m[i] = scanned;
    // A beam the laser could not measure is blocked, never free: planners read NaN as free
    // space (SPEC §8). Its source stays the laser, so the monitor can tell why it is blocked.
    const float laser_m = invalid ? blocked_m : scanned;
    const float tof_m = out->tof_range_m[i];
    if (tof_m < laser_m) {  // strictly nearer: ties go to the laser
      out->range_m[i] = tof_m;
      out->source[i] = SourceOf(out->tof_sensor[i]);
    } else {
      out->range_m[i] = laser_m;
      out->source[i] = laser_m < kInfinity ? BeamSource::kLaser : BeamSource::kNone;
    }
  }
  out->degraded_any = any;
}

}  // namespace tofguard::nodes
