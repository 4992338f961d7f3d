# Default robot: a Pioneer-class base with a horizontal SICK laser and two PMD[vision] O3
# time-of-flight cameras mounted as in the thesis (SPEC §2, thesis 4.3). Units are in the key
# names; angles in degrees. The numbers and why they were chosen: docs/robot.md.

preset: safe                 # processing options: config/presets/safe.yaml (misses nothing
                             # thesis set A finds); the options below and --set override it,
                             # --preset replaces it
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

simulation:                  # physics of the simulated cameras (hw/sim_options.h, docs/simulator.md)
  samples_per_pixel: 2       # sub-rays per pixel and axis: pixels on depth edges come out mixed
  signal_gain_per_s: 4.6e5   # amplitude per s of integration: reflectivity 1, normal, 1 m away
  ambient_per_s: 3.5e5       # intensity per s of integration from ambient light and dark signal
  illumination_cos_power: 8  # LED beam profile cos^p off the axis: half the light at 22 deg
  noise_scale: 0.08          # pixel range sd / dL (eq. 4.2)
  max_range_m: 30            # sub-rays are cast this far
  # Systematic errors (floor calibration removes them): the uncalibrated floor reads 6-13 %
  # short (thesis Table 4.5)
  latency_offset_m: -0.04    # LED-to-demodulation delay, as range (negative: short)
  fixed_pattern_sd_m: 0.01   # per-pixel constant offset, drawn from each camera's seed
  wiggling_amplitude_m: 0.02 # third-harmonic "wiggling", period L / 4 = 1.87 m
  wiggling_phase_deg: 180    # -sin(4 phi): the sign a square-ish LED waveform gives
  amplitude_bias_m: -0.02    # per e-fold of amplitude below the reference: weak pixels read short
  amplitude_reference: 150   # raw amplitude without amplitude error (the floor at 0.63 m, 450 us)
  frame_jitter_m: 0.008      # common range jitter per frame at 450 us, ~ 1 / sqrt(integration)
  # Optical errors
  multipath_gain: 1          # one bounce via Lambertian surfaces and mirror images; 0 = off
  multipath_patch_px: 4      # the bouncing surfaces sampled per 4 x 4 pixels
  scatter_fraction: 0.03     # share of each pixel's light spread over the image (lens, sensor)
  scatter_sigma_px: 8        # width of that spread
  saturation_intensity: 8000 # full well, raw intensity per phase image
  interference_ratio: 0.5    # the other camera's light while exposures overlap, vs our own

floor_calibration:
  file: ""                   # a model from tofguard calibrate-floor; "": calibrate on the
                             # simulated scene's free floor before the run
  card_reflectivity: 0.15    # then again under a darker card: the amplitude slope

processing:                  # smoothing, uncertainty, floor tests and thresholds: the preset
  projection: {max_height_m: 0.6}
  merge: {laser_blocked_range_m: 0.05}
  speed: {detection_distance_m: 0.25, deceleration_mps2: 0.5}   # eq. 4.1; thesis 5.3, 4.1

engine:
  max_in_flight: 3           # cycles between acquisition and scan output
  pending_depth: 1           # acquired cycles that may wait for a free slot (drop-oldest beyond)
  memory_limit_mb: 2048      # a config estimated to need more (camera sizes x slots) is refused
  # Fail-safe (docs/safety.md): a refused input is treated as missing, its view reported blocked.
  max_invalid_share: 0.5     # frame refused above this share of NaN/inf/negative distances
  max_saturated_share: 0.2   # saturation flag set and more invalid pixels than this: refused
  reject_overlap: true       # refuse frames whose exposure overlapped the other camera's
  stamp_tolerance_s: 0.05    # stamps further than this from the trigger chain's: future/stale
  deadline_periods: 1.5      # frame ready later than expected exposure end + this * period: late;
                             # real-time runs also give up on a sensor call after this * period
  recovery_frames: 3         # good inputs in a row before a faulted source is used again
  laser_frozen_min_beams: 20 # a scan with this many finite beams identical to the last: frozen
  degraded_speed_factor: 0.5 # max speed share with one camera out (both or the laser: stop)
  reaction_window_cycles: 50 # latency p99 over this many recent cycles sets the reaction time
