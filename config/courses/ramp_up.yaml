# A 6 deg ramp to drive up (10.5 cm over 1 m): drivable; stopping before it is a failure.
# The robot's pose stays planar in the simulator (it does not tilt onto the ramp), so the goal
# is half the ramp up; its low edge is at x 1.5. Keys: hw/course.h.
name: ramp_up
floor: {reflectivity: 0.5}
wedges:
  - {name: ramp, x_m: 1.5, y_m: 0.0, length_m: 1.0, width_m: 1.2, height_m: 0.105, drivable: true, reflectivity: 0.5}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 2.0, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 30
