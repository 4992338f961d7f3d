#include "nodes/amplitude_correction.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/types.h"

namespace tofguard::nodes {

AmplitudeSlopeEstimate EstimateAmplitudeSlope(const FloorModel& floor, const FloorModel& card) {
  AmplitudeSlopeEstimate out;
  const cv::Size size = floor.range_m.size();
  if (floor.log_amplitude.empty() || card.log_amplitude.empty() || floor.reliable_sd_m.empty() ||
      card.reliable_sd_m.empty() || card.range_m.size() != size) {
    return out;
  }
  std::vector<float> slopes;
  std::vector<float> log_ratios;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float ratio = floor.log_amplitude(v, u) - card.log_amplitude(v, u);
      if (!std::isfinite(ratio) || !std::isfinite(floor.reliable_sd_m(v, u)) ||
          !std::isfinite(card.reliable_sd_m(v, u)) || std::abs(ratio) < kMinLogRatio) {
        continue;
      }
      const float change = card.range_m(v, u) - floor.range_m(v, u);
      if (!std::isfinite(change)) continue;
      slopes.push_back(change / ratio);
      log_ratios.push_back(ratio);
    }
  }
  out.pixels = static_cast<int>(slopes.size());
  if (out.pixels == 0 || out.pixels < kMinSlopeShare * size.area()) return out;
  const auto median = [](std::vector<float>& x) {
    const auto mid = x.begin() + x.size() / 2;
    std::nth_element(x.begin(), mid, x.end());
    return *mid;
  };
  out.slope_m = median(slopes);
  out.log_ratio = median(log_ratios);
  return out;
}

bool CorrectsAmplitude(const FloorOptions& options, const FloorModel& model) {
  return (options.amplitude_correction_below > 0.0 || options.amplitude_correction_above > 0.0) &&
         !model.log_amplitude.empty() && model.amplitude_slope_m != 0.0f;
}

bool CorrectsObstacleRanges(const ProjectionOptions& options, const FloorModel& model) {
  return options.range_correction_above > 0.0 && !model.log_amplitude.empty();
}

cv::Mat_<float> FloorAmplitude(const FloorModel& model) {
  cv::Mat_<float> out(model.log_amplitude.size());
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) out(v, u) = std::exp(model.log_amplitude(v, u));
  }
  return out;
}

int CorrectAmplitude(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& amplitude,
                     const cv::Mat_<float>& dl_m, double dl_threshold_m,
                     const cv::Mat_<float>& floor_amplitude, float slope_m, double below,
                     double above, cv::Mat_<float>* out) {
  CV_Assert(amplitude.size() == distance_m.size() && dl_m.size() == distance_m.size() &&
            floor_amplitude.size() == distance_m.size());
  CV_Assert(below >= 0.0 && below <= 1.0 && (above == 0.0 || above >= 1.0));
  CV_Assert(out->data != distance_m.data && out->data != amplitude.data);
  out->create(distance_m.size());
  const float threshold = static_cast<float>(dl_threshold_m);
  // A share of 0 corrects no darker pixel, a factor of +inf no brighter one.
  const float dark = static_cast<float>(below);
  const float bright = above > 0.0 ? static_cast<float>(above) : kInf;
  const float dark_start = below > 0.0 ? -std::log(dark) : 0.0f;
  const float bright_start = above > 0.0 ? std::log(bright) : 0.0f;
  int corrected = 0;
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    const float* a = amplitude[v];
    const float* dl = dl_m[v];
    const float* floor = floor_amplitude[v];
    float* o = (*out)[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      o[u] = d[u];
      // Beyond a margin (false for a NaN floor amplitude), with a reading, reliable, with a
      // positive amplitude.
      const bool darker = a[u] < dark * floor[u];
      const bool brighter = a[u] > bright * floor[u];
      if (!(darker || brighter) || !(a[u] > 0.0f) || !(dl[u] <= threshold) ||
          !std::isfinite(d[u]) || !std::isfinite(a[u])) {
        continue;
      }
      // ln(A_floor / A), positive for a darker pixel; the excess beyond the margin keeps its
      // side where the clamp cuts the ratio below the margin (a margin beyond e^+-3).
      const float ratio = std::clamp(std::log(floor[u] / a[u]), -kMaxLogRatio, kMaxLogRatio);
      const float excess =
          darker ? std::max(0.0f, ratio - dark_start) : std::min(0.0f, ratio + bright_start);
      if (excess == 0.0f) continue;
      o[u] = d[u] - slope_m * excess;
      ++corrected;
    }
  }
  return corrected;
}

int CorrectObstacleRanges(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& amplitude,
                          const cv::Mat_<uint8_t>& classes,
                          const cv::Mat_<float>& geometric_range_m,
                          const cv::Mat_<float>& reference_range_m, float frame_offset_m,
                          const cv::Mat_<float>& floor_amplitude, float slope_m, double above,
                          double margin_m, cv::Mat_<float>* out) {
  CV_Assert(amplitude.size() == distance_m.size() && classes.size() == distance_m.size() &&
            geometric_range_m.size() == distance_m.size() &&
            reference_range_m.size() == distance_m.size() &&
            floor_amplitude.size() == distance_m.size());
  CV_Assert(above >= 1.0 && margin_m >= 0.0);
  CV_Assert(out->data != distance_m.data && out->data != amplitude.data &&
            out->data != geometric_range_m.data && out->data != reference_range_m.data);
  out->create(distance_m.size());
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  const float bright = static_cast<float>(above);
  const float margin = static_cast<float>(margin_m);
  int moved = 0;
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    const float* a = amplitude[v];
    const uint8_t* c = classes[v];
    const float* g = geometric_range_m[v];
    const float* ref = reference_range_m[v];
    const float* floor = floor_amplitude[v];
    float* o = (*out)[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      o[u] = d[u];
      // Bright enough (false for a NaN floor amplitude), with a reading and both references.
      if (c[u] != kObstacle || !(a[u] >= bright * floor[u]) || !(floor[u] > 0.0f) ||
          !std::isfinite(a[u]) || !std::isfinite(d[u]) || !std::isfinite(g[u]) ||
          !std::isfinite(ref[u])) {
        continue;
      }
      const float log_ratio = std::min(std::log(a[u] / floor[u]), kMaxLogRatio);
      const float error = (g[u] - ref[u]) - frame_offset_m + slope_m * log_ratio;
      const float shift = error - margin;
      if (!(shift > 0.0f)) continue;
      o[u] = d[u] + shift;
      ++moved;
    }
  }
  return moved;
}

}  // namespace tofguard::nodes
