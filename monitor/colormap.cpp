#include "monitor/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace tofguard::monitor {

namespace {

using Lut = std::array<Rgba, 256>;

Lut MakeLut(int colormap) {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, colormap);
  Lut lut;
  for (int i = 0; i < 256; ++i) {
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, i);
    lut[i] = Rgba{c[2], c[1], c[0], 255};
  }
  return lut;
}

const Lut& Turbo() {
  static const Lut lut = MakeLut(cv::COLORMAP_TURBO);
  return lut;
}

const Lut& Viridis() {
  static const Lut lut = MakeLut(cv::COLORMAP_VIRIDIS);
  return lut;
}

int LutIndex(double t) { return static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0)); }

cv::Vec4b Vec(Rgba c) { return {c.r, c.g, c.b, c.a}; }

// Grey level g in [0, 255], never the no-reading grey itself (128 becomes 129).
Rgba Grey(int g) {
  const auto v = static_cast<uint8_t>(g == 128 ? 129 : g);
  return Rgba{v, v, v, 255};
}

constexpr std::array<Rgba, kPixelClassCount> kClassColors = {{
    {40, 40, 40, 255},    // kNoReturn: near black
    kUnreliableColor,     // kUnreliable
    {40, 170, 70, 255},   // kFloor: green
    {225, 30, 30, 255},   // kObstacle: red
    {160, 70, 255, 255},  // kNegative: violet
}};
constexpr std::array<const char*, kPixelClassCount> kClassNames = {"no return", "unreliable",
                                                                   "floor", "obstacle", "drop"};

}  // namespace

Rgba TurboAt(double t) { return Turbo()[LutIndex(t)]; }
Rgba ViridisAt(double t) { return Viridis()[LutIndex(t)]; }

Rgba RampAt(Ramp ramp, double t) {
  switch (ramp) {
    case Ramp::kTurbo:
      return TurboAt(t);
    case Ramp::kViridis:
      return ViridisAt(t);
    case Ramp::kGrey:
      // From a dark grey, not black, so that the nearest depth is not taken for a dark pixel.
      return Grey(20 + static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 235.0)));
  }
  return TurboAt(t);
}

Rgba DepthColor(float distance_m, double min_m, double max_m, Ramp ramp) {
  if (!std::isfinite(distance_m)) return kNoReadingColor;
  return RampAt(ramp, (distance_m - min_m) / (max_m - min_m));
}

Rgba AmplitudeColor(float amplitude, double min, double max) {
  if (!(amplitude > 0.0f) || !std::isfinite(amplitude)) return kNoReadingColor;
  const double t = std::log(amplitude / min) / std::log(max / min);
  return Grey(static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0)));
}

void ColorizeAmplitude(const cv::Mat_<float>& amplitude, double min, double max, RgbaImage* out) {
  out->create(amplitude.size());
  for (int v = 0; v < amplitude.rows; ++v) {
    for (int u = 0; u < amplitude.cols; ++u) {
      (*out)(v, u) = Vec(AmplitudeColor(amplitude(v, u), min, max));
    }
  }
}

void ColorizeDepth(const cv::Mat_<float>& distance_m, double min_m, double max_m, RgbaImage* out,
                   Ramp ramp) {
  out->create(distance_m.size());
  for (int v = 0; v < distance_m.rows; ++v) {
    for (int u = 0; u < distance_m.cols; ++u) {
      (*out)(v, u) = Vec(DepthColor(distance_m(v, u), min_m, max_m, ramp));
    }
  }
}

Rgba UncertaintyColor(float dl_m, double threshold_m) {
  if (std::isnan(dl_m)) return kNoReadingColor;
  if (dl_m > threshold_m) return kUnreliableColor;
  return ViridisAt(dl_m / threshold_m);
}

void ColorizeUncertainty(const cv::Mat_<float>& dl_m, double threshold_m, RgbaImage* out) {
  out->create(dl_m.size());
  for (int v = 0; v < dl_m.rows; ++v) {
    for (int u = 0; u < dl_m.cols; ++u) {
      (*out)(v, u) = Vec(UncertaintyColor(dl_m(v, u), threshold_m));
    }
  }
}

Rgba ClassColor(uint8_t pixel_class) {
  return pixel_class < kPixelClassCount ? kClassColors[pixel_class] : Rgba{255, 0, 255, 255};
}

const char* ClassName(uint8_t pixel_class) {
  return pixel_class < kPixelClassCount ? kClassNames[pixel_class] : "invalid";
}

void ColorizeClasses(const cv::Mat_<uint8_t>& classes, RgbaImage* out) {
  out->create(classes.size());
  for (int v = 0; v < classes.rows; ++v) {
    for (int u = 0; u < classes.cols; ++u) (*out)(v, u) = Vec(ClassColor(classes(v, u)));
  }
}

Rgba CameraColor(int sensor_id) {
  // Sky blue, amber, light green, violet: apart from each other, the laser's white and the
  // hazards' magenta.
  static const Rgba kColors[kMaxCameras] = {
      {0, 190, 255, 255}, {255, 200, 0, 255}, {120, 220, 80, 255}, {190, 130, 255, 255}};
  return kColors[std::clamp(sensor_id, 0, kMaxCameras - 1)];
}

Rgba SourceColor(BeamSource source) {
  if (source == BeamSource::kLaser) return kLaserColor;
  if (CameraOf(source) >= 0) return CameraColor(CameraOf(source));
  return {90, 90, 90, 255};
}

}  // namespace tofguard::monitor
