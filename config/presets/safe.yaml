# The robot's default (issue 22): preset `slope` (config/presets/slope.yaml, everything beyond
# the thesis that made it miss less than set A), plus the detection of what every preset
# missed. On every scene of the catalog and every approach it misses no more hazard beams than
# set A and has fewer false beams in all (docs/evaluation.md, "The default against set A"; a
# test holds it). Any option can be overridden in the robot config or with --set.
description: "safe (the default): slope, and what no preset found before"
base: slope
processing:
  # See-through and mirroring objects (the cup, the bottle, the tin) return the floor's range or
  # none: a floor pixel darker than 0.8 of its floor's calibrated amplitude that grows from an
  # obstacle blob is its foot, and an unreliable pixel where the floor was reliably calibrated
  # whose neighbours read 20 % short of it is a surface there (nodes/hidden_obstacles.h).
  hidden_obstacles: {amplitude_below: 0.8, unreliable_short: 0.2}
  # A mixed pixel at an object's outline (part object, part the floor behind it) reads a range
  # between the two, in the object's shadow where nothing is: an obstacle pixel 6 % farther
  # than an obstacle neighbour, with floor on its other side, is made unreliable (the streak
  # behind a thin chair leg; nodes/flying_pixels.h). 6 % is twice the floor's own gradient.
  flying_pixels: {outline_fraction: 0.06}
  # Obstacles that left the cameras' view (beside the robot once it brakes, under the near edge
  # of the view) are kept, moved by odometry, while within 0.5 m of the footprint
  # (nodes/obstacle_memory.h; docs/drive.md). Needs an odometry source; without one it is idle.
  memory: {enabled: true}
