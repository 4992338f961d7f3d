# Default robot: a Pioneer-class base with a horizontal SICK laser and two PMD[vision] O3
# time-of-flight cameras mounted as in the thesis (SPEC §2, thesis 4.3). Units are in the key
# names; angles in degrees. The numbers and why they were chosen: docs/robot.md.

preset: A                    # processing options: config/presets/A.yaml (thesis set A); the
                             # options below and --set override it, --preset replaces it
rate_hz: 10                  # cycle rate of the trigger chain and of the planner (CDL, 10 Hz)

footprint:                   # outline around base_link (floor, between the wheels)
  front_m: 0.25
  rear_m: 0.25
  half_width_m: 0.19

trigger:
  mode: chained              # chained: camera B's trigger is camera A's ready; or free_running
  trigger_delay_us: 200
  phase_readout_ms: 8.0      # gap between the four phase images
  readout_ms: 23.3           # last phase image to ready

cameras:                     # the first camera is A, the head of the trigger chain
  - name: left
    width: 64
    height: 48
    fov_h_deg: 40
    fov_v_deg: 30
    rotation_deg: 90         # portrait: 30 deg horizontal x 40 deg vertical
    mirror: true             # the SDK mirrors the image
    mount: {x_m: 0.18, y_m: 0.08, z_m: 0.40, yaw_deg: 5, pitch_deg: 45, roll_deg: 0}
    modulation_mhz: 20
    seed: 11
  - name: right
    width: 64
    height: 48
    fov_h_deg: 40
    fov_v_deg: 30
    rotation_deg: 90
    mirror: true
    mount: {x_m: 0.18, y_m: -0.08, z_m: 0.40, yaw_deg: -5, pitch_deg: 45, roll_deg: 0}
    modulation_mhz: 20
    seed: 23

laser:
  mount: {x_m: 0.18, y_m: 0.0, z_m: 0.30, yaw_deg: 0}
  first_angle_deg: -90
  angle_step_deg: 0.5
  beams: 361
  max_range_m: 8.0
  noise_sd_m: 0.01
  seed: 7

simulation:                  # physics of the simulated cameras (hw/sim_options.h); all optional
  samples_per_pixel: 2       # sub-rays per pixel and axis: pixels on depth edges come out mixed
  signal_gain_per_s: 4.6e5   # amplitude per s of integration: reflectivity 1, normal, 1 m away
  ambient_per_s: 3.5e5       # intensity per s of integration from ambient light and dark signal
  noise_scale: 0.1           # range sd / dL: 1.5 cm on the floor at 0.62 m (thesis Table 4.1)
  max_range_m: 30            # sub-rays are cast this far
  fixed_pattern_sd_m: 0.0    # per-pixel constant offset (off: the thesis calibrates it away)

floor_calibration:
  file: ""                   # a model from tofguard calibrate-floor; "": calibrate on the
                             # simulated scene's free floor before the run

processing:                  # smoothing, uncertainty, floor method and threshold: the preset
  floor: {unreliable_negative_threshold: 0.2}
  projection: {max_height_m: 0.6}
  merge: {laser_blocked_range_m: 0.05}
  speed: {detection_distance_m: 0.25, deceleration_mps2: 0.5}   # eq. 4.1; thesis 5.3, 4.1

engine:
  max_in_flight: 3           # cycles between acquisition and scan output
  pending_depth: 1           # acquired cycles that may wait for a free slot (drop-oldest beyond)
