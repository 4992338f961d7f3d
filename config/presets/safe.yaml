# The robot's default (issue 22): preset `slope` (config/presets/slope.yaml, everything beyond
# the thesis that made it miss less than set A), plus the detection of what every preset
# missed. On every scene of the catalog and every approach it misses no more hazard beams than
# set A and has fewer false beams in all (docs/evaluation.md, "The default against set A"; a
# test holds it). Any option can be overridden in the robot config or with --set.
description: "safe (the default): slope, and what no preset found before"
base: slope
