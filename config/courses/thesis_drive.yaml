# The thesis's test drive (5.4): at 400 mm/s with set A through an area with styrofoam cubes,
# books, shoes, a 6 cm tin and a tape measure. Everything was avoided, except small objects
# under about 5 cm that fell into the cameras' side blind zones after braking.
# Keys: hw/course.h (a scene, hw/scene.h, and its course).
name: thesis_drive
floor: {reflectivity: 0.5}
boxes:
  - {name: cube_1, x_m: 1.20, y_m: 0.05, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15, reflectivity: 0.9}
  - {name: cube_2, x_m: 2.60, y_m: -0.35, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15, reflectivity: 0.9}
  - {name: book, x_m: 1.90, y_m: -0.30, size_x_m: 0.24, size_y_m: 0.17, height_m: 0.04, yaw_deg: 20, reflectivity: 0.3}
  - {name: shoe_left, x_m: 3.20, y_m: 0.30, size_x_m: 0.28, size_y_m: 0.10, height_m: 0.11, yaw_deg: 10, reflectivity: 0.2}
  - {name: shoe_right, x_m: 3.25, y_m: 0.45, size_x_m: 0.28, size_y_m: 0.10, height_m: 0.11, yaw_deg: 15, reflectivity: 0.2}
  - {name: tape_measure, x_m: 2.20, y_m: 0.35, size_x_m: 0.07, size_y_m: 0.07, height_m: 0.04, material: black, reflectivity: 0.1}
cylinders:
  - {name: tin, x_m: 3.70, y_m: -0.10, radius_m: 0.06, height_m: 0.06, material: specular, specular_reflectance: 0.8, reflectivity: 0.05}
course:
  start: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}
  waypoints:
    - {x_m: 4.6, y_m: 0.0}
  speed_mps: 0.4
  time_limit_s: 60
