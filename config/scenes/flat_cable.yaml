# A flat cable: a black power cable of 1.5 cm diameter lying across the path 25 cm in front of the
# robot. Below the 3 cm a hazard must have (hw/ground_truth.h): not a hazard, so every obstacle
# beam on it is a false one (the robot may drive over it). Keys: hw/scene.h.
name: flat_cable
floor: {reflectivity: 0.5}
lying_cylinders:
  - name: cable
    x_m: 0.5075                  # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.0075
    length_m: 1.5                # across the whole view
    yaw_deg: 90
    material: black
    reflectivity: 0.15
