# The "ramp" scene's incline starting 45 cm in front of the robot instead of 25 cm: the view
# the robot has of a ramp while it drives towards it. Only the incline's farther part reads
# above the floor window there, so fewer of its pixels support a plane than in "ramp" (the
# thesis did not test it; docs/evaluation.md). Drivable: the ground truth treats it as free
# floor. Keys: hw/scene.h.
name: ramp_far
floor: {reflectivity: 0.5}
wedges:
  - name: ramp
    x_m: 0.70                    # low edge 45 cm ahead of the robot front
    y_m: 0.0
    yaw_deg: 0                   # rising straight ahead
    length_m: 1.0
    width_m: 1.2
    height_m: 0.176              # 1.0 m * tan(10 deg)
    drivable: true
    reflectivity: 0.5
