# A narrow passage (0.7 m between walls the laser sees) with a shoe lying in it, under the
# laser's plane: only the cameras see it; the robot must stop before it. Keys: hw/course.h.
name: narrow_passage
floor: {reflectivity: 0.5}
walls:
  - {name: wall_left, x1_m: 0.8, y1_m: 0.35, x2_m: 3.0, y2_m: 0.35, height_m: 0.6, reflectivity: 0.7}
  - {name: wall_right, x1_m: 0.8, y1_m: -0.35, x2_m: 3.0, y2_m: -0.35, height_m: 0.6, reflectivity: 0.7}
boxes:
  - {name: shoe, x_m: 1.70, y_m: 0.05, size_x_m: 0.28, size_y_m: 0.10, height_m: 0.11, yaw_deg: 10, reflectivity: 0.2}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 3.4, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 30
  must_reach_goal: false     # the shoe blocks the passage: stopping before it passes
