// In-memory replay twins of the sensors: they serve pre-rendered frames, scans and truths in a
// loop (item cycle % n), so the throughput benchmark measures the engine, not the simulator.
// Acquire copies into the caller's buffers (copyTo / assign into existing storage: no
// allocation once they are sized) and stamps the copy with the requested cycle and timing.
// Not thread-safe (as the interfaces say); the recorded items are never modified.
#pragma once

#include <cstdint>
#include <vector>

#include "hw/sensors.h"
#include "hw/trigger_chain.h"

namespace tofguard::hw {

class MemoryTofCamera : public TofCamera {
 public:
  // An empty `frames` makes a camera that never delivers (Acquire returns false).
  MemoryTofCamera(const CameraConfig& config, std::vector<TofFrame> frames);

  const CameraConfig& config() const override { return config_; }
  // Stored only: the recording cannot be re-exposed.
  void SetIntegrationTime(double seconds) override { integration_s_ = seconds; }
  void SetFrameRate(double hz) override { frame_rate_hz_ = hz; }
  void SetTriggerMode(TriggerMode mode) override { trigger_mode_ = mode; }
  // Copies frames[cycle % n]'s images and flags into *frame; sensor_id from the config, cycle
  // and timestamps from the call, kFrameExposureOverlap from timing.overlap. Never throws.
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;

  size_t size() const { return frames_.size(); }
  double frame_rate_hz() const { return frame_rate_hz_; }
  TriggerMode trigger_mode() const { return trigger_mode_; }

 private:
  CameraConfig config_;
  std::vector<TofFrame> frames_;
  double integration_s_;
  double frame_rate_hz_ = 10.0;
  TriggerMode trigger_mode_ = TriggerMode::kChained;
};

class MemoryLaser : public LaserScanner {
 public:
  MemoryLaser(const LaserConfig& config, std::vector<LaserScan> scans);

  const LaserConfig& config() const override { return config_; }
  // Copies scans[cycle % n] into *scan, stamped with cycle and stamp_ns. Never throws.
  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override;

 private:
  LaserConfig config_;
  std::vector<LaserScan> scans_;
};

class MemoryTruth : public TruthSource {
 public:
  // An empty `truths` fills invalid (valid = false) truth.
  explicit MemoryTruth(std::vector<GroundTruth> truths);
  void Fill(uint64_t cycle, GroundTruth* truth) override;

 private:
  std::vector<GroundTruth> truths_;
};

// Renders `count` frames of cycles first_cycle, first_cycle + 1, ... from `camera`, which is
// slot `slot` (0 = A, 1 = B) of `chain`, each a deep copy (the camera reuses its buffers).
std::vector<TofFrame> RecordTofFrames(TofCamera& camera, const TriggerChain& chain, int slot,
                                      uint64_t first_cycle, int count);
// Likewise for a laser, stamped with the chain's laser stamps.
std::vector<LaserScan> RecordLaserScans(LaserScanner& laser, const TriggerChain& chain,
                                        uint64_t first_cycle, int count);

}  // namespace tofguard::hw
