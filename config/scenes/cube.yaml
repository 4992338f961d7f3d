# Thesis scene "cube" (Fig. 5.1(a), Table 5.1): a white styrofoam cube of 15 cm edge, 25 cm in
# front of the robot, straight ahead where both cameras' views overlap. Base frame, metres;
# the robot front is at x = 0.25 m (docs/robot.md). Keys: hw/scene.h.
name: cube
floor: {reflectivity: 0.5}
boxes:
  - name: styrofoam_cube
    x_m: 0.575                   # front face at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    size_x_m: 0.15
    size_y_m: 0.15
    height_m: 0.15
    reflectivity: 0.9            # white styrofoam
