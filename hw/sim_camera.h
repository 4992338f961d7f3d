// A simulated PMD[vision] O3 class time-of-flight camera looking at a Scene.
//
// A continuous-wave ToF pixel correlates the returning light with its own modulation and
// measures one complex number S, the phasor sum of every path by which the camera's light got
// back into it: a return of amplitude a over a round trip of length 2 r adds a * e^(i 4 pi f r /
// c). The pixel reports
//   distance_m = arg(S) wrapped to [0, 2 pi) * L / (2 pi) + systematic error
//   amplitude  = |S|            intensity = sum of the returns' amplitudes + ambient
// (L = c / (2 f_mod) = 7.49 m at 20 MHz: ranges beyond L wrap). Everything the thesis saw go
// wrong is a term in S or in the systematic error, each with its SimOptions switch:
//
// Direct returns (samples_per_pixel^2 stratified sub-rays per pixel, so a pixel on a depth
// edge sums both sides: a mixed pixel). Per surface hit, by its Material (hw/scene.h):
//   Lambertian, black: a = gain * rho * cos(incidence) * P(theta) / r^2 (P the LED profile).
//   Semi-transparent, transparent: the front wall returns rho; the light passing it (tau per
//     crossing) returns from the inside of the back wall (rho tau^2) and from whatever lies
//     behind (its own rho, times tau^4: two walls, there and back). The pixel's phase mixes
//     them, so a milky cup reads between its front and the floor behind it, a clear bottle
//     reads almost the floor.
//   Specular: the ray is mirrored (specular_reflectance R) and the return comes from where the
//     mirrored ray lands, over the whole path: lit back through the mirror (R^2, range
//     r1 + r2) and lit by the LED directly if it sees that point (R, range (r1 + r2 + r_led)
//     / 2). A polished tin reads as whatever it mirrors, farther than the tin.
//
// Multipath (multipath_gain): a point P the pixel sees is lit not only by the LED but by the
//   light other surfaces Q send onto it, over the longer path LED -> Q -> P -> camera. Two
//   kinds of Q:
//   - Lambertian Q: what the camera itself sees (lit by the LED, so in its image), sampled on
//     blocks of multipath_patch_px^2 pixels; their irradiance on P is the form factor
//     rho_Q * Omega_Q * cos_Q * cos_P / (pi * |PQ|^2) relative to the LED's (Omega_Q the
//     patch's solid angle seen from the camera; occlusion between P and Q is not tested).
//   - Mirrors (plane faces of specular objects, e.g. glossy walls): the mirror image of the
//     LED lights P as a second source, R * P(theta) * cos_P / |P - LED'|^2, over the path
//     |LED' - P| (image-source method, exact for planes, occlusion tested).
//   A plane never lights itself, so a flat floor has none. In a concave corner of matt
//   (Lambertian) walls the form factors are small: 0.7-albedo walls 40 cm away lengthen the
//   floor's ranges by at most 1.2 cm (1.6 %) and the walls' by 2.2 cm. Glossy walls add their
//   mirror images of the LED, which light the floor in front of them from 20-40 cm more path
//   (satin paint, 15 % mirror: the floor up to 1.6 cm, 2.2 %), and the camera sees the floor
//   mirrored in them. That is less than the thesis's set A phantom needs (below).
//   Every indirect path is longer than the direct one, so multipath makes ranges LONGER, never
//   shorter: the floor in front of a wall corner reads beyond the calibrated floor. That is
//   how a phantom obstacle in front of a corner arises: the floor-calibration classifier sees
//   a pixel reading beyond the floor as a drop and puts a virtual obstacle on its ray at the
//   expected floor distance, i.e. on the floor in front of the wall (thesis 5.1.1: corner at
//   40 cm, false obstacle at 20 cm); RANSAC (set C), which makes no virtual obstacles, sees
//   the same long readings as points below the floor plane, just in front of the wall (5.1.3:
//   7 cm in front of it). The 1-2 % computed here reach set C's 1 cm band and set B's 3 %
//   with noise, but a pixel 20 cm ahead would need 7 % (3.4 cm) for set A: whatever else the
//   thesis's corner had is not modelled (docs/simulator.md).
//
// Light scattering (scatter_fraction): a share of every pixel's light (its complex signal and
//   its intensity) lands spread over the image by a Gaussian point-spread function. A weak
//   far pixel next to a bright near object then mixes in the object's phase and reads nearer:
//   the object grows (thesis set B's cube). The share does not depend on the integration time
//   (optics are linear); what does is whether the corrupted far pixels pass the dL filter,
//   which they do at 1500 us and mostly do not at 450 us.
//
// Interference (interference_ratio): over the share of each phase image that another camera's
//   LED was on (ExposureTiming::overlap_fraction, from the trigger chain), its light adds a
//   phasor of that share times interference_ratio times the pixel's own return, at a phase
//   offset between the two cameras' modulation drawn per frame: errors fan out over frames.
//   Phase images 0 and 2 make the real part, 1 and 3 the imaginary one, so a partial overlap
//   distorts the phasor unevenly.
//
// Saturation (saturation_intensity): a pixel collecting more than the full well reads NaN with
//   amplitude 0 (eq. 4.2 gives dL = inf: unreliable) and intensity at the full well; the frame
//   gets kFrameSaturated.
//
// Systematic error (thesis 3.1.3.2, in metres, added to the measured distance): latency
//   offset + fixed pattern (per pixel, from the seed) + wiggling (sin 4 phi) + amplitude term
//   (ln(A_ref / A)) + a per-frame common jitter. Constant for a given pixel, scene and
//   integration time, so floor calibration (the mean of 15 frames per pixel) removes all but
//   the jitter and noise; a different floor covering changes A and with it the amplitude
//   term (thesis Table 4.7).
//
// Shot noise: Gaussian I/Q noise on S with the sd that makes the range sd noise_scale * dL
// (eq. 4.2) for small noise. All randomness (noise, fixed pattern, jitter, interference phase)
// is a pure function of (config.seed, cycle, pixel) via hw/counter_noise.h, so frames do not
// depend on call order or threads. A pixel with no return reads NaN, amplitude 0, intensity =
// ambient.
//
// The scene and the mount are static, so every optical path above is computed once, at
// construction, as the per-pixel response per second of integration (all of it is linear in
// the integration time); Acquire() scales it and adds interference, saturation, the systematic
// error and noise.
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
