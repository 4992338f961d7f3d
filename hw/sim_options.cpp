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

struct Range {
  const char* key;
  double value;
  double min;
  double max;
};

}  // namespace

std::string SimOptions::Validate() const {
  if (samples_per_pixel < 1 || samples_per_pixel > kMaxSamplesPerPixel) {
    return "samples_per_pixel must be in [1, 8]";
  }
  if (multipath_patch_px < 1 || multipath_patch_px > kMaxPatchPx) {
    return "multipath_patch_px must be in [1, 16]";
  }
  if (!(signal_gain_per_s > 0.0 && signal_gain_per_s <= kMaxGain)) {
    return "signal_gain_per_s must be in (0, 1e12]";
  }
  if (!(amplitude_reference > 0.0 && amplitude_reference <= kMaxGain)) {
    return "amplitude_reference must be in (0, 1e12]";
  }
  if (!(saturation_intensity > 0.0 && saturation_intensity <= kMaxGain)) {
    return "saturation_intensity must be in (0, 1e12]";
  }
  const Range ranges[] = {
      {"ambient_per_s", ambient_per_s, 0.0, kMaxGain},
      {"illumination_cos_power", illumination_cos_power, 0.0, kMaxCosPower},
      {"noise_scale", noise_scale, 0.0, kMaxNoiseScale},
      {"max_range_m", max_range_m, kMinMaxRange_m, kMaxMaxRange_m},
      {"latency_offset_m", latency_offset_m, -kMaxSystematic_m, kMaxSystematic_m},
      {"fixed_pattern_sd_m", fixed_pattern_sd_m, 0.0, kMaxSystematic_m},
      {"wiggling_amplitude_m", wiggling_amplitude_m, 0.0, kMaxSystematic_m},
      {"wiggling_phase_rad", wiggling_phase_rad, -2.0 * M_PI, 2.0 * M_PI},
      {"amplitude_bias_m", amplitude_bias_m, -kMaxSystematic_m, kMaxSystematic_m},
      {"frame_jitter_m", frame_jitter_m, 0.0, kMaxSystematic_m},
      {"multipath_gain", multipath_gain, 0.0, kMaxMultipathGain},
      {"scatter_fraction", scatter_fraction, 0.0, 1.0},
      {"scatter_sigma_px", scatter_sigma_px, 0.1, kMaxScatterSigma_px},
      {"interference_ratio", interference_ratio, 0.0, kMaxInterferenceRatio},
  };
  for (const Range& r : ranges) {
    if (!(r.value >= r.min && r.value <= r.max)) {
      std::ostringstream s;
      s << r.key << " must be in [" << r.min << ", " << r.max << "]";
      return s.str();
    }
  }
  return "";
}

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

SimOptions ReadSimOptions(YamlMap map) {
  SimOptions o;
  o.samples_per_pixel = map.Int("samples_per_pixel", o.samples_per_pixel, 1, kMaxSamplesPerPixel);
  o.signal_gain_per_s = map.Double("signal_gain_per_s", o.signal_gain_per_s, 1e-12, kMaxGain);
  o.ambient_per_s = map.Double("ambient_per_s", o.ambient_per_s, 0.0, kMaxGain);
  o.illumination_cos_power =
      map.Double("illumination_cos_power", o.illumination_cos_power, 0.0, kMaxCosPower);
  o.noise_scale = map.Double("noise_scale", o.noise_scale, 0.0, kMaxNoiseScale);
  o.max_range_m = map.Double("max_range_m", o.max_range_m, kMinMaxRange_m, kMaxMaxRange_m);
  o.latency_offset_m =
      map.Double("latency_offset_m", o.latency_offset_m, -kMaxSystematic_m, kMaxSystematic_m);
  o.fixed_pattern_sd_m =
      map.Double("fixed_pattern_sd_m", o.fixed_pattern_sd_m, 0.0, kMaxSystematic_m);
  o.wiggling_amplitude_m =
      map.Double("wiggling_amplitude_m", o.wiggling_amplitude_m, 0.0, kMaxSystematic_m);
  o.wiggling_phase_rad = map.AngleDeg("wiggling_phase_deg", o.wiggling_phase_rad, -360.0, 360.0);
  o.amplitude_bias_m =
      map.Double("amplitude_bias_m", o.amplitude_bias_m, -kMaxSystematic_m, kMaxSystematic_m);
  o.amplitude_reference = map.Double("amplitude_reference", o.amplitude_reference, 1e-12, kMaxGain);
  o.frame_jitter_m = map.Double("frame_jitter_m", o.frame_jitter_m, 0.0, kMaxSystematic_m);
  o.multipath_gain = map.Double("multipath_gain", o.multipath_gain, 0.0, kMaxMultipathGain);
  o.multipath_patch_px = map.Int("multipath_patch_px", o.multipath_patch_px, 1, kMaxPatchPx);
  o.scatter_fraction = map.Double("scatter_fraction", o.scatter_fraction, 0.0, 1.0);
  o.scatter_sigma_px = map.Double("scatter_sigma_px", o.scatter_sigma_px, 0.1, kMaxScatterSigma_px);
  o.saturation_intensity =
      map.Double("saturation_intensity", o.saturation_intensity, 1e-12, kMaxGain);
  o.interference_ratio =
      map.Double("interference_ratio", o.interference_ratio, 0.0, kMaxInterferenceRatio);
  map.Finish();
  const std::string problem = o.Validate();
  if (!problem.empty()) map.Fail("", problem);
  return o;
}

}  // namespace tofguard::hw
