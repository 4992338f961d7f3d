#include "nodes/hidden_obstacles.h"

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace tofguard::nodes {

namespace {

constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kUnreliable = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
// The amplitude correction's clamp, as nodes/amplitude_correction.h's kMaxLogRatio.
constexpr float kMaxLogRatio = 3.0f;

// Step 1: the unreliable pixels on a reliably calibrated floor whose window reads short.
int MarkUnreliableShort(const cv::Mat_<float>& raw_m, const cv::Mat_<float>& amplitude,
                        const HiddenObstacleFloor& floor, double unreliable_short,
                        cv::Mat_<float>* deviation, cv::Mat_<uint8_t>* classes,
                        cv::Mat_<float>* projected_m) {
  const cv::Mat_<float>& ref = *floor.reference_m;
  const cv::Mat_<float>& geo = *floor.geometric_m;
  const cv::Mat_<float>& floor_a = *floor.floor_amplitude;
  const cv::Mat_<float>& reliable = *floor.reliable_floor;
  const float offset = floor.frame_offset_m;
  deviation->create(raw_m.size());
  for (int v = 0; v < raw_m.rows; ++v) {
    for (int u = 0; u < raw_m.cols; ++u) {
      float e = kNaN;
      const float d = raw_m(v, u);
      const float d_t = ref(v, u) + offset;
      if ((*classes)(v, u) == kUnreliable && std::isfinite(d) && !std::isnan(reliable(v, u)) &&
          std::isfinite(d_t) && d_t > 0.0f) {
        // Corrected to the floor's amplitude where both are known: a darker surface reads
        // short by the slope per e-fold, which is not height.
        float corrected = d;
        const float a = amplitude(v, u);
        if (floor.slope_m != 0.0f && a > 0.0f && floor_a(v, u) > 0.0f) {
          corrected -=
              floor.slope_m * std::clamp(std::log(floor_a(v, u) / a), -kMaxLogRatio, kMaxLogRatio);
        }
        e = corrected / d_t - 1.0f;
      }
      (*deviation)(v, u) = e;
    }
  }
  constexpr int r = HiddenObstacleOptions::kWindowRadius;
  const float limit = -static_cast<float>(unreliable_short);
  int marked = 0;
  for (int v = 0; v < raw_m.rows; ++v) {
    for (int u = 0; u < raw_m.cols; ++u) {
      if (std::isnan((*deviation)(v, u)) || !std::isfinite(geo(v, u))) continue;
      double sum = 0.0;
      int n = 0;
      for (int y = std::max(0, v - r); y <= std::min(raw_m.rows - 1, v + r); ++y) {
        for (int x = std::max(0, u - r); x <= std::min(raw_m.cols - 1, u + r); ++x) {
          const float e = (*deviation)(y, x);
          if (std::isnan(e)) continue;
          sum += e;
          ++n;
        }
      }
      if (n < HiddenObstacleOptions::kMinUnreliablePixels) continue;
      const float mean = static_cast<float>(sum / n);
      if (!(mean < limit)) continue;
      (*classes)(v, u) = kObstacle;
      (*projected_m)(v, u) = geo(v, u) + mean * (ref(v, u) + offset);
      ++marked;
    }
  }
  return marked;
}

// Whether (v, u) holds an obstacle seen as such on its own: at least kSeedNeighbours of its (up
// to) 8 neighbours inside the image are obstacles, and none is unreliable or without a return.
// Next to those, a smoothed reading averages only its nearer, reliable neighbours and reads
// short (FloorOptions::extrapolate_reference): a dim mat's edge becomes a line of obstacles.
bool IsSeed(const cv::Mat_<uint8_t>& classes, int v, int u) {
  constexpr uint8_t kNoReturn = static_cast<uint8_t>(PixelClass::kNoReturn);
  constexpr int r = HiddenObstacleOptions::kWindowRadius;
  int n = 0;
  for (int y = std::max(0, v - r); y <= std::min(classes.rows - 1, v + r); ++y) {
    for (int x = std::max(0, u - r); x <= std::min(classes.cols - 1, u + r); ++x) {
      const uint8_t c = classes(y, x);
      if (c == kUnreliable || c == kNoReturn) return false;
      n += std::abs(y - v) <= 1 && std::abs(x - u) <= 1 && (y != v || x != u) && c == kObstacle;
    }
  }
  return n >= HiddenObstacleOptions::kSeedNeighbours;
}

// Step 2: the darker floor pixels that grow from an obstacle blob, within its bearings.
int GrowAmplitudeFeet(const cv::Mat_<float>& amplitude, const HiddenObstacleFloor& floor,
                      double below, HiddenObstacleScratch* scratch, cv::Mat_<uint8_t>* classes,
                      cv::Mat_<float>* projected_m) {
  const cv::Mat_<float>& geo = *floor.geometric_m;
  const cv::Mat_<float>& floor_a = *floor.floor_amplitude;
  const cv::Mat_<float>& azimuth = *floor.azimuth_rad;
  const float low = static_cast<float>(below);
  const float margin = HiddenObstacleOptions::kBearingMarginPixels * floor.pixel_pitch_rad;
  const int rows = classes->rows;
  const int cols = classes->cols;
  // seen: 1 = a candidate not yet taken, 2 = taken (or an obstacle already visited), 0 = other.
  cv::Mat_<uint8_t>& seen = scratch->seen;
  seen.create(classes->size());
  int candidates = 0;
  for (int v = 0; v < rows; ++v) {
    const uint8_t* cls = (*classes)[v];
    const float* a = amplitude[v];
    const float* a_floor = floor_a[v];
    const float* g = geo[v];
    uint8_t* s = seen[v];
    for (int u = 0; u < cols; ++u) {
      s[u] = cls[u] == kFloor && a[u] > 0.0f && a_floor[u] > 0.0f && std::isfinite(a[u]) &&
             std::isfinite(g[u]) && a[u] < low * a_floor[u];
      candidates += s[u];
    }
  }
  // No darker floor anywhere: no blob has feet to grow.
  if (candidates == 0) return 0;
  std::vector<int>& blob = scratch->stack;
  std::vector<int>& front = scratch->front;
  int marked = 0;
  for (int v0 = 0; v0 < rows; ++v0) {
    for (int u0 = 0; u0 < cols; ++u0) {
      if ((*classes)(v0, u0) != kObstacle || seen(v0, u0) == 2) continue;
      // The blob of obstacle pixels (8-connected) from here: whether it is an object (a pixel
      // with kSeedNeighbours obstacle neighbours) and the bearings it spans.
      blob.assign(1, v0 * cols + u0);
      front.clear();
      seen(v0, u0) = 2;
      bool object = false;
      float az_min = azimuth(v0, u0);
      float az_max = az_min;
      for (size_t k = 0; k < blob.size(); ++k) {
        const int v = blob[k] / cols;
        const int u = blob[k] % cols;
        object = object || IsSeed(*classes, v, u);
        const float az = azimuth(v, u);
        az_min = std::min(az_min, az);
        az_max = std::max(az_max, az);
        bool beside_candidate = false;
        for (int y = std::max(0, v - 1); y <= std::min(rows - 1, v + 1); ++y) {
          for (int x = std::max(0, u - 1); x <= std::min(cols - 1, u + 1); ++x) {
            beside_candidate = beside_candidate || seen(y, x) == 1;
            if ((*classes)(y, x) != kObstacle || seen(y, x) == 2) continue;
            seen(y, x) = 2;
            blob.push_back(y * cols + x);
          }
        }
        if (beside_candidate) front.push_back(blob[k]);
      }
      if (!object) continue;
      // Its feet: the candidates connected to it whose bearing is within its own, grown from
      // the blob's pixels beside a candidate (from the others there is nothing to grow; what
      // the grown set is does not depend on the order).
      az_min -= margin;
      az_max += margin;
      while (!front.empty()) {
        const int index = front.back();
        front.pop_back();
        const int v = index / cols;
        const int u = index % cols;
        for (int y = std::max(0, v - 1); y <= std::min(rows - 1, v + 1); ++y) {
          for (int x = std::max(0, u - 1); x <= std::min(cols - 1, u + 1); ++x) {
            if (seen(y, x) != 1) continue;
            const float az = azimuth(y, x);
            if (az < az_min || az > az_max) continue;
            seen(y, x) = 2;
            (*classes)(y, x) = kObstacle;
            (*projected_m)(y, x) = geo(y, x);
            front.push_back(y * cols + x);
            ++marked;
          }
        }
      }
    }
  }
  return marked;
}

}  // namespace

void HiddenObstacleOptions::Describe(OptionVisitor& v) {
  v.Number("amplitude_below", amplitude_below, 0.0, kMaxAmplitudeBelow, unit::kNone,
           "floor pixels darker than this share of their floor's amplitude, under an obstacle, "
           "are its foot; 0 = off");
  v.Number("unreliable_short", unreliable_short, 0.0, kMaxUnreliableShort, unit::kNone,
           "unreliable pixels on a reliably calibrated floor whose window reads this share short "
           "are obstacles; 0 = off");
}

std::string HiddenObstacleOptions::Validate() const {
  return ValidateOptions(*this, "hidden_obstacles");
}

int MarkHiddenObstacles(const cv::Mat_<float>& raw_m, const cv::Mat_<float>& amplitude,
                        const HiddenObstacleFloor& floor, const HiddenObstacleOptions& options,
                        HiddenObstacleScratch* scratch, cv::Mat_<uint8_t>* classes,
                        cv::Mat_<float>* projected_m) {
  const cv::Size size = classes->size();
  CV_Assert(floor.reference_m != nullptr && floor.geometric_m != nullptr &&
            floor.floor_amplitude != nullptr && floor.reliable_floor != nullptr &&
            floor.azimuth_rad != nullptr);
  CV_Assert(raw_m.size() == size && amplitude.size() == size && floor.reference_m->size() == size &&
            floor.geometric_m->size() == size && floor.floor_amplitude->size() == size &&
            floor.reliable_floor->size() == size && floor.azimuth_rad->size() == size &&
            projected_m->size() == size);
  int marked = 0;
  if (options.unreliable_short > 0.0) {
    marked += MarkUnreliableShort(raw_m, amplitude, floor, options.unreliable_short,
                                  &scratch->deviation, classes, projected_m);
  }
  if (options.amplitude_below > 0.0) {
    marked +=
        GrowAmplitudeFeet(amplitude, floor, options.amplitude_below, scratch, classes, projected_m);
  }
  return marked;
}

}  // namespace tofguard::nodes
