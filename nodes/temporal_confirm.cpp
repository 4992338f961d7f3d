#include "nodes/temporal_confirm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/types.h"

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Whether `earlier` has a finite range within tolerance of r on a beam within reach of b.
bool Confirms(const std::vector<float>& earlier, int b, float r, int reach, float tolerance_m) {
  const int n = static_cast<int>(earlier.size());
  for (int k = std::max(0, b - reach); k <= std::min(n - 1, b + reach); ++k) {
    if (std::abs(earlier[k] - r) <= tolerance_m) return true;  // inf - r = inf: false
  }
  return false;
}

// How many beams other than b within reach of it have a range within tolerance of r.
int Neighbours(const std::vector<float>& beams, int b, float r, int reach, float tolerance_m) {
  const int n = static_cast<int>(beams.size());
  int count = 0;
  for (int k = std::max(0, b - reach); k <= std::min(n - 1, b + reach); ++k) {
    count += k != b && std::abs(beams[k] - r) <= tolerance_m;
  }
  return count;
}

}  // namespace

void TemporalOptions::Describe(OptionVisitor& v) {
  v.Int("confirm_cycles", confirm_cycles, 1, kMaxConfirmCycles, "cycles",
        "cycles in a row that must see an obstacle on a beam; 1 = off");
  v.Number("range_tolerance_m", range_tolerance_m, 0.0, 1.0, unit::kMetres,
           "how far an earlier cycle's obstacle may lie and still confirm");
  v.Int("beam_tolerance", beam_tolerance, 0, kMaxBeamTolerance, "beams",
        "how many beams away an earlier cycle's obstacle may lie");
  v.Int("spatial_support", spatial_support, 0, 2 * kMaxBeamTolerance, "beams",
        "an obstacle on this many neighbouring beams needs no earlier cycle; 0 = off");
  v.Int("pixel_support", pixel_support, 0, kMaxPixelSupport, "pixels",
        "an obstacle pixel with this many obstacle neighbours needs no earlier cycle; 0 = off");
}

std::string TemporalOptions::Validate() const { return ValidateOptions(*this, "temporal"); }

BeamConfirmer::BeamConfirmer(int beams) {
  for (std::vector<float>& h : history_) h.assign(beams, kInfinity);
  current_.assign(beams, kInfinity);
}

void BeamConfirmer::Process(const TemporalOptions& options, bool source_failed,
                            std::vector<float>* beam_range_m, const std::vector<float>* supported) {
  if (beam_range_m->size() != current_.size() ||
      (supported != nullptr && supported->size() != current_.size())) {
    throw std::invalid_argument("BeamConfirmer: beam count differs from its history");
  }
  const int n = static_cast<int>(current_.size());
  const int slots = static_cast<int>(history_.size());
  // This cycle as it came, to remember (a failed source's placeholder: nothing seen).
  if (source_failed) {
    std::fill(current_.begin(), current_.end(), kInfinity);
  } else {
    std::copy(beam_range_m->begin(), beam_range_m->end(), current_.begin());
  }
  const int needed = std::min(options.confirm_cycles - 1, slots);
  if (!source_failed && needed > 0) {
    const float tolerance_m = static_cast<float>(options.range_tolerance_m);
    for (int b = 0; b < n; ++b) {
      const float r = (*beam_range_m)[b];
      if (!(r < kInfinity)) continue;
      if (options.spatial_support > 0 && Neighbours(current_, b, r, options.beam_tolerance,
                                                    tolerance_m) >= options.spatial_support) {
        continue;  // seen on its neighbours: an object, not noise
      }
      if (supported != nullptr && (*supported)[b] <= r + tolerance_m) continue;  // a blob
      bool confirmed = true;
      for (int age = 0; age < needed && confirmed; ++age) {
        // Before the first cycles there is nothing to confirm with: not confirmed.
        confirmed = age < filled_ && Confirms(history_[(head_ - age + slots) % slots], b, r,
                                              options.beam_tolerance, tolerance_m);
      }
      if (!confirmed) (*beam_range_m)[b] = kInfinity;
    }
  }
  head_ = (head_ + 1) % slots;
  history_[head_].swap(current_);
  filled_ = std::min(filled_ + 1, slots);
}

void KeepSupportedPixels(const cv::Mat_<uint8_t>& classes, int min_neighbours,
                         cv::Mat_<uint8_t>* supported) {
  constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t kNegative = static_cast<uint8_t>(PixelClass::kNegative);
  constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
  const auto projected = [&](int v, int u) {
    const uint8_t c = classes(v, u);
    return c == kObstacle || c == kNegative;
  };
  supported->create(classes.rows, classes.cols);
  const auto is = [](uint8_t c) { return c == kObstacle || c == kNegative; };
  for (int v = 0; v < classes.rows; ++v) {
    const uint8_t* row = classes[v];
    uint8_t* out = (*supported)[v];
    const bool inner_row = v > 0 && v + 1 < classes.rows;
    const uint8_t* up = inner_row ? classes[v - 1] : nullptr;
    const uint8_t* down = inner_row ? classes[v + 1] : nullptr;
    for (int u = 0; u < classes.cols; ++u) {
      uint8_t c = row[u];
      if (is(c)) {
        int neighbours = 0;
        if (inner_row && u > 0 && u + 1 < classes.cols) {
          // Inside the image: the 8 neighbours, no border to clamp to.
          neighbours = is(up[u - 1]) + is(up[u]) + is(up[u + 1]) + is(row[u - 1]) + is(row[u + 1]) +
                       is(down[u - 1]) + is(down[u]) + is(down[u + 1]);
        } else {
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du) {
              // A neighbour beyond the border is the border pixel next to it, but never the
              // pixel itself.
              const int nv = std::clamp(v + dv, 0, classes.rows - 1);
              const int nu = std::clamp(u + du, 0, classes.cols - 1);
              neighbours += (nv != v || nu != u) && projected(nv, nu);
            }
          }
        }
        if (neighbours < min_neighbours) c = kFloor;
      }
      out[u] = c;
    }
  }
}

}  // namespace tofguard::nodes
