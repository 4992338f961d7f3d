# A door threshold: a wooden strip 3.5 cm high and 6 cm deep lying across the whole path 25 cm
# in front of the robot. Above the 3 cm a hazard must have (hw/ground_truth.h), so every beam
# that crosses it is a hazard; low enough that only the cameras see it, never the laser.
# Base frame, metres. Keys: hw/scene.h.
name: door_threshold
floor: {reflectivity: 0.5}
boxes:
  - name: threshold
    x_m: 0.53                    # front face at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    size_x_m: 0.06
    size_y_m: 0.90               # a door's width
    height_m: 0.035
    reflectivity: 0.45           # varnished wood
