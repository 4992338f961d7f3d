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

}  // namespace tofguard::nodes
