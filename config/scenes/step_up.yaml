# A step up: a stair's first step, 16 cm high, across the whole width, its riser 25 cm in front
# of the robot and its tread running 2 m on. Lower than the laser's plane at the riser (the laser
# sees it only if mounted below 16 cm); a hazard on every beam that reaches it. Keys: hw/scene.h.
name: step_up
floor: {reflectivity: 0.5}
boxes:
  - name: step
    x_m: 1.50                    # riser at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    size_x_m: 2.0
    size_y_m: 6.0
    height_m: 0.16
    reflectivity: 0.5
