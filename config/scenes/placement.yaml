# The thesis's placement test scene (4.3, Fig. 4.4), by which it chose the mount: a red cube
# right in front 2 cm from the robot, a blue cup in the middle right and a roll of tape in the
# middle left at 35 cm, a red cylinder back left at 75 cm and a blue cube back left at 120 cm
# (distances from the robot front, x = 0.25 m). The thesis gives no sizes: cubes 10 and 15 cm,
# cup and tape as in Table 5.1, cylinder d 8 cm, h 15 cm. Red paint returns much of the
# cameras' 870 nm light, blue less. With the chosen mount everything but the far cube is seen.
# Keys: hw/scene.h.
name: placement
floor: {reflectivity: 0.5}
boxes:
  - {name: red_cube, x_m: 0.32, y_m: -0.12, size_x_m: 0.10, size_y_m: 0.10, height_m: 0.10,
     reflectivity: 0.6}
  - {name: blue_cube, x_m: 1.525, y_m: 0.20, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15,
     reflectivity: 0.4}
cylinders:
  - {name: blue_cup, x_m: 0.639, y_m: -0.07, radius_m: 0.039, height_m: 0.08, reflectivity: 0.4}
  - {name: red_cylinder, x_m: 1.04, y_m: 0.15, radius_m: 0.04, height_m: 0.15,
     reflectivity: 0.6}
tubes:
  - {name: tape_roll, x_m: 0.651, y_m: 0.07, outer_radius_m: 0.051, inner_radius_m: 0.038,
     height_m: 0.05, reflectivity: 0.4}
