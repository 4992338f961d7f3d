#include "hw/sim_options.h"

#include <cmath>

namespace tofguard::hw {

namespace {
constexpr int kMaxSamplesPerPixel = 8;  // 64 sub-rays per pixel: beyond that only slower
constexpr double kMaxGain = 1e12;
constexpr double kMaxNoiseScale = 10.0;
constexpr double kMinMaxRange_m = 0.1;
constexpr double kMaxMaxRange_m = 1000.0;
constexpr double kMaxFixedPattern_m = 1.0;
}  // namespace

std::string SimOptions::Validate() const {
  if (samples_per_pixel < 1 || samples_per_pixel > kMaxSamplesPerPixel) {
    return "samples_per_pixel must be in [1, 8]";
  }
  if (!(signal_gain_per_s > 0.0 && signal_gain_per_s <= kMaxGain)) {
    return "signal_gain_per_s must be in (0, 1e12]";
  }
  if (!(ambient_per_s >= 0.0 && ambient_per_s <= kMaxGain)) {
    return "ambient_per_s must be in [0, 1e12]";
  }
  if (!(noise_scale >= 0.0 && noise_scale <= kMaxNoiseScale)) {
    return "noise_scale must be in [0, 10]";
  }
  if (!(max_range_m >= kMinMaxRange_m && max_range_m <= kMaxMaxRange_m)) {
    return "max_range_m must be in [0.1, 1000]";
  }
  if (!(fixed_pattern_sd_m >= 0.0 && fixed_pattern_sd_m <= kMaxFixedPattern_m)) {
    return "fixed_pattern_sd_m must be in [0, 1]";
  }
  return "";
}

SimOptions ReadSimOptions(YamlMap map) {
  SimOptions o;
  o.samples_per_pixel = map.Int("samples_per_pixel", o.samples_per_pixel, 1, kMaxSamplesPerPixel);
  o.signal_gain_per_s = map.Double("signal_gain_per_s", o.signal_gain_per_s, 1e-12, kMaxGain);
  o.ambient_per_s = map.Double("ambient_per_s", o.ambient_per_s, 0.0, kMaxGain);
  o.noise_scale = map.Double("noise_scale", o.noise_scale, 0.0, kMaxNoiseScale);
  o.max_range_m = map.Double("max_range_m", o.max_range_m, kMinMaxRange_m, kMaxMaxRange_m);
  o.fixed_pattern_sd_m =
      map.Double("fixed_pattern_sd_m", o.fixed_pattern_sd_m, 0.0, kMaxFixedPattern_m);
  map.Finish();
  const std::string problem = o.Validate();
  if (!problem.empty()) map.Fail("", problem);
  return o;
}

}  // namespace tofguard::hw
