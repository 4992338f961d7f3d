# Thesis parameter set B (SPEC §5, thesis 5.1): floor calibration over 15 frames, long
# integration (less noise at range, more light scattering near), the narrow 3 % floor window.
# Sees the cup, grows the cube by scattering. Any option can be overridden in the robot config
# or with --set.
description: "thesis set B: floor calibration, 1500 us, 3 %, dL 0.4"
integration_us: 1500
floor_calibration: {frames: 15}
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.4}
  floor: {method: calibrated, threshold: 0.03}
