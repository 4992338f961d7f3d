# Beyond the thesis (issue 4): set A's calibrated floor (450 us, dL 0.4, 5 x 5 mean) with what
# the thesis only hoped for (6.1/6.2). docs/evaluation.md: what each step buys, targets vs
# achieved. Any option can be overridden in the robot config or with --set.
description: "slope: calibrated floor 5 % or 6 sd, frame offset, amplitude correction beyond 0.6x / 3x the floor, drivable inclines to 12 deg, bright obstacles at their calibrated range, 2-cycle confirmation"
integration_us: 450
floor_calibration: {frames: 15}
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.4}
  floor:
    method: slope
    # The window: 5 % of d_T, or 6 sd of the pixel's calibrated floor noise where that is wider
    # (the dark, far corners and the image border), after taking out the frame's common offset
    # (the camera's frame-to-frame jitter, up to 3 cm; estimated again without the pixels of
    # an accepted incline, which read short of the floor): the 7 % of set A is a fixed height
    # above the floor that jitter and the noisiest pixels cross, so with both taken care of the
    # window can shrink and see more of an object at the far edge of the view.
    threshold: 0.05
    noise_sigmas: 6
    frame_offset_max_m: 0.03
    # Where the calibration saw the floor mostly unreliable (the dark far corners), a reliable
    # reading is compared with the range and noise the reliably calibrated pixels around it
    # imply, not with the mean of raw readings: those read up to 10 % longer than a smoothed
    # reading there, so on a brighter floor, a ramp or a bright wall they made false obstacles.
    extrapolate_reference: true
    # A reliable pixel darker than 0.6 of its floor's calibrated amplitude (a dark mat, not the
    # cup's 0.67-0.80) is compared as it would read at 0.6 of it, one brighter than 3 times it
    # (a white object, not the floor lit by a bright wall) as it would read at 3 times: the
    # camera's range error per e-fold of amplitude, measured in the floor calibration under a
    # darker card, corrected beyond those margins (nodes/amplitude_correction.h;
    # docs/evaluation.md).
    amplitude_correction_below: 0.6
    amplitude_correction_above: 3
    # An unreliable pixel must read 25 % beyond its floor to count as a drop (10 cm deep at
    # 0.40 m camera height; reliable pixels still see 3 cm): at 20 % the noisiest far corners
    # of the view made lone phantom drops that repeated on the next cycle.
    unreliable_negative_threshold: 0.25
    # A drivable plane among the window's obstacles (nodes/floor_slope.h), at least 15 cm wide
    # across its incline, with 3 % of the image's pixels, and bare below 5 %, becomes floor,
    # within 8 % of the range to it: the ramp's surface keeps the systematic errors the floor
    # calibration removes from the floor.
    slope: {max_incline_deg: 12, height_tolerance_m: 0.01, inlier_distance_m: 0.02, min_support: 0.03, support_to_carry: 0.05, max_above_share: 0.1, min_width_m: 0.15, plane_threshold: 0.08}
  # An obstacle pixel at least twice as bright as its floor's calibrated amplitude sees an
  # opaque surface facing the camera (a wall, a box face; a see-through or mirroring object
  # returns what lies behind it): it is projected at its calibrated range (the floor
  # calibration's offset at the pixel, the frame's offset and the amplitude slope) less 4 cm
  # toward the robot, not at its reading, short by most of the thesis's 6-13 %: the corner's
  # walls were seen 5-12 cm in front of themselves (docs/evaluation.md).
  projection: {range_correction_above: 2, range_correction_margin_m: 0.04}
  # Off: on the simulated scenes the jump test took the specular tin's and the bottle's
  # readings for flying pixels (tin hit rate 0.60 -> 0.40) and removed nothing that mattered.
  flying_pixels: {enabled: false, jump_fraction: 0.06}
  # An obstacle beam is passed on once 2 cycles in a row saw it (within 10 cm and 3 beams), or
  # at once when its nearest point is backed by an obstacle pixel with at least 4 of its 8
  # neighbours obstacles too (beyond the image border, the border pixels: an object the border
  # cuts off): the empty floor's rare false obstacles are lone pixels that do not repeat, an
  # object is a blob from the first cycle it is seen (docs/evaluation.md).
  temporal: {confirm_cycles: 2, range_tolerance_m: 0.10, beam_tolerance: 3, pixel_support: 4}
