// Counts heap allocations in the whole process, for the benchmark's allocations-per-cycle.
// The counter is app/alloc_hook.cpp, which replaces malloc and friends (glibc forwards to
// __libc_*) so that it also sees what OpenCV and oneTBB allocate. Only the executables link it
// (tofguard, the kernel benchmarks); everywhere else, and in sanitizer builds, which own malloc
// themselves, counting is unavailable and these report so.
#pragma once

#include <cstdint>

namespace tofguard {

// True when allocations are being counted in this process.
bool AllocationCountingAvailable();
// Allocations (malloc, calloc, realloc, aligned variants, operator new) since process start.
uint64_t AllocationCount();

}  // namespace tofguard
