// The order of precedence of the pixel classes and the per-class tally, shared by the floor
// classifiers (simple distance, RANSAC plane) so that every method applies the same rules.
// Pure, thread-safe.
#pragma once

#include <array>
#include <cstdint>

#include "core/types.h"

namespace tofguard::nodes {

// The four tests of a floor classifier, one bit each. The classifiers compute the tests of a
// row into these bits, then the precedence over the bits in a second pass: fused into one loop
// with if/else or selects, GCC sinks the floor test's product into a branch (its result is dead
// whenever a test of higher precedence holds), cannot if-convert it back under the default
// -ftrapping-math, and the loop stops vectorising (with a branching loop and a histogram
// increment, BM_ClassifyFloorSimple took 6.0 us at 64 x 48; this way 2.4 us).
inline constexpr uint8_t kTestFloor = 1u << 0;
inline constexpr uint8_t kTestUnreliable = 1u << 1;
inline constexpr uint8_t kTestNegative = 1u << 2;
inline constexpr uint8_t kTestNoReturn = 1u << 3;

// The precedence, applied from the lowest to the highest: kNoReturn over kNegative over
// kUnreliable over kFloor over kObstacle (no test holds: the pixel sees something above the
// floor).
inline uint8_t ClassOfTests(uint8_t tests) {
  PixelClass c = PixelClass::kObstacle;
  c = (tests & kTestFloor) ? PixelClass::kFloor : c;
  c = (tests & kTestUnreliable) ? PixelClass::kUnreliable : c;
  c = (tests & kTestNegative) ? PixelClass::kNegative : c;
  c = (tests & kTestNoReturn) ? PixelClass::kNoReturn : c;
  return static_cast<uint8_t>(c);
}

// Adds the pixels per class of the n class bytes at c to *count.
void CountClasses(const uint8_t* c, int n, std::array<int, kPixelClassCount>* count);

}  // namespace tofguard::nodes
