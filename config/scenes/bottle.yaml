# Thesis scene "bottle" (Fig. 5.2(c)): a clear 0.5 l plastic bottle (d 65 mm, 19 cm to the
# shoulder) 25 cm in front of the robot, with an opaque cap. The body passes almost all the
# light, so its pixels read the floor behind it; only the cap is seen. Keys: hw/scene.h.
name: bottle
floor: {reflectivity: 0.5}
cylinders:
  - name: bottle
    x_m: 0.5325                  # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.0325
    height_m: 0.19
    material: transparent
    reflectivity: 0.03
    transmittance: 0.9
  - name: cap                    # resting on the bottle
    x_m: 0.5325
    y_m: 0.0
    z_m: 0.19
    radius_m: 0.014
    height_m: 0.02
    reflectivity: 0.4
