#include "core/alloc_count.h"

// The defaults of a process without the counter; app/alloc_hook.cpp's definitions take their
// place where it is linked.
namespace tofguard {
[[gnu::weak]] bool AllocationCountingAvailable() { return false; }
[[gnu::weak]] uint64_t AllocationCount() { return 0; }
}  // namespace tofguard
