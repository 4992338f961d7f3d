# Thesis scene "corner" (Fig. 5.1(f), 5.1.1): a concave wall corner 40 cm in front of the robot
# (the walls' inner faces meet at x = 0.65 m), the walls running off at +/-45 deg, painted
# white in satin paint: 70 % diffuse and a 15 % mirror component. Multipath between the walls
# and the floor makes the floor in front of the corner read long (up to 2 %, most at the foot
# of the walls) and the walls read long; the thesis saw a false obstacle about 20 cm in front
# of the robot under set A, more under set B, and one 7 cm in front of the wall under set C.
# Each wall's centre line is its inner face moved 5 cm (half its thickness) away from the
# robot. Keys: hw/scene.h.
name: corner
floor: {reflectivity: 0.5}
walls:
  - {name: left_wall, x1_m: 0.68536, y1_m: -0.03536, x2_m: 2.18536, y2_m: 1.46464,
     height_m: 0.8, thickness_m: 0.1, reflectivity: 0.7, material: specular,
     specular_reflectance: 0.15}
  - {name: right_wall, x1_m: 0.68536, y1_m: 0.03536, x2_m: 2.18536, y2_m: -1.46464,
     height_m: 0.8, thickness_m: 0.1, reflectivity: 0.7, material: specular,
     specular_reflectance: 0.15}
