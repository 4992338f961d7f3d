// Physics constants of the simulated time-of-flight cameras, read from the robot config's
// optional `simulation:` mapping (every key optional; keys as the field names).
//
// Radiometric model (per sub-ray i of a pixel, n sub-rays, integration time T per phase image):
//   a_i = signal_gain_per_s * T * reflectivity * cos(incidence) / d_i^2 / n        (amplitude)
//   intensity = sum_i a_i + ambient_per_s * T                           (signal plus ambient)
// The LED illumination sits at the lens, so the irradiance falls as cos / d^2; a Lambertian
// surface filling the pixel sends back a fixed share of it whatever the distance.
//
// The raw units are not free: dL = L / sqrt(8) * sqrt(I) / (2 A) (eq. 4.2) scales as
// 1 / sqrt(units), so the gains are chosen to put dL where the thesis's thresholds (0.25 to
// 0.5) sit. At T = 450 us:
//   floor, reflectivity 0.5, seen at 0.62 m from 0.36 m height (cos = 0.58):
//     A = 156, I = 314, dL = 0.150  ->  range sd = noise_scale * dL = 1.5 cm (thesis Table 4.1:
//     1.46 cm at 62 cm)
//   floor at the far edge of the view, 0.85 m (cos = 0.42): A = 60, I = 218, dL = 0.32
//   black object, reflectivity 0.05, at 0.6 m facing the camera: A = 29, I = 186, dL = 0.63
//     (> 0.4: rejected, as the thesis's black objects were hard to see)
// Ambient light has to be a sizeable share of the intensity for the black object to come out
// unreliable: were the intensity all signal, dL would only grow as 1 / sqrt(A).
#pragma once

#include <string>

#include "engine/yaml_reader.h"

namespace tofguard::hw {

struct SimOptions {
  // Sub-rays per pixel along each image axis (2 -> 4 sub-rays), on a stratified grid. At least
  // 2 so a pixel on a depth edge sees both sides and comes out mixed, as real ToF pixels do.
  int samples_per_pixel = 2;
  // Raw amplitude units per second of integration returned by a reflectivity-1 surface at
  // normal incidence 1 m away (units * m^2 / s). See the calibration above.
  double signal_gain_per_s = 4.6e5;
  // Raw intensity units per second of integration that every pixel collects besides the
  // camera's own modulated light: ambient light and dark signal, taken uniform over the image.
  double ambient_per_s = 3.5e5;
  // Range noise sd as a multiple of dL (eq. 4.2), applied as Gaussian I/Q noise on the phasor
  // sum, so for small noise the range sd is noise_scale * dL and the amplitude gets the
  // matching noise. 0.1 makes eq. 4.2's dL ten times the range sd, so the thesis's dL
  // thresholds 0.25 .. 0.5 reject pixels noisier than 2.5 .. 5 cm.
  double noise_scale = 0.1;
  // Sub-rays are cast this far, metres. The return from 30 m is 1/2500 of that from 0.6 m,
  // far below the noise, so cutting there changes nothing a test can see.
  double max_range_m = 30.0;
  // Standard deviation of a constant per-pixel range offset (fixed-pattern noise), metres.
  // 0 by default: the thesis calibrates it away; kept as the hook for systematic errors.
  double fixed_pattern_sd_m = 0.0;

  // The first problem with these options, or "" if they are valid.
  std::string Validate() const;
};

// Reads the `simulation:` mapping (an empty or absent mapping gives the defaults). Unknown
// keys and out-of-range values are ConfigErrors naming file:line: key.
SimOptions ReadSimOptions(YamlMap map);

}  // namespace tofguard::hw
