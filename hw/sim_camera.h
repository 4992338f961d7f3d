// A simulated PMD[vision] O3 class time-of-flight camera looking at a Scene.
//
// Per pixel, samples_per_pixel^2 sub-rays (fixed at construction from the camera's intrinsics
// and mount, base frame) are cast into the scene. Each return is a phasor of amplitude a_i
// (SimOptions: reflectivity * cos(incidence) / d^2, linear in the integration time) and phase
// phi_i = 4 pi f_mod d_i / c; the pixel measures their sum S, as a continuous-wave ToF pixel
// does:
//   distance_m = arg(S) wrapped to [0, 2 pi) * L / (2 pi)   (L = c / (2 f_mod) = 7.49 m at
//                                                           20 MHz: ranges beyond L wrap)
//   amplitude  = |S|            intensity = sum a_i + ambient
// so a pixel on a depth edge reads between the two depths (a mixed pixel). Shot noise is
// Gaussian I/Q noise on S with the sd that makes the range sd noise_scale * dL (eq. 4.2) for
// small noise; it is a pure function of (config.seed, cycle, pixel), so frames do not depend on
// call order or threads. A pixel with no return (every sub-ray misses within max_range_m or
// meets a black surface) reads NaN, amplitude 0, intensity = ambient.
//
// Not modelled yet (later work, each an additive term in Acquire's per-pixel loop): exposure
// interference between the cameras, light scattering, multipath, wiggling and amplitude-
// dependent errors, saturation. Fixed-pattern noise is a per-pixel offset (off by default).
//
// Not thread-safe (one Acquire at a time, as TofCamera says); the scene is shared read-only.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hw/scene.h"
#include "hw/sensors.h"
#include "hw/sim_options.h"

namespace tofguard::hw {

// PMD O3 limits (SPEC §2).
inline constexpr double kMaxIntegrationTime_s = 5000e-6;
inline constexpr double kMaxTofFrameRate_hz = 25.0;

class SimTofCamera : public TofCamera {
 public:
  // Throws std::invalid_argument for a null scene, invalid options or an integration time
  // outside (0, 5000 us].
  SimTofCamera(const CameraConfig& config, std::shared_ptr<const Scene> scene,
               const SimOptions& options);

  const CameraConfig& config() const override { return config_; }
  // Throws std::invalid_argument outside (0, 5000 us]; applies from the next frame.
  void SetIntegrationTime(double seconds) override;
  // Throws std::invalid_argument outside (0, 25 Hz]. Stored only: the trigger chain, not the
  // camera, decides when frames are taken.
  void SetFrameRate(double hz) override;
  void SetTriggerMode(TriggerMode mode) override { trigger_mode_ = mode; }
  // Renders the frame of `cycle` into *frame: images are created once (64 x 48 CV_32F) and
  // reused; timestamps are copied from `timing`; kFrameExposureOverlap is set when
  // timing.overlap. Never throws; returns false only if the images could not be allocated.
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;

  double integration_s() const { return integration_s_; }
  double frame_rate_hz() const { return frame_rate_hz_; }
  TriggerMode trigger_mode() const { return trigger_mode_; }
  double unambiguous_range_m() const { return unambiguous_range_m_; }
  const SimOptions& options() const { return options_; }

 private:
  CameraConfig config_;
  std::shared_ptr<const Scene> scene_;
  SimOptions options_;
  double integration_s_;
  double frame_rate_hz_ = 10.0;
  TriggerMode trigger_mode_ = TriggerMode::kChained;
  double unambiguous_range_m_;
  int width_;
  int height_;
  int sub_rays_per_pixel_;
  Eigen::Vector3d origin_m_;               // optical centre, base frame
  std::vector<Eigen::Vector3d> sub_rays_;  // unit, base frame; pixel (u, v) owns the run at
                                           // (v * width + u) * sub_rays_per_pixel_
  cv::Mat_<float> fixed_offset_m_;         // per-pixel constant range offset
};

}  // namespace tofguard::hw
