# Free, flat floor and nothing else: what floor calibration records (thesis 4.5.5.2), and the
# scene in which every camera pixel should classify as floor and the truth is +inf everywhere.
# Keys: hw/scene.h.
name: flat_floor
floor: {reflectivity: 0.5}       # light grey floor covering
