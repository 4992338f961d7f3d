# Thesis parameter set C (SPEC §5, thesis 5.1): a RANSAC plane as the floor, long integration,
# inlier distance 1 cm ("1 %"), the strict dL 0.25, 50 iterations at most. Unlike the thesis's
# RANSAC, this one only accepts a plane where the mount says the floor is (a table top filling
# the view is refused and the frame falls back to the simple distance test, counted) and makes
# virtual obstacles for drops. Any option can be overridden in the robot config or with --set.
description: "thesis set C: RANSAC plane, 1500 us, inlier 1 cm, dL 0.25, 50 iterations"
integration_us: 1500
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.25}
  floor:
    method: ransac
    threshold: 0.07          # the drop window, and the fallback's floor window
    ransac: {inlier_distance_m: 0.01, max_iterations: 50}
