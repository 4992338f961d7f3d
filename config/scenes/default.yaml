# The main demo scene: the thesis's test objects (SPEC §6) in front of the robot, a stairway
# going down on the right, and room walls for the laser. Base frame (REP-103): x forward,
# y left, z up, metres, angles in degrees; the robot stands at the origin, its front at
# x = 0.25 m. With the default robot the cameras see the floor from about x = 0.36 to 1.04 m,
# y = -0.21 .. 0.21 at the near edge and -0.38 .. 0.38 at the far edge, the two views meeting
# straight ahead (docs/robot.md). The objects stand about where the thesis put them, 25-40 cm
# ahead of the robot front. Keys: hw/scene.h.
name: default

floor: {reflectivity: 0.5}       # light grey floor covering

boxes:
  - name: styrofoam_cube         # white styrofoam cube, 15 cm edge (thesis "cube")
    x_m: 0.575                   # front face at 0.50: 25 cm ahead of the robot front
    y_m: 0.15                    # in front of the left camera
    size_x_m: 0.15
    size_y_m: 0.15
    height_m: 0.15
    yaw_deg: 0
    reflectivity: 0.9

tubes:
  - name: tape_roll              # roll of tape: h 50 mm, outer d 102 mm, inner d 76 mm
    x_m: 0.551                   # front at 0.50: 25 cm ahead of the robot front
    y_m: -0.12                   # in front of the right camera
    outer_radius_m: 0.051
    inner_radius_m: 0.038
    height_m: 0.05
    reflectivity: 0.4

lying_cylinders:
  - name: pencil_case            # black pencil case lying: d 61 mm, l 20 cm
    x_m: 0.65                    # 40 cm ahead of the robot front, right of the tape
    y_m: -0.30
    radius_m: 0.0305
    length_m: 0.20
    yaw_deg: 90                  # lying across the robot's path
    reflectivity: 0.15           # black to the eye; black plastics return 10-20 % at 870 nm
                                 # (the thesis saw it under set A; at 0.05 dL > 0.4 hides it)

# A stairway going down on the right, its first edge 65 cm ahead of the robot front: steps of
# 18 cm rise and 28 cm run, then a landing. Each step is a rectangle one step deeper than the
# one before.
drops:
  - {x_min_m: 0.90, x_max_m: 1.18, y_min_m: -1.90, y_max_m: -0.05, depth_m: 0.18}
  - {x_min_m: 1.18, x_max_m: 1.46, y_min_m: -1.90, y_max_m: -0.05, depth_m: 0.36}
  - {x_min_m: 1.46, x_max_m: 1.74, y_min_m: -1.90, y_max_m: -0.05, depth_m: 0.54}
  - {x_min_m: 1.74, x_max_m: 2.90, y_min_m: -1.90, y_max_m: -0.05, depth_m: 0.72}

# Room walls, 0.8 m high, so the laser (scan plane 0.30 m) sees something. The segment is the
# wall's centre line; thickness is split across it.
walls:
  - {name: front_wall, x1_m: 3.0, y1_m: -2.0, x2_m: 3.0, y2_m: 2.0, height_m: 0.8,
     thickness_m: 0.1, reflectivity: 0.6}
  - {name: left_wall, x1_m: -0.5, y1_m: 2.0, x2_m: 3.0, y2_m: 2.0, height_m: 0.8,
     thickness_m: 0.1, reflectivity: 0.6}
  - {name: right_wall, x1_m: -0.5, y1_m: -2.0, x2_m: 3.0, y2_m: -2.0, height_m: 0.8,
     thickness_m: 0.1, reflectivity: 0.6}
