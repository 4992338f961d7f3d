# Free floor (reflectivity 0.5, the covering the floor model is calibrated on) with four flat
# mats of other coverings lying on it, 3 mm thick: far below any hazard, so the ground truth
# is free floor and every blocked beam is false. A real floor is not one colour. The darker
# a surface, the shorter the camera reads it (the amplitude-dependent error, thesis 3.1.3.2;
# docs/simulator.md), and the floor model knows only its own covering (thesis Table 4.7), so a
# dark mat reads as standing above the floor (docs/evaluation.md). Keys: hw/scene.h.
name: floor_mats
floor: {reflectivity: 0.5}
boxes:
  - {name: dark_mat, x_m: 0.55, y_m: 0.15, size_x_m: 0.30, size_y_m: 0.25, height_m: 0.003, reflectivity: 0.15}
  - {name: grey_mat, x_m: 0.85, y_m: -0.15, size_x_m: 0.25, size_y_m: 0.30, height_m: 0.003, reflectivity: 0.3}
  - {name: white_mat, x_m: 0.50, y_m: -0.20, size_x_m: 0.20, size_y_m: 0.20, height_m: 0.003, reflectivity: 0.85}
  - {name: black_mat, x_m: 0.80, y_m: 0.20, size_x_m: 0.20, size_y_m: 0.20, height_m: 0.003, reflectivity: 0.05, material: black}
