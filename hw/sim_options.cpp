#include "hw/sim_options.h"

#include <cmath>
#include <sstream>

namespace tofguard::hw {

namespace {

constexpr int kMaxSamplesPerPixel = 8;  // 64 sub-rays per pixel: beyond that only slower
constexpr double kMaxGain = 1e12;
constexpr double kMaxNoiseScale = 10.0;
constexpr double kMinMaxRange_m = 0.1;
constexpr double kMaxMaxRange_m = 1000.0;
constexpr double kMaxCosPower = 100.0;
constexpr double kMaxSystematic_m = 1.0;  // any systematic term beyond 1 m is a typo
constexpr double kMaxMultipathGain = 10.0;
constexpr int kMaxPatchPx = 16;
constexpr double kMaxScatterSigma_px = 100.0;
constexpr double kMaxInterferenceRatio = 10.0;

}  // namespace

void SimOptions::Describe(OptionVisitor& v) {
  v.Int("samples_per_pixel", samples_per_pixel, 1, kMaxSamplesPerPixel, "",
        "sub-rays per pixel along each axis (at least 2 for mixed pixels on edges)");
  v.Number("signal_gain_per_s", signal_gain_per_s, 1e-12, kMaxGain, unit::kNone,
           "raw amplitude per second from reflectivity 1 at 1 m on the axis");
  v.Number("ambient_per_s", ambient_per_s, 0.0, kMaxGain, unit::kNone,
           "raw intensity per second of ambient light and dark signal");
  v.Number("illumination_cos_power", illumination_cos_power, 0.0, kMaxCosPower, unit::kNone,
           "LED beam profile cos(theta)^p off the axis; 0 = uniform");
  v.Number("noise_scale", noise_scale, 0.0, kMaxNoiseScale, unit::kNone,
           "range noise sd as a multiple of dL (eq. 4.2)");
  v.Number("max_range_m", max_range_m, kMinMaxRange_m, kMaxMaxRange_m, unit::kMetres,
           "sub-rays are cast this far");
  v.Number("latency_offset_m", latency_offset_m, -kMaxSystematic_m, kMaxSystematic_m, unit::kMetres,
           "constant range error of the LED-to-pixel delay");
  v.Number("fixed_pattern_sd_m", fixed_pattern_sd_m, 0.0, kMaxSystematic_m, unit::kMetres,
           "sd of each pixel's constant range offset");
  v.Number("wiggling_amplitude_m", wiggling_amplitude_m, 0.0, kMaxSystematic_m, unit::kMetres,
           "amplitude of the third-harmonic range error");
  v.Number("wiggling_phase_deg", wiggling_phase_rad, -360.0, 360.0, unit::kRadAsDeg,
           "phase of the third-harmonic range error");
  v.Number("amplitude_bias_m", amplitude_bias_m, -kMaxSystematic_m, kMaxSystematic_m, unit::kMetres,
           "amplitude-dependent range error per e-fold of amplitude");
  v.Number("amplitude_reference", amplitude_reference, 1e-12, kMaxGain, unit::kNone,
           "amplitude at which that error is 0");
  v.Number("frame_jitter_m", frame_jitter_m, 0.0, kMaxSystematic_m, unit::kMetres,
           "sd of the whole image's range from frame to frame at 450 us");
  v.Number("multipath_gain", multipath_gain, 0.0, kMaxMultipathGain, unit::kNone,
           "light via one other surface; 1 = radiometric, 0 = off");
  v.Int("multipath_patch_px", multipath_patch_px, 1, kMaxPatchPx, "px",
        "block size of the bouncing surfaces (pixels of a 64-column image)");
  v.Number("scatter_fraction", scatter_fraction, 0.0, 1.0, unit::kNone,
           "share of every pixel's light scattered over the image");
  v.Number("scatter_sigma_px", scatter_sigma_px, 0.1, kMaxScatterSigma_px, unit::kPixels,
           "sd of that scatter (pixels of a 64-column image)");
  v.Number("saturation_intensity", saturation_intensity, 1e-12, kMaxGain, unit::kNone,
           "raw intensity per phase image above which a pixel saturates");
  v.Number("interference_ratio", interference_ratio, 0.0, kMaxInterferenceRatio, unit::kNone,
           "another camera's light while exposures overlap, relative to the own return");
}

std::string SimOptions::Validate() const { return ValidateOptions(*this, "simulation"); }

SimOptions IdealSimOptions() {
  SimOptions o;
  o.latency_offset_m = 0.0;
  o.fixed_pattern_sd_m = 0.0;
  o.wiggling_amplitude_m = 0.0;
  o.amplitude_bias_m = 0.0;
  o.frame_jitter_m = 0.0;
  o.multipath_gain = 0.0;
  o.scatter_fraction = 0.0;
  o.saturation_intensity = kMaxGain;
  o.interference_ratio = 0.0;
  return o;
}

}  // namespace tofguard::hw
