// A simulated PMD[vision] O3 class time-of-flight camera looking at a Scene.
//
// A pixel reports the phase (distance, wrapping beyond L = 7.49 m) and the length (amplitude)
// of the phasor sum of every path by which the camera's light got back into it. Every error the
// thesis saw is a term of that sum (mixed pixels, see-through and mirroring materials,
// multipath, light scattering, interference) or of the systematic error, plus eq. 4.2's shot
// noise, each with its SimOptions switch, so the thesis's failures happen for its reasons.
// Multipath only ever lengthens ranges, which is how the phantom in front of a corner arises.
// The scene and mount are static: the optical paths are computed once, at construction, and
// Acquire() scales them and adds the rest; a frame is a pure function of (seed, cycle).
// The model, its equations and numbers: docs/simulator.md, 'Camera model'.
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
  // timing.overlap, kFrameSaturated when a pixel saturated. Never throws; returns false only
  // if the images could not be allocated.
  bool Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) override;

  double integration_s() const { return integration_s_; }
  double frame_rate_hz() const { return frame_rate_hz_; }
  TriggerMode trigger_mode() const { return trigger_mode_; }
  double unambiguous_range_m() const { return unambiguous_range_m_; }
  const SimOptions& options() const { return options_; }

 private:
  // Per-pixel phasor sum, per second of integration.
  struct Response {
    double re = 0.0;
    double im = 0.0;
    double signal = 0.0;  // sum of the returns' amplitudes: their share of the intensity
  };
  // A Lambertian surface point a sub-ray sees directly, for multipath.
  struct DirectHit {
    int pixel;
    Eigen::Vector3d point;
    Eigen::Vector3d normal;  // facing the camera
    double weight;           // gain * rho: the return per unit relative irradiance
    double range_m;
  };

  double Illumination(const Eigen::Vector3d& unit_dir) const;
  void AddReturn(double amplitude, double range_m, Response* r) const;
  // Traces one sub-ray: direct, transmitted and mirrored returns into *r; the first
  // Lambertian point into *direct (weight 0 if none).
  void TraceSubRay(const Eigen::Vector3d& dir, double gain, Response* r, DirectHit* direct) const;
  void AddMultipath(const std::vector<DirectHit>& direct);
  void AddMirrorImages(const std::vector<DirectHit>& direct);
  void Scatter();

  CameraConfig config_;
  std::shared_ptr<const Scene> scene_;
  SimOptions options_;
  double integration_s_;
  double frame_rate_hz_ = 10.0;
  TriggerMode trigger_mode_ = TriggerMode::kChained;
  double unambiguous_range_m_;
  double phase_per_m_;  // 4 pi f / c = 2 pi / L
  int width_;
  int height_;
  int sub_rays_per_pixel_;
  Eigen::Vector3d origin_m_;        // optical centre and LED, base frame
  Eigen::Vector3d axis_;            // optical axis, base frame
  std::vector<Response> response_;  // by pixel v * width + u
  cv::Mat_<float> fixed_offset_m_;  // per-pixel constant range offset
};

}  // namespace tofguard::hw
