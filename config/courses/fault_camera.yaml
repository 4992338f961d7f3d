# A sensor fault mid-drive: the left camera dies 2 s in, 1 m before a 15 cm cube the laser does
# not see. Its view is then reported blocked and the speed halved (docs/safety.md): the robot
# must stop or slow down before contact. Keys: hw/course.h.
name: fault_camera
floor: {reflectivity: 0.5}
boxes:
  - {name: low_box, x_m: 1.60, y_m: 0.05, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.12, reflectivity: 0.6}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 3.0, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 30
  must_reach_goal: false     # with a camera out, stopping short passes
  fault: {at_s: 2.0, kind: camera_dies, camera: left}
