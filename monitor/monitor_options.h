// How the monitor shows things: the fixed colour ranges, the overlay's opacity and the
// top-down view's extent. Read strictly from a small YAML file (config/monitor/default.yaml
// shows every key), so that every operator sees the same colours for the same depths.
#pragma once

#include <string>

#include "core/options.h"

namespace tofguard::monitor {

// The depth image's colour ramp, and what the first image of a camera panel shows.
enum class DepthColormap : uint8_t { kTurbo, kViridis, kGrey };
inline constexpr const char* kDepthColormapNames[] = {"turbo", "viridis", "grey"};
enum class FirstImage : uint8_t { kDepth, kAmplitude };
inline constexpr const char* kFirstImageNames[] = {"depth", "amplitude"};

struct MonitorOptions {
  double depth_min_m = 0.0;       // turbo's first colour
  double depth_max_m = 1.5;       // turbo's last colour: the cameras see the floor to about 1.1 m
  double class_opacity = 0.75;    // classification over depth; 1 = the classes alone
  double top_down_range_m = 2.0;  // metres ahead of the robot's origin in the top-down view
  DepthColormap depth_colormap = DepthColormap::kTurbo;
  FirstImage first_image = FirstImage::kDepth;
  // The amplitude image: grey on a log scale from amplitude_min (black) to amplitude_max (white),
  // raw sensor units; ToF amplitudes span decades between a black mat and a white wall.
  double amplitude_min = 1.0;
  double amplitude_max = 1000.0;

  void Describe(OptionVisitor& v);  // every key once (core/options.h)
  // The first problem, naming the key, or "".
  std::string Validate() const;
};

// Parses the monitor's YAML; `source` names it in errors. Throws ConfigError.
MonitorOptions ParseMonitorOptions(const std::string& yaml_text, const std::string& source);
// Loads `path`, or the defaults when it is empty. Throws ConfigError.
MonitorOptions LoadMonitorOptions(const std::string& path);

}  // namespace tofguard::monitor
