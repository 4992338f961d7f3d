# Free, flat floor of another covering than the one the cameras were calibrated on
# (flat_floor.yaml, reflectivity 0.5): bright tiles. Thesis Table 4.7: after changing the
# floor covering, the floor calibration's relative error rose to 7 %, because the amplitude-
# dependent part of the systematic error changes with the floor's reflectivity. The run's floor
# model is made on the covering of reflectivity 0.5 (calibration_reflectivity), then the robot
# drives on this one. Keys: hw/scene.h.
name: floor_covering
floor: {reflectivity: 0.8, calibration_reflectivity: 0.5}
