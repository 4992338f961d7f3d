# Thesis set "drive" (SPEC §5, thesis 5.3): the test drive at 400 mm/s, set A's processing.
# Eq. 4.1 with the 25 cm detection distance for small objects and 0.2 s reaction time gives
# 410 mm/s (Table 5.2), the speed the robot drove.
description: "thesis test drive: set A at 400 mm/s"
integration_us: 450
floor_calibration: {frames: 15}
processing:
  smoothing: {kind: mean, kernel: 5}
  uncertainty: {threshold_m: 0.4}
  floor: {method: calibrated, threshold: 0.07}
  speed: {detection_distance_m: 0.25, deceleration_mps2: 0.5}
