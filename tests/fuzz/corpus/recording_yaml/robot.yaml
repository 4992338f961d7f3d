# The robot configuration of the recorded run, every option written out (the format of
# tofguard run --print-config). Read back with the robot config loader on replay.
rate_hz: 10
footprint: {front_m: 0.25, rear_m: 0.25, half_width_m: 0.19}
trigger:
  mode: chained
  trigger_delay_us: 200
  phase_readout_ms: 8
  readout_ms: 23.3
  laser_offset_ms: 0
cameras:
  - name: left
    width: 64
    height: 48
    fov_h_deg: 40
    fov_v_deg: 30
    rotation_deg: 90
    mirror: true
    mount: {x_m: 0.18, y_m: 0.08, z_m: 0.4, yaw_deg: 5, pitch_deg: 45, roll_deg: 0}
    integration_us: 450
    modulation_mhz: 20
    seed: 11
  - name: right
    width: 64
    height: 48
    fov_h_deg: 40
    fov_v_deg: 30
    rotation_deg: 90
    mirror: true
    mount: {x_m: 0.18, y_m: -0.08, z_m: 0.4, yaw_deg: -5, pitch_deg: 45, roll_deg: 0}
    integration_us: 450
    modulation_mhz: 20
    seed: 23
laser:
  name: laser
  mount: {x_m: 0.18, y_m: 0, z_m: 0.3, yaw_deg: 0}
  first_angle_deg: -90
  angle_step_deg: 0.5
  beams: 361
  max_range_m: 8
  noise_sd_m: 0.01
  seed: 7
floor_calibration: {file: "", frames: 15}
simulation:
  samples_per_pixel: 2
  signal_gain_per_s: 460000
  ambient_per_s: 350000
  noise_scale: 0.1
  max_range_m: 30
  fixed_pattern_sd_m: 0
processing:
  smoothing: {kind: mean, kernel: 5, gaussian_sigma_px: 0}
  uncertainty: {threshold_m: 0.4}
  floor: {method: calibrated, threshold: 0.07, unreliable_negative_threshold: 0.2}
  projection: {max_height_m: 0.6}
  merge: {laser_blocked_range_m: 0.05}
  speed: {detection_distance_m: 0.25, deceleration_mps2: 0.5}
engine: {max_in_flight: 3, pending_depth: 1}
