#include "nodes/pixel_classes.h"

#include <algorithm>

namespace tofguard::nodes {

// In runs of at most 255 pixels with byte-wide tallies, which vectorise 16 pixels at a time; a
// histogram increment would not vectorise at all, and int tallies need widening at every step.
void CountClasses(const uint8_t* c, int n, std::array<int, kPixelClassCount>* count) {
  for (int start = 0; start < n; start += 255) {
    const int end = std::min(start + 255, n);
    for (int k = 0; k < kPixelClassCount; ++k) {
      const uint8_t pixel_class = static_cast<uint8_t>(k);  // compare bytes, not ints
      uint8_t tally = 0;
      for (int u = start; u < end; ++u) tally += c[u] == pixel_class;
      (*count)[k] += tally;
    }
  }
}

}  // namespace tofguard::nodes
