# Thesis range test (5.1.4, set B): the white 15 cm styrofoam cube 80 cm in front of the robot,
# straight ahead. The thesis found it at 50 cm and lost it at 80 cm, where its readings were
# too uncertain to tell from the floor. With the default robot the cube's front lies just past
# the far edge of the floor view (79 cm ahead, docs/robot.md), so it is out of view.
# Keys: hw/scene.h.
name: range_cube_80
floor: {reflectivity: 0.5}
boxes:
  - name: styrofoam_cube
    x_m: 1.125                   # front face at 1.05: 80 cm ahead of the robot front
    y_m: 0.0
    size_x_m: 0.15
    size_y_m: 0.15
    height_m: 0.15
    reflectivity: 0.9
