// Counts heap allocations in the whole process, for the benchmark's allocations-per-cycle.
// Linking the counter replaces malloc and friends (glibc forwards to __libc_*), so it also sees
// what OpenCV and oneTBB allocate, not only operator new. Only the tofguard executable links it;
// sanitizer builds, which own malloc themselves, report counting as unavailable.
#pragma once

#include <cstdint>

namespace tofguard::engine {

// True when allocations are being counted in this build.
bool AllocationCountingAvailable();
// Allocations (malloc, calloc, realloc, aligned variants, operator new) since process start.
uint64_t AllocationCount();

}  // namespace tofguard::engine
