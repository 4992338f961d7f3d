# Beyond the thesis (issue 4): set A's calibrated floor window, plus the local-surface test the
# thesis only hoped for (6.2, Klasing et al. 2009): a pixel the window calls an obstacle is
# floor when its fitted local surface is tilted at most 20 deg (the fit scatters at range) and
# it lies no higher than a 12 deg incline from the near edge of the view could reach, so most
# of the drivable 10 deg ramp is floor while steps, boxes and table tops stay obstacles
# (nodes/floor_slope.h). docs/evaluation.md: targets vs achieved. Any option can be overridden in the robot config or with --set.
description: "slope: floor calibration + local surface slope (ramps to 12 deg), 450 us, 7 %, dL 0.4"
integration_us: 450
floor_calibration: {frames: 15}
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.4}
  floor:
    method: slope
    threshold: 0.07
    slope: {max_incline_deg: 12, height_tolerance_m: 0.01, inlier_distance_m: 0.02, min_support: 0.05}
  # Off: on the simulated scenes the jump test took the specular tin's and the bottle's
  # readings for flying pixels (tin hit rate 0.60 -> 0.40) and removed nothing that mattered.
  flying_pixels: {enabled: false, jump_fraction: 0.06}
  # An obstacle beam is passed on once 2 cycles in a row saw it (within 10 cm and 3 beams), or
  # at once when its nearest point is backed by an obstacle pixel with at least 4 of its 8
  # neighbours obstacles too: the empty floor's rare false obstacles are lone pixels that do
  # not repeat, an object is a blob from the first cycle it is seen (docs/evaluation.md).
  temporal: {confirm_cycles: 2, range_tolerance_m: 0.10, beam_tolerance: 3, pixel_support: 4}
