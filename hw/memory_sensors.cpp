#include "hw/memory_sensors.h"

#include <exception>
#include <utility>

namespace tofguard::hw {

MemoryTofCamera::MemoryTofCamera(const CameraConfig& config, std::vector<TofFrame> frames)
    : config_(config), frames_(std::move(frames)), integration_s_(config.integration_s) {}

bool MemoryTofCamera::Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) {
  if (frames_.empty()) return false;
  const TofFrame& src = frames_[cycle % frames_.size()];
  try {
    // copyTo reallocates only when the destination's size or type differs.
    src.distance_m.copyTo(frame->distance_m);
    src.amplitude.copyTo(frame->amplitude);
    src.intensity.copyTo(frame->intensity);
  } catch (const std::exception&) {
    return false;
  }
  StampFrame(config_.sensor_id, cycle, timing, frame);
  frame->integration_s = src.integration_s;
  frame->flags = (src.flags & ~static_cast<uint32_t>(kFrameExposureOverlap)) |
                 (timing.overlap ? kFrameExposureOverlap : 0u);
  return true;
}

MemoryLaser::MemoryLaser(const LaserConfig& config, std::vector<LaserScan> scans)
    : config_(config), scans_(std::move(scans)) {}

bool MemoryLaser::Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) {
  if (scans_.empty()) return false;
  const LaserScan& src = scans_[cycle % scans_.size()];
  try {
    scan->ranges_m.assign(src.ranges_m.begin(), src.ranges_m.end());
  } catch (const std::exception&) {
    return false;
  }
  scan->cycle = cycle;
  scan->stamp_ns = stamp_ns;
  scan->angle_min_rad = src.angle_min_rad;
  scan->angle_increment_rad = src.angle_increment_rad;
  scan->range_max_m = src.range_max_m;
  return true;
}

MemoryTruth::MemoryTruth(std::vector<GroundTruth> truths) : truths_(std::move(truths)) {}

void MemoryTruth::Fill(uint64_t cycle, GroundTruth* truth) {
  if (truths_.empty()) {
    truth->valid = false;
    truth->hazard_range_m.clear();
    return;
  }
  const GroundTruth& src = truths_[cycle % truths_.size()];
  truth->valid = src.valid;
  truth->hazard_range_m.assign(src.hazard_range_m.begin(), src.hazard_range_m.end());
}

std::vector<TofFrame> RecordTofFrames(TofCamera& camera, const TriggerChain& chain, int slot,
                                      uint64_t first_cycle, int count) {
  std::vector<TofFrame> frames;
  TofFrame buffer;
  for (int i = 0; i < count; ++i) {
    const uint64_t cycle = first_cycle + i;
    if (!camera.Acquire(cycle, chain.Timing(cycle).camera.at(slot), &buffer)) continue;
    TofFrame copy = buffer;  // the header fields; the images are shared until cloned
    copy.distance_m = buffer.distance_m.clone();
    copy.amplitude = buffer.amplitude.clone();
    copy.intensity = buffer.intensity.clone();
    frames.push_back(std::move(copy));
  }
  return frames;
}

std::vector<LaserScan> RecordLaserScans(LaserScanner& laser, const TriggerChain& chain,
                                        uint64_t first_cycle, int count) {
  std::vector<LaserScan> scans;
  LaserScan buffer;
  for (int i = 0; i < count; ++i) {
    const uint64_t cycle = first_cycle + i;
    if (laser.Acquire(cycle, chain.Timing(cycle).laser_stamp_ns, &buffer)) scans.push_back(buffer);
  }
  return scans;
}

}  // namespace tofguard::hw
