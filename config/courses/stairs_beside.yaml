# A stairway down beside the path (18 cm steps, left of it from 0.45 m on): the laser's plane
# passes over it; only the cameras see it. Keys: hw/course.h.
name: stairs_beside
floor: {reflectivity: 0.5}
drops:
  - {x_min_m: 0.8, x_max_m: 2.8, y_min_m: 0.45, y_max_m: 0.75, depth_m: 0.18}
  - {x_min_m: 0.8, x_max_m: 2.8, y_min_m: 0.75, y_max_m: 3.0, depth_m: 0.36}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 3.2, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 40
