# Thesis scene "pencil case" (Fig. 5.1(c), Table 5.1): a black cylindrical pencil case, d 61 mm,
# l 20 cm, lying across the robot's path 25 cm in front of it. Black plastics return 10-20 %
# at the cameras' 870 nm; the thesis saw it under set A with weak top points ("because the
# pencil case is black"). Keys: hw/scene.h.
name: pencil_case
floor: {reflectivity: 0.5}
lying_cylinders:
  - name: pencil_case
    x_m: 0.5305                  # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.0305
    length_m: 0.20
    yaw_deg: 90                  # lying across the path
    material: black
    reflectivity: 0.15
