// The monitor's fixed colours: the depth ramp (turbo), the dL ramp (viridis), the
// classification palette and one colour per sensor. Every mapping is a pure function of the
// value and a fixed range, never of the frame's content, so the same depth has the same colour
// in every frame. Colours are 8-bit RGBA.
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "core/types.h"

namespace tofguard::monitor {

struct Rgba {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  uint8_t a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

using RgbaImage = cv::Mat_<cv::Vec4b>;  // channels in R, G, B, A order

// No reading (NaN distance or dL): a neutral grey, which neither turbo nor viridis contains.
inline constexpr Rgba kNoReadingColor{128, 128, 128, 255};
// dL above the threshold, in the dL view and the classification alike.
inline constexpr Rgba kUnreliableColor{255, 150, 0, 255};

// The depth ramps: OpenCV's turbo or viridis (256 entries) or a grey ramp.
enum class Ramp : uint8_t { kTurbo, kViridis, kGrey };
Rgba RampAt(Ramp ramp, double t);

// `ramp` (default turbo) over [min_m, max_m]: its first colour at min_m, its last at max_m,
// clamped at both ends; NaN and infinite distances are kNoReadingColor.
Rgba DepthColor(float distance_m, double min_m, double max_m, Ramp ramp = Ramp::kTurbo);
void ColorizeDepth(const cv::Mat_<float>& distance_m, double min_m, double max_m, RgbaImage* out,
                   Ramp ramp = Ramp::kTurbo);
// Amplitude in grey on a log scale, black at min and below, white at max and above; none (0,
// negative or NaN) is kNoReadingColor.
Rgba AmplitudeColor(float amplitude, double min, double max);
void ColorizeAmplitude(const cv::Mat_<float>& amplitude, double min, double max, RgbaImage* out);

// Viridis over [0, threshold_m] for reliable pixels; above the threshold kUnreliableColor; NaN
// is kNoReadingColor.
Rgba UncertaintyColor(float dl_m, double threshold_m);
void ColorizeUncertainty(const cv::Mat_<float>& dl_m, double threshold_m, RgbaImage* out);

// Position `t` in [0, 1] along the ramps, for legends.
Rgba TurboAt(double t);
Rgba ViridisAt(double t);

// The classification palette; values outside PixelClass are magenta.
Rgba ClassColor(uint8_t pixel_class);
const char* ClassName(uint8_t pixel_class);
void ColorizeClasses(const cv::Mat_<uint8_t>& classes, RgbaImage* out);

// The sensors in the top-down view and the merged scan's winners.
Rgba CameraColor(int sensor_id);
inline constexpr Rgba kLaserColor{235, 235, 235, 255};
inline constexpr Rgba kTruthColor{255, 60, 200, 255};
// A stale or refused source's points, and the merged scan's blocked placeholders.
inline constexpr Rgba kStaleColor{110, 110, 110, 255};
// The governor's detection distance ahead of the robot, dashed in the top-down view.
inline constexpr Rgba kDetectionColor{255, 80, 80, 230};
Rgba SourceColor(BeamSource source);

}  // namespace tofguard::monitor
