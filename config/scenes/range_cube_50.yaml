# Thesis range test (5.1.4, set B): the white 15 cm styrofoam cube 50 cm in front of the robot,
# straight ahead. The thesis found it at 50 cm and lost it at 80 cm, where its readings were
# too uncertain to tell from the floor. Keys: hw/scene.h.
name: range_cube_50
floor: {reflectivity: 0.5}
boxes:
  - name: styrofoam_cube
    x_m: 0.825                   # front face at 0.75: 50 cm ahead of the robot front
    y_m: 0.0
    size_x_m: 0.15
    size_y_m: 0.15
    height_m: 0.15
    reflectivity: 0.9
