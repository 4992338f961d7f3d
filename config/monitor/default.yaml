# The operator monitor's display options (tofguard snapshot|monitor --monitor-config FILE),
# every key with its built-in default. The colour ranges are fixed, never fitted to a frame, so
# that one depth has one colour in every frame and on every operator's screen.
depth_min_m: 0.0        # turbo's first colour (dark blue)
depth_max_m: 1.5        # turbo's last colour (dark red); farther readings clamp to it
class_opacity: 0.75     # the classification over depth: 0 = depth only, 1 = classes only
top_down_range_m: 2.0   # metres ahead of the robot's origin shown in the top-down view
depth_colormap: turbo   # the depth image's colours: turbo, viridis or grey
first_image: depth      # a camera panel's first image: depth, or amplitude in grey
amplitude_min: 1.0      # amplitude shown black, raw sensor units (log scale)
amplitude_max: 1000.0   # amplitude shown white
