# The "ramp" scene's incline starting 15 cm in front of the robot instead of 25 cm: the view
# just before the robot drives onto it. The incline fills most of the view, so most of the
# pixels the frame's range offset is estimated from are on it, not on the floor
# (docs/evaluation.md). Drivable: the ground truth treats it as free floor. Keys: hw/scene.h.
name: ramp_near
floor: {reflectivity: 0.5}
wedges:
  - name: ramp
    x_m: 0.40                    # low edge 15 cm ahead of the robot front
    y_m: 0.0
    yaw_deg: 0                   # rising straight ahead
    length_m: 1.0
    width_m: 1.2
    height_m: 0.176              # 1.0 m * tan(10 deg)
    drivable: true
    reflectivity: 0.5
