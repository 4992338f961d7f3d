#include "nodes/flying_pixels.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace tofguard::nodes {

namespace {

// Whether d lies between a and b with a jump larger than `jump` to each (NaN: false).
inline bool Between(float a, float d, float b, float jump) {
  return ((d - a > jump) & (b - d > jump)) | ((a - d > jump) & (d - b > jump));
}

}  // namespace

void FlyingPixelOptions::Describe(OptionVisitor& v) {
  v.Flag("enabled", enabled, "pixels between two neighbours on a depth edge become unreliable");
  v.Number("jump_fraction", jump_fraction, kMinJump, kMaxJump, unit::kNone,
           "difference to each neighbour, as a share of the range, that makes a pixel flying");
  v.Number("outline_fraction", outline_fraction, 0.0, kMaxJump, unit::kNone,
           "an obstacle pixel this share farther than an obstacle neighbour and nearer than the "
           "floor on its other side is a mixed pixel at an outline: unreliable; 0 = off");
  v.Rule(outline_fraction == 0.0 || outline_fraction >= kMinOutline, "outline_fraction",
         "must be 0 (off) or at least 0.01");
}

std::string FlyingPixelOptions::Validate() const { return ValidateOptions(*this, "flying_pixels"); }

int RejectFlyingPixels(const cv::Mat_<float>& distance_m, const FlyingPixelOptions& options,
                       cv::Mat_<float>* dl_m) {
  CV_Assert(dl_m->size() == distance_m.size());
  if (!options.enabled) return 0;
  const float share = static_cast<float>(options.jump_fraction);
  int marked = 0;
  for (int v = 1; v + 1 < distance_m.rows; ++v) {
    const float* up = distance_m[v - 1];
    const float* row = distance_m[v];
    const float* down = distance_m[v + 1];
    float* dl = (*dl_m)[v];
    for (int u = 1; u + 1 < distance_m.cols; ++u) {
      const float d = row[u];
      const float jump = share * d;  // NaN for a hole: every comparison false
      if (Between(row[u - 1], d, row[u + 1], jump) || Between(up[u], d, down[u], jump)) {
        dl[u] = std::numeric_limits<float>::infinity();
        ++marked;
      }
    }
  }
  return marked;
}

int RejectOutlinePixels(const cv::Mat_<float>& distance_m, const FlyingPixelOptions& options,
                        cv::Mat_<uint8_t>* classes,
                        std::array<int, kPixelClassCount>* class_count) {
  CV_Assert(classes->size() == distance_m.size());
  if (options.outline_fraction <= 0.0) return 0;
  constexpr auto kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr auto kFloor = static_cast<uint8_t>(PixelClass::kFloor);
  // A marked pixel is judged as the obstacle it was classified (the marks are made in place,
  // without a buffer, and turned unreliable at the end).
  constexpr uint8_t kMarked = 0xFF;
  const auto obstacle = [](uint8_t c) { return c == kObstacle || c == kMarked; };
  const float nearer = static_cast<float>(1.0 - options.outline_fraction);
  const int rows = distance_m.rows, cols = distance_m.cols;
  static constexpr int kAxes[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
  int marked = 0;
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      if ((*classes)(v, u) != kObstacle) continue;
      const float limit = nearer * distance_m(v, u);  // NaN: never nearer
      bool outline = false;
      for (const auto& axis : kAxes) {
        for (int side = -1; side <= 1 && !outline; side += 2) {
          const int vn = v - side * axis[0], un = u - side * axis[1];  // the nearer side
          const int vf = v + side * axis[0], uf = u + side * axis[1];  // the floor side
          if (vn < 0 || vn >= rows || un < 0 || un >= cols || vf < 0 || vf >= rows || uf < 0 ||
              uf >= cols) {
            continue;
          }
          // The floor side first: inside an object it fails at once.
          outline = (*classes)(vf, uf) == kFloor && obstacle((*classes)(vn, un)) &&
                    distance_m(vn, un) < limit && distance_m(v, u) < nearer * distance_m(vf, uf);
        }
      }
      if (outline) {
        (*classes)(v, u) = kMarked;
        ++marked;
      }
    }
  }
  for (int v = 0; v < rows && marked > 0; ++v) {
    uint8_t* cls = (*classes)[v];
    for (int u = 0; u < cols; ++u) {
      if (cls[u] == kMarked) cls[u] = static_cast<uint8_t>(PixelClass::kUnreliable);
    }
  }
  if (class_count != nullptr) {
    (*class_count)[static_cast<int>(PixelClass::kObstacle)] -= marked;
    (*class_count)[static_cast<int>(PixelClass::kUnreliable)] += marked;
  }
  return marked;
}

}  // namespace tofguard::nodes
