# A curb going down: the floor ends 25 cm in front of the robot and continues 12 cm lower, across
# the whole width (a kerb, a loading dock's edge at small scale). The near edge is the hazard;
# the lower level is not reachable. Base frame, metres. Keys: hw/scene.h.
name: curb_drop
floor: {reflectivity: 0.5}
drops:
  - {x_min_m: 0.50, x_max_m: 4.00, y_min_m: -3.0, y_max_m: 3.0, depth_m: 0.12}
