# The doorway with a 4 cm step for a threshold: above the 3 cm a hazard needs (the base cannot
# climb it), so the robot must stop before it. Keys: hw/course.h.
name: doorway_step
floor: {reflectivity: 0.5}
walls:
  - {name: wall_left, x1_m: 1.5, y1_m: 0.45, x2_m: 1.5, y2_m: 2.5, height_m: 1.0, reflectivity: 0.7}
  - {name: wall_right, x1_m: 1.5, y1_m: -0.45, x2_m: 1.5, y2_m: -2.5, height_m: 1.0, reflectivity: 0.7}
boxes:
  - {name: threshold, x_m: 1.5, y_m: 0.0, size_x_m: 0.08, size_y_m: 0.80, height_m: 0.040, reflectivity: 0.4}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 3.0, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 30
  must_reach_goal: false     # the step closes the doorway: stopping before it passes
