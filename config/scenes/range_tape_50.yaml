# Thesis range test (5.1.4, set B): the roll of tape (h 50 mm, outer d 102 mm) 50 cm in front
# of the robot, straight ahead. The thesis lost it there: only a few of the left camera's
# points were obstacles. Keys: hw/scene.h.
name: range_tape_50
floor: {reflectivity: 0.5}
tubes:
  - name: tape_roll
    x_m: 0.801                   # front at 0.75: 50 cm ahead of the robot front
    y_m: 0.0
    outer_radius_m: 0.051
    inner_radius_m: 0.038
    height_m: 0.05
    reflectivity: 0.4
