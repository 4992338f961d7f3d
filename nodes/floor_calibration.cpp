#include "nodes/floor_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "core/types.h"
#include "nodes/floor_simple.h"

namespace tofguard::nodes {

namespace {

constexpr double kMountToleranceM = 0.005;
constexpr double kMountToleranceRad = 0.2 * M_PI / 180.0;
constexpr double kRelativeTolerance = 0.005;
constexpr double kPrincipalPointTolerancePx = 0.5;
constexpr double kDistortionTolerance = 0.001;

bool Near(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

bool NearRelative(double a, double b) {
  return std::abs(a - b) <= kRelativeTolerance * std::max(std::abs(a), std::abs(b));
}

std::string Differs(const char* what, double model, double configured, const char* unit) {
  char text[160];
  const char* space = *unit != '\0' ? " " : "";
  std::snprintf(text, sizeof(text), "%s %.4g%s%s in the model, %.4g%s%s configured", what, model,
                space, unit, configured, space, unit);
  return text;
}

}  // namespace

FloorModelKey FloorModelKey::Of(const CameraConfig& camera) {
  FloorModelKey k;
  k.camera = camera.name;
  k.sensor_id = camera.sensor_id;
  k.width = camera.intrinsics.width;
  k.height = camera.intrinsics.height;
  k.fx_px = camera.intrinsics.fx();
  k.fy_px = camera.intrinsics.fy();
  k.cx_px = camera.intrinsics.cx();
  k.cy_px = camera.intrinsics.cy();
  k.distortion = camera.intrinsics.distortion;
  k.rotation_deg = camera.intrinsics.rotation_deg;
  k.mirror = camera.intrinsics.mirror;
  k.mount = camera.mount;
  k.integration_s = camera.integration_s;
  k.modulation_hz = camera.modulation_hz;
  return k;
}

std::string FloorModelKey::Mismatch(const FloorModelKey& c) const {
  if (camera != c.camera) return "made for camera '" + camera + "', not '" + c.camera + "'";
  if (sensor_id != c.sensor_id) {
    return "sensor id " + std::to_string(sensor_id) + " in the model, " +
           std::to_string(c.sensor_id) + " configured";
  }
  if (width != c.width || height != c.height) {
    return "resolution " + std::to_string(width) + "x" + std::to_string(height) +
           " in the model, " + std::to_string(c.width) + "x" + std::to_string(c.height) +
           " configured";
  }
  if (!NearRelative(fx_px, c.fx_px)) return Differs("focal length fx", fx_px, c.fx_px, "px");
  if (!NearRelative(fy_px, c.fy_px)) return Differs("focal length fy", fy_px, c.fy_px, "px");
  if (!Near(cx_px, c.cx_px, kPrincipalPointTolerancePx)) {
    return Differs("principal point cx", cx_px, c.cx_px, "px");
  }
  if (!Near(cy_px, c.cy_px, kPrincipalPointTolerancePx)) {
    return Differs("principal point cy", cy_px, c.cy_px, "px");
  }
  static constexpr const char* kCoefficient[] = {"distortion k1", "distortion k2", "distortion p1",
                                                 "distortion p2", "distortion k3"};
  for (size_t i = 0; i < distortion.size(); ++i) {
    if (!Near(distortion[i], c.distortion[i], kDistortionTolerance)) {
      return Differs(kCoefficient[i], distortion[i], c.distortion[i], "");
    }
  }
  if (rotation_deg != c.rotation_deg) {
    return Differs("image rotation", rotation_deg, c.rotation_deg, "deg");
  }
  if (mirror != c.mirror) {
    return std::string("image mirrored ") + (mirror ? "in the model" : "configured") + ", not " +
           (mirror ? "configured" : "in the model");
  }
  if (!NearRelative(integration_s, c.integration_s)) {
    return Differs("integration time", integration_s * 1e6, c.integration_s * 1e6, "us");
  }
  if (!NearRelative(modulation_hz, c.modulation_hz)) {
    return Differs("modulation", modulation_hz * 1e-6, c.modulation_hz * 1e-6, "MHz");
  }
  const double deg = 180.0 / M_PI;
  const struct {
    const char* name;
    double model, configured;
    bool angle;
  } axes[] = {{"mount x", mount.x_m, c.mount.x_m, false},
              {"mount y", mount.y_m, c.mount.y_m, false},
              {"mount z", mount.z_m, c.mount.z_m, false},
              {"mount yaw", mount.yaw_rad, c.mount.yaw_rad, true},
              {"mount pitch", mount.pitch_rad, c.mount.pitch_rad, true},
              {"mount roll", mount.roll_rad, c.mount.roll_rad, true}};
  for (const auto& a : axes) {
    if (a.angle && !Near(a.model, a.configured, kMountToleranceRad)) {
      return Differs(a.name, a.model * deg, a.configured * deg, "deg");
    }
    if (!a.angle && !Near(a.model, a.configured, kMountToleranceM)) {
      return Differs(a.name, a.model, a.configured, "m");
    }
  }
  return "";
}

int FloorModel::InvalidPixels() const {
  int n = 0;
  for (int v = 0; v < range_m.rows; ++v) {
    for (int u = 0; u < range_m.cols; ++u) n += std::isnan(range_m(v, u)) ? 1 : 0;
  }
  return n;
}

FloorCalibrator::FloorCalibrator(const FloorModelKey& key)
    : key_(key),
      sum_(key.height, key.width, 0.0),
      sum_sq_(key.height, key.width, 0.0),
      count_(key.height, key.width, 0),
      reliable_sum_(key.height, key.width, 0.0),
      reliable_sum_sq_(key.height, key.width, 0.0),
      reliable_dl_sum_(key.height, key.width, 0.0),
      reliable_count_(key.height, key.width, 0),
      log_amplitude_sum_(key.height, key.width, 0.0),
      amplitude_count_(key.height, key.width, 0) {}

void FloorCalibrator::AddAmplitude(const cv::Mat_<float>& amplitude) {
  CV_Assert(amplitude.rows == key_.height && amplitude.cols == key_.width &&
            amplitude_frames_ == frames_ - 1);
  for (int v = 0; v < amplitude.rows; ++v) {
    const float* a = amplitude[v];
    for (int u = 0; u < amplitude.cols; ++u) {
      if (!(a[u] > 0.0f) || !std::isfinite(a[u])) continue;
      log_amplitude_sum_(v, u) += std::log(static_cast<double>(a[u]));
      ++amplitude_count_(v, u);
    }
  }
  ++amplitude_frames_;
}

void FloorCalibrator::Add(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                          double dl_threshold_m) {
  CV_Assert(dl_m.size() == distance_m.size() && reliable_frames_ == frames_);
  Add(distance_m);
  // The frame's common offset against the first frame (its jitter, FrameFloorOffset), taken out
  // of the reliable readings: the floor test removes it from every frame, so the noise it
  // faces is the rest.
  float offset = 0.0f;
  if (reliable_frames_ == 0) {
    first_frame_ = distance_m.clone();
  } else {
    FloorOptions window;
    window.frame_offset_max_m = FloorOptions::kMaxFrameOffset;
    UncertaintyOptions reliable;
    reliable.threshold_m = dl_threshold_m;
    offset = FrameFloorOffset(distance_m, dl_m, first_frame_, window, reliable);
  }
  const float threshold = static_cast<float>(dl_threshold_m);
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      if (!std::isfinite(d[u]) || !(dl[u] <= threshold)) continue;
      const double x = d[u] - offset;
      reliable_sum_(v, u) += x;
      reliable_sum_sq_(v, u) += x * x;
      reliable_dl_sum_(v, u) += dl[u];
      ++reliable_count_(v, u);
    }
  }
  ++reliable_frames_;
}

void FloorCalibrator::Add(const cv::Mat_<float>& distance_m) {
  CV_Assert(distance_m.rows == key_.height && distance_m.cols == key_.width);
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      if (!std::isfinite(d[u])) continue;
      sum_(v, u) += d[u];
      sum_sq_(v, u) += static_cast<double>(d[u]) * d[u];
      ++count_(v, u);
    }
  }
  ++frames_;
}

FloorModel FloorCalibrator::Finish(double min_valid_share) const {
  FloorModel m;
  m.key = key_;
  m.frames = frames_;
  m.range_m.create(key_.height, key_.width);
  m.sd_m.create(key_.height, key_.width);
  const int needed = std::max(1, static_cast<int>(std::ceil(min_valid_share * frames_)));
  for (int v = 0; v < key_.height; ++v) {
    for (int u = 0; u < key_.width; ++u) {
      const int n = count_(v, u);
      if (frames_ == 0 || n < needed) {
        m.range_m(v, u) = kNaN;
        m.sd_m(v, u) = kNaN;
        continue;
      }
      const double mean = sum_(v, u) / n;
      const double var = std::max(0.0, sum_sq_(v, u) / n - mean * mean);
      m.range_m(v, u) = static_cast<float>(mean);
      m.sd_m(v, u) = static_cast<float>(std::sqrt(var));
    }
  }
  if (frames_ > 0 && reliable_frames_ == frames_) {
    m.reliable_sd_m.create(key_.height, key_.width);
    m.reliable_dl_m.create(key_.height, key_.width);
    const int half = std::max(2, (frames_ + 1) / 2);
    for (int v = 0; v < key_.height; ++v) {
      for (int u = 0; u < key_.width; ++u) {
        const int n = reliable_count_(v, u);
        if (n < half || std::isnan(m.range_m(v, u))) {
          m.reliable_sd_m(v, u) = kNaN;
          m.reliable_dl_m(v, u) = kNaN;
          continue;
        }
        const double mean = reliable_sum_(v, u) / n;
        const double var = std::max(0.0, reliable_sum_sq_(v, u) / n - mean * mean);
        m.reliable_sd_m(v, u) = static_cast<float>(std::sqrt(var));
        m.reliable_dl_m(v, u) = static_cast<float>(reliable_dl_sum_(v, u) / n);
      }
    }
  }
  if (frames_ > 0 && amplitude_frames_ > 0) {
    CV_Assert(amplitude_frames_ == frames_);
    m.log_amplitude.create(key_.height, key_.width);
    for (int v = 0; v < key_.height; ++v) {
      for (int u = 0; u < key_.width; ++u) {
        const int n = amplitude_count_(v, u);
        m.log_amplitude(v, u) =
            n < needed ? kNaN : static_cast<float>(log_amplitude_sum_(v, u) / n);
      }
    }
  }
  return m;
}

cv::Mat_<float> CalibratedFloorRange(const FloorModel& model,
                                     const cv::Mat_<float>& geometric_floor_range_m) {
  CV_Assert(model.range_m.size() == geometric_floor_range_m.size());
  cv::Mat_<float> out = geometric_floor_range_m.clone();
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      const float d = model.range_m(v, u);
      if (std::isfinite(d) && d > 0.0f) out(v, u) = d;
    }
  }
  return out;
}

cv::Mat_<float> PooledFloorNoise(const FloorModel& model, int radius) {
  CV_Assert(radius >= 0);
  const cv::Mat_<float>& sd = model.reliable_sd_m;
  if (sd.empty()) return {};
  cv::Mat_<float> out(sd.size(), kNaN);
  for (int v = 0; v < sd.rows; ++v) {
    for (int u = 0; u < sd.cols; ++u) {
      double sum_sq = 0.0;
      int n = 0;
      for (int y = std::max(0, v - radius); y <= std::min(sd.rows - 1, v + radius); ++y) {
        for (int x = std::max(0, u - radius); x <= std::min(sd.cols - 1, u + radius); ++x) {
          const double s = sd(y, x);
          if (!std::isfinite(s)) continue;
          sum_sq += s * s;
          ++n;
        }
      }
      if (n == 0) continue;
      // Never below the pixel's own: at the image border the smoothing's cut window makes a
      // pixel noisier than the neighbours it is pooled with.
      const float pooled = static_cast<float>(std::sqrt(sum_sq / n));
      out(v, u) = std::isfinite(sd(v, u)) ? std::max(pooled, sd(v, u)) : pooled;
    }
  }
  return out;
}

cv::Mat_<float> ExtrapolatedFloorRange(const FloorModel& model,
                                       const cv::Mat_<float>& geometric_floor_range_m) {
  cv::Mat_<float> out = CalibratedFloorRange(model, geometric_floor_range_m);
  const cv::Mat_<float>& sd = model.reliable_sd_m;
  if (sd.empty()) return out;
  const cv::Mat_<float>& geometry = geometric_floor_range_m;
  // The calibrated / geometric ratio of each reliably calibrated pixel, NaN elsewhere.
  cv::Mat_<float> ratio(out.size(), kNaN);
  int known = 0;
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      const float d = model.range_m(v, u), g = geometry(v, u);
      if (!std::isfinite(sd(v, u)) || !std::isfinite(d) || !std::isfinite(g) || !(g > 0.0f)) {
        continue;
      }
      ratio(v, u) = d / g;
      ++known;
    }
  }
  if (known < kExtrapolationMinPixels) return out;
  std::vector<float> found;
  const auto take = [&](int y, int x) {
    if (y >= 0 && y < out.rows && x >= 0 && x < out.cols && !std::isnan(ratio(y, x))) {
      found.push_back(ratio(y, x));
    }
  };
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      if (!std::isnan(ratio(v, u)) || !std::isfinite(geometry(v, u))) continue;
      // Squares of growing radius, one ring at a time, until one holds enough of them.
      found.clear();
      for (int r = 1; static_cast<int>(found.size()) < kExtrapolationMinPixels; ++r) {
        for (int x = u - r; x <= u + r; ++x) {
          take(v - r, x);
          take(v + r, x);
        }
        for (int y = v - r + 1; y <= v + r - 1; ++y) {
          take(y, u - r);
          take(y, u + r);
        }
      }
      const auto mid = found.begin() + static_cast<std::ptrdiff_t>(found.size() / 2);
      std::nth_element(found.begin(), mid, found.end());
      out(v, u) = geometry(v, u) * *mid;
    }
  }
  return out;
}

float FloorNoisePerDl(const FloorModel& model) {
  const cv::Mat_<float>& sd = model.reliable_sd_m;
  const cv::Mat_<float>& dl = model.reliable_dl_m;
  if (sd.empty() || dl.size() != sd.size()) return 0.0f;
  std::vector<float> ratios;
  ratios.reserve(sd.total());
  for (int v = 0; v < sd.rows; ++v) {
    for (int u = 0; u < sd.cols; ++u) {
      const float s = sd(v, u), l = dl(v, u);
      if (std::isfinite(s) && std::isfinite(l) && l > 0.0f) ratios.push_back(s / l);
    }
  }
  if (ratios.empty()) return 0.0f;
  const auto at = ratios.begin() + static_cast<std::ptrdiff_t>(0.95 * (ratios.size() - 1));
  std::nth_element(ratios.begin(), at, ratios.end());
  return *at;
}

RelativeFloorError MeasureRelativeFloorError(const cv::Mat_<float>& distance_m,
                                             const cv::Mat_<float>& expected_range_m) {
  CV_Assert(distance_m.size() == expected_range_m.size());
  RelativeFloorError e;
  double sum_abs = 0.0;
  double sum_signed = 0.0;
  for (int v = 0; v < distance_m.rows; ++v) {
    for (int u = 0; u < distance_m.cols; ++u) {
      const double d = distance_m(v, u);
      const double t = expected_range_m(v, u);
      if (!std::isfinite(d) || !std::isfinite(t) || !(t > 0.0)) continue;
      const double rel = (d - t) / t;
      sum_abs += std::abs(rel);
      sum_signed += rel;
      e.max_abs = std::max(e.max_abs, std::abs(rel));
      ++e.pixels;
    }
  }
  if (e.pixels > 0) {
    e.mean_abs = sum_abs / e.pixels;
    e.mean_signed = sum_signed / e.pixels;
  }
  return e;
}

}  // namespace tofguard::nodes
