# A chair ahead: four metal legs of 2.5 cm diameter on a 42 cm square, its front legs 30 cm in
# front of the robot; the seat (45 cm up, above the cameras' floor views) is left out. The laser's
# plane (30 cm) crosses the legs. Thin objects: the 5x5 smoothing spreads a leg's range into the
# floor behind it.
# Keys: hw/scene.h.
name: chair_legs
floor: {reflectivity: 0.5}
cylinders:
  - {name: front_left, x_m: 0.5625, y_m: 0.21, radius_m: 0.0125, height_m: 0.45, reflectivity: 0.6}
  - {name: front_right, x_m: 0.5625, y_m: -0.21, radius_m: 0.0125, height_m: 0.45, reflectivity: 0.6}
  - {name: back_left, x_m: 0.9825, y_m: 0.21, radius_m: 0.0125, height_m: 0.45, reflectivity: 0.6}
  - {name: back_right, x_m: 0.9825, y_m: -0.21, radius_m: 0.0125, height_m: 0.45, reflectivity: 0.6}
