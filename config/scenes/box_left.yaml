# One white 15 cm styrofoam cube 25 cm in front of the robot, in front of the left camera
# (thesis chapter 5: "objects stand 25 cm in front of the robot"). Base frame, metres; the
# robot front is at x = 0.25 m. Keys: hw/scene.h.
name: box_left
floor: {reflectivity: 0.5}
boxes:
  - name: styrofoam_cube
    x_m: 0.575                   # front face at 0.50: 25 cm ahead of the robot front
    y_m: 0.16                    # left of the left camera's optical axis (y 0.115 here)
    size_x_m: 0.15
    size_y_m: 0.15
    height_m: 0.15
    reflectivity: 0.9
