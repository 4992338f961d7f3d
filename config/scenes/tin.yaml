# Thesis scene "tin" (Fig. 5.2(b)): a polished, specular round cookie tin, 20 cm across and
# 10 cm high, 25 cm in front of the robot. Its side mirrors the camera rays down onto the floor
# and its lid mirrors them up into the empty room, so its pixels read what it reflects (or
# nothing): the measurements do not resemble the tin. Keys: hw/scene.h.
name: tin
floor: {reflectivity: 0.5}
cylinders:
  - name: cookie_tin
    x_m: 0.60                    # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.10
    height_m: 0.10
    material: specular
    specular_reflectance: 0.8
    reflectivity: 0.05           # what the polish scatters diffusely
