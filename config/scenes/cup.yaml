# Thesis scene "cup" (Fig. 5.1(d), Table 5.1): a semi-transparent plastic cup, h 80 mm, outer
# d 78 mm (1.5 mm wall), 25 cm in front of the robot, standing upside down (as in the thesis's
# Fig. 4.20), so it is a closed thin-walled cylinder. Milky polypropylene scatters back about
# a tenth of the light and lets most of the rest through; the floor seen through it mixes
# into the cup's pixels, which then read close to the floor (set A: missed). Keys: hw/scene.h.
name: cup
floor: {reflectivity: 0.5}
cylinders:
  - name: cup
    x_m: 0.539                   # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.039
    height_m: 0.08
    material: semi_transparent
    reflectivity: 0.12
    transmittance: 0.7
