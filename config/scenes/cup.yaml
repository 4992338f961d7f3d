# Thesis scene "cup" (Fig. 5.1(d), Table 5.1): a semi-transparent plastic cup, h 80 mm, outer
# d 78 mm (1.5 mm wall), 25 cm in front of the robot, standing upside down (as in the thesis's
# Fig. 4.20), so it is a closed thin-walled cylinder whose wall scatters back some of the
# light and lets most of the rest through; the floor seen through it mixes into the cup's
# pixels, which then read close to the floor. The thesis saw them within set A's 7 % of the
# floor (5.1.2: read as floor) and enough of them beyond set B's 3 % (5.1.3: detected); the
# wall's reflectivity and transmittance are chosen so that the ideal camera's cup pixels read
# that way (docs/simulator.md: 0 % beyond 7 %, about half beyond 3 %). Keys: hw/scene.h.
name: cup
floor: {reflectivity: 0.5}
cylinders:
  - name: cup
    x_m: 0.539                   # front at 0.50: 25 cm ahead of the robot front
    y_m: 0.0
    radius_m: 0.039
    height_m: 0.08
    material: semi_transparent
    reflectivity: 0.05
    transmittance: 0.85
