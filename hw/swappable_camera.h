// A simulated camera whose SimTofCamera is replaced between frames (a robot that moves through
// a static scene: SimTofCamera computes its optical paths once per scene and mount). The
// driver settings the engine made are kept and applied to each new camera. Not thread-safe.
#pragma once

#include <memory>
#include <optional>

#include "hw/sim_camera.h"

namespace tofguard::hw {

class SwappableCamera : public TofCamera {
 public:
  // `config` is what the engine sees (the camera on the robot).
  explicit SwappableCamera(const CameraConfig& config) : config_(config) {}
  const CameraConfig& config() const override { return config_; }
  void SetIntegrationTime(double seconds) override {
    integration_s_ = seconds;
    if (camera_) camera_->SetIntegrationTime(seconds);
  }
  void SetFrameRate(double hz) override {
    rate_hz_ = hz;
    if (camera_) camera_->SetFrameRate(hz);
  }
  void SetTriggerMode(TriggerMode mode) override {
    mode_ = mode;
    if (camera_) camera_->SetTriggerMode(mode);
  }
  // No frame before the first Swap().
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override {
    return camera_ && camera_->Acquire(cycle, timing, frame);
  }
  // From the next frame on, `camera` delivers, with the settings made so far.
  void Swap(std::unique_ptr<SimTofCamera> camera) {
    camera_ = std::move(camera);
    if (integration_s_ > 0) camera_->SetIntegrationTime(integration_s_);
    if (rate_hz_ > 0) camera_->SetFrameRate(rate_hz_);
    if (mode_) camera_->SetTriggerMode(*mode_);
  }
  bool has_camera() const { return camera_ != nullptr; }

 private:
  CameraConfig config_;
  std::unique_ptr<SimTofCamera> camera_;
  double integration_s_ = 0.0;
  double rate_hz_ = 0.0;
  std::optional<TriggerMode> mode_;
};

}  // namespace tofguard::hw
