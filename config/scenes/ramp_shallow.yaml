# A shallow drivable ramp of 6 deg (a wheelchair ramp is at most about 5-7 deg) starting 25 cm in
# front of the robot, wider than the view. Free floor in the ground truth (drivable: true): every
# obstacle beam on it is a false one. Keys: hw/scene.h.
name: ramp_shallow
floor: {reflectivity: 0.5}
wedges:
  - name: ramp
    x_m: 0.50                    # low edge 25 cm ahead of the robot front
    y_m: 0.0
    yaw_deg: 0                   # rising straight ahead
    length_m: 1.0
    width_m: 1.2
    height_m: 0.105              # 1.0 m * tan(6 deg)
    drivable: true
    reflectivity: 0.5
