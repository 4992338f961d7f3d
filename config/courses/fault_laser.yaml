# A sensor fault mid-drive: the laser freezes 2 s in (it repeats its last scan), with a wall
# 2.6 m ahead that only the laser sees. The frozen scan is refused and the fail-safe stops the
# robot (docs/safety.md): it must stop before contact. Keys: hw/course.h.
name: fault_laser
floor: {reflectivity: 0.5}
walls:
  - {name: wall, x1_m: 2.6, y1_m: -1.0, x2_m: 2.6, y2_m: 1.0, height_m: 1.0, reflectivity: 0.7}
course:
  start: {x_m: 0.0, y_m: 0.0}
  waypoints:
    - {x_m: 3.5, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 30
  must_reach_goal: false     # the wall is in the way: stopping is the pass
  fault: {at_s: 2.0, kind: laser_freezes}
