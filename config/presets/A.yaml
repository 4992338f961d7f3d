# Thesis parameter set A (SPEC §5, thesis 5.1): floor calibration over 15 frames, short
# integration, the 7 % floor window. In the thesis it detected the cube, tape and pencil case,
# missed the semi-transparent cup and read a ramp as an obstacle (docs/evaluation.md: what this
# simulator gives). Any option here can be overridden in the robot config or with --set.
description: "thesis set A: floor calibration, 450 us, 7 %, dL 0.4"
integration_us: 450
floor_calibration: {frames: 15}
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.4}
  floor: {method: calibrated, threshold: 0.07}
