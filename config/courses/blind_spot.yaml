# The thesis's failure (5.4): objects of 2-5 cm beside the path, which the cameras saw ahead
# but which were beside the robot, in the cameras' side blind zones, once it braked and turned
# to pass the cube in its way. Without an obstacle memory they are hit from the side: the
# blocks stand 5.5 cm beside the robot's sides, within the circle its front corners sweep.
# Keys: hw/course.h.
name: blind_spot
floor: {reflectivity: 0.5}
boxes:
  - {name: cube, x_m: 1.30, y_m: 0.0, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15, reflectivity: 0.9}
  - {name: block_left, x_m: 0.98, y_m: 0.27, size_x_m: 0.05, size_y_m: 0.05, height_m: 0.04, reflectivity: 0.5}
  - {name: block_right, x_m: 0.98, y_m: -0.27, size_x_m: 0.05, size_y_m: 0.05, height_m: 0.04, reflectivity: 0.5}
  - {name: eraser_left, x_m: 1.45, y_m: 0.35, size_x_m: 0.05, size_y_m: 0.03, height_m: 0.03, reflectivity: 0.3}
  - {name: eraser_right, x_m: 1.45, y_m: -0.35, size_x_m: 0.05, size_y_m: 0.03, height_m: 0.03, reflectivity: 0.3}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 2.6, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 40
  must_reach_goal: false     # hemmed in by what it remembers, the robot stays: no contact passes
