// Physics constants of the simulated time-of-flight cameras: the robot config's optional
// `simulation:` mapping (every key optional; Describe() names them). Each field below
// switches or sizes one effect of hw/sim_camera.h
// (the effects and defaults: docs/simulator.md, 'Effects, options and defaults').
//
// Calibration of the raw units: eq. 4.2's dL scales as 1 / sqrt(units), so the gains put dL
// where the thesis's thresholds (0.25 to 0.5) sit, and ambient light is a sizeable share of the
// intensity so that a black object comes out unreliable. The radiometric model and the
// numbers: docs/simulator.md, 'Radiometry and the raw units'.
#pragma once

#include <cmath>
#include <string>

#include "core/options.h"

namespace tofguard::hw {

struct SimOptions {
  // ---- Sampling and radiometry ----
  // Sub-rays per pixel along each image axis (2 -> 4 sub-rays), on a stratified grid. At least
  // 2 so a pixel on a depth edge sees both sides and comes out mixed, as real ToF pixels do.
  int samples_per_pixel = 2;
  // Raw amplitude units per second of integration returned by a reflectivity-1 surface at
  // normal incidence 1 m away on the optical axis (units * m^2 / s). See the calibration above.
  double signal_gain_per_s = 4.6e5;
  // Raw intensity units per second of integration that every pixel collects besides the
  // camera's own modulated light: ambient light and dark signal, taken uniform over the image.
  double ambient_per_s = 3.5e5;
  // LED beam profile cos(theta)^p off the optical axis. The O3's LED array lights its 40 x 30
  // deg field with the usual falloff to the edges: p = 8 halves the light 22 deg off the axis
  // (the image corners are 25 deg off). 0 = uniform.
  double illumination_cos_power = 8.0;
  // Range noise sd as a multiple of dL (eq. 4.2), applied as Gaussian I/Q noise on the phasor
  // sum, so for small noise the range sd is noise_scale * dL and the amplitude gets the
  // matching noise. With 0.08 eq. 4.2's dL is 12.5 times the pixel's own range sd, so the
  // thesis's dL thresholds 0.25 .. 0.5 reject pixels noisier than 2 .. 4 cm.
  double noise_scale = 0.08;
  // Sub-rays are cast this far, metres. The return from 30 m is 1/2500 of that from 0.6 m,
  // far below the noise, so cutting there changes nothing a test can see.
  double max_range_m = 30.0;

  // ---- Systematic errors (thesis 3.1.3.2; what floor calibration removes) ----
  // Range error added to every pixel = latency + fixed pattern + wiggling + amplitude term:
  // A constant delay between the LED drive and the pixels' demodulation clock, metres of range
  // (negative: reads short). Together with the terms below it makes the uncalibrated floor
  // read 6-13 % short (thesis Tables 4.5).
  double latency_offset_m = -0.04;
  // Standard deviation of a constant per-pixel range offset (fixed-pattern noise and the
  // pixels' individual latencies), metres, drawn once per camera from its seed.
  double fixed_pattern_sd_m = 0.01;
  // "Wiggling": the LED's light is not a pure sine, its third harmonic aliases into the
  // four-phase measurement as an error wiggling_amplitude_m * sin(4 phi + wiggling_phase),
  // phi = 2 pi d / L the measured phase: period L / 4 = 1.87 m in range at 20 MHz.
  double wiggling_amplitude_m = 0.02;
  double wiggling_phase_rad = M_PI;
  // Amplitude-dependent error (non-linear pixel response): amplitude_bias_m * ln(A_ref / A),
  // A the pixel's raw amplitude: with the negative default, weak pixels read short and bright
  // ones long (docs/simulator.md); the log is clamped to +/- 3. This is what makes a floor
  // calibrated on one covering wrong on another (thesis Table 4.7).
  double amplitude_bias_m = -0.02;
  double amplitude_reference = 150.0;
  // Frame-to-frame jitter of the whole image's range (modulation clock phase noise, the
  // illumination's temperature drift), sd in metres at 450 us integration, averaging down as
  // 1 / sqrt(T) for longer integration. It is what a spatial filter cannot remove: the thesis's
  // 5x5 mean cut the floor sd only from 1.09 to 0.91 cm (Table 4.2).
  double frame_jitter_m = 0.008;

  // ---- Non-systematic optical errors (thesis 3.1.3.1) ----
  // Multipath: light reaching a surface point via one other Lambertian surface. 1 = the
  // radiometric value, 0 = off. The bouncing surfaces are what the camera sees, sampled on
  // blocks of multipath_patch_px x multipath_patch_px pixels (pixels of a 64-column image, like
  // the O3's: scaled with the resolution, so they keep their angular size).
  double multipath_gain = 1.0;
  int multipath_patch_px = 4;
  // Light scattering in the lens and sensor: this share of every pixel's light lands spread
  // over the image as a Gaussian of scatter_sigma_px pixels of a 64-column image (the rest of the
  // point-spread function falls off the sensor when near an edge).
  double scatter_fraction = 0.03;
  double scatter_sigma_px = 8.0;
  // A pixel whose intensity (signal plus ambient, raw units per phase image) exceeds this is
  // saturated: no distance (NaN), amplitude 0 (so eq. 4.2 gives dL = inf), frame flagged
  // kFrameSaturated. White at normal incidence saturates at 1500 us nearer than 0.25 m.
  double saturation_intensity = 8000.0;
  // The other camera's light while exposures overlap (TriggerChain fills the overlapped share
  // of each phase image): its amplitude relative to this camera's own return from the same
  // point (the two LEDs are alike and 16 cm apart), at a modulation phase offset drawn per
  // frame.
  double interference_ratio = 0.5;

  // The first problem with these options, or "" if they are valid.
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// The options with every error source off: an ideal camera with only shot noise, mixed pixels,
// the beam profile and phase wrap. What unit tests of the other effects start from.
SimOptions IdealSimOptions();


}  // namespace tofguard::hw
