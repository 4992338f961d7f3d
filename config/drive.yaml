# The closed-loop drive (`tofguard drive`, docs/drive.md): the planner, the simulated base's
# motion, its wheel odometry's drift and the contact check. Units are in the key names.
planner:                      # planner/cdl_planner.h; its rules: docs/drive.md
  max_speed_mps: 0.4          # the course's speed_mps and --speed replace it
  max_curvature_per_m: 2.5    # tightest arc: 0.4 m radius
  curvatures: 21              # candidate arcs (odd: straight ahead is one)
  speeds: 5                   # candidate speeds within the dynamic window
  max_turn_rate_radps: 1.0    # turning on the spot
  lookahead_m: 2.0
  step_m: 0.02
  margin_m: 0.05              # kept between the footprint and any scan point on an arc
  goal_tolerance_m: 0.10
  heading_weight: 0.4         # score: heading to the goal after heading_horizon_m
  progress_weight: 0.2        # score: how much nearer the goal the free path leads
  clearance_weight: 0.3       # score: free path length
  speed_weight: 0.1           # score: speed
  heading_horizon_m: 0.5
  stop_short_m: 0.10          # stop this much short of the free path: room to turn
  turn_margin_m: 0.02         # kept around the footprint while turning on the spot
motion:                       # the base; the planner plans with these limits
  acceleration_mps2: 0.5
  deceleration_mps2: 0.5      # as processing.speed.deceleration_mps2 (eq. 4.1)
  yaw_acceleration_radps2: 3.0
odometry:                     # wheel odometry's drift (hw/drive_model.h)
  scale_error: 0.01           # distances read 1 % long
  heading_noise_rad_per_m: 0.01
  seed: 1
contact:                      # what counts as a collision
  clearance_m: 0.03           # lower objects are driven over (the ground truth's hazard height)
  wheel_drop_m: 0.02
  track_m: 0.32
  grid_m: 0.01
processing_s: 0.010           # processing latency the speed governor is given
needless_stop_clearance_m: 0.3
