# Thesis scene "tape" (Fig. 5.1(b), Table 5.1): a roll of tape, h 50 mm, outer d 102 mm,
# inner d 76 mm, standing 25 cm in front of the robot, straight ahead. Keys: hw/scene.h.
name: tape
floor: {reflectivity: 0.5}
tubes:
  - name: tape_roll
    x_m: 0.551                   # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    outer_radius_m: 0.051
    inner_radius_m: 0.038
    height_m: 0.05
    reflectivity: 0.4
