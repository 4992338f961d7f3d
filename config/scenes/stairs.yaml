# A stairway going down across the whole width, its first edge 20 cm ahead of the robot front
# (x = 0.45 m, inside both cameras' floor views, which start at about x = 0.37 m). Steps of
# 18 cm rise and 28 cm run, then a landing. No walls. Base frame, metres. Keys: hw/scene.h.
name: stairs
floor: {reflectivity: 0.5}
drops:
  - {x_min_m: 0.45, x_max_m: 0.73, y_min_m: -3.0, y_max_m: 3.0, depth_m: 0.18}
  - {x_min_m: 0.73, x_max_m: 1.01, y_min_m: -3.0, y_max_m: 3.0, depth_m: 0.36}
  - {x_min_m: 1.01, x_max_m: 1.29, y_min_m: -3.0, y_max_m: 3.0, depth_m: 0.54}
  - {x_min_m: 1.29, x_max_m: 4.00, y_min_m: -3.0, y_max_m: 3.0, depth_m: 0.72}
