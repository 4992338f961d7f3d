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
  // Whether the obstacle pixel (v, u) lies between a nearer obstacle and a farther floor
  // neighbour on opposite sides, along a row, a column or a diagonal. The marks made so far
  // count as the obstacles they were, so the order of the pixels does not matter.
  const auto between = [&](uint8_t c_near, float d_near, uint8_t c_far, float d_far, float d) {
    // The floor side first: inside an object it fails at once.
    return c_far == kFloor && obstacle(c_near) && d_near < nearer * d && d < nearer * d_far;
  };
  const auto outline_at = [&](int v, int u) {
    for (const auto& axis : kAxes) {
      for (int side = -1; side <= 1; side += 2) {
        const int vn = v - side * axis[0], un = u - side * axis[1];  // the nearer side
        const int vf = v + side * axis[0], uf = u + side * axis[1];  // the floor side
        if (vn < 0 || vn >= rows || un < 0 || un >= cols || vf < 0 || vf >= rows || uf < 0 ||
            uf >= cols) {
          continue;
        }
        if (between((*classes)(vn, un), distance_m(vn, un), (*classes)(vf, uf), distance_m(vf, uf),
                    distance_m(v, u))) {
          return true;
        }
      }
    }
    return false;
  };
  int marked = 0;
  for (int v = 0; v < rows; ++v) {
    uint8_t* c = (*classes)[v];
    const float* d = distance_m[v];
    const bool inner_row = v > 0 && v + 1 < rows;
    // Inside the image every neighbour is there: no bounds to check.
    const uint8_t* c_up = inner_row ? (*classes)[v - 1] : nullptr;
    const uint8_t* c_down = inner_row ? (*classes)[v + 1] : nullptr;
    const float* d_up = inner_row ? distance_m[v - 1] : nullptr;
    const float* d_down = inner_row ? distance_m[v + 1] : nullptr;
    for (int u = 0; u < cols; ++u) {
      if (c[u] != kObstacle) continue;
      bool outline = false;
      if (inner_row && u > 0 && u + 1 < cols) {
        const float x = d[u];
        outline = between(c[u + 1], d[u + 1], c[u - 1], d[u - 1], x) ||
                  between(c[u - 1], d[u - 1], c[u + 1], d[u + 1], x) ||
                  between(c_down[u], d_down[u], c_up[u], d_up[u], x) ||
                  between(c_up[u], d_up[u], c_down[u], d_down[u], x) ||
                  between(c_down[u + 1], d_down[u + 1], c_up[u - 1], d_up[u - 1], x) ||
                  between(c_up[u - 1], d_up[u - 1], c_down[u + 1], d_down[u + 1], x) ||
                  between(c_down[u - 1], d_down[u - 1], c_up[u + 1], d_up[u + 1], x) ||
                  between(c_up[u + 1], d_up[u + 1], c_down[u - 1], d_down[u - 1], x);
      } else {
        outline = outline_at(v, u);
      }
      if (outline) {
        c[u] = kMarked;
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
