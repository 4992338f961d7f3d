# tofguard recording: the format is docs/recording-format.md
format_version: 1
robot: robot.yaml
preset: "A"
config_source: "<embedded default robot>"
scales: {distance_per_m: 1000, amplitude: 4, intensity: 4}
