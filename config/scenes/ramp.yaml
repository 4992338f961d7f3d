# Thesis scene "ramp" (Fig. 5.1(e)): a drivable incline of about 10 deg starting 25 cm in
# front of the robot, rising away from it, wider than the view. The ground truth treats it as
# free floor (drivable: true); a floor-calibration classifier sees it as an obstacle (thesis
# sets A and B: fail). Keys: hw/scene.h.
name: ramp
floor: {reflectivity: 0.5}
wedges:
  - name: ramp
    x_m: 0.50                    # low edge 25 cm ahead of the robot front
    y_m: 0.0
    yaw_deg: 0                   # rising straight ahead
    length_m: 1.0
    width_m: 1.2
    height_m: 0.176              # 1.0 m * tan(10 deg)
    drivable: true
    reflectivity: 0.5
