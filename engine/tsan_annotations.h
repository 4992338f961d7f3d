// ThreadSanitizer happens-before annotations for the flow graph's hand-offs.
//
// Debian's libtbb is not built with -fsanitize=thread, so the orderings oneTBB creates inside
// the library (a spawned task reaching the worker that runs it, a serial node's next body
// starting after the previous one ended, wait_for_all() seeing the last task finish) are
// invisible to TSan, and the slot data each node hands to the next looks racy. The engine
// restates exactly those orderings with TsanRelease() where oneTBB takes a message or a body's
// end over and TsanAcquire() where it hands them on, on one address per parallel chain, so
// that the two camera chains, which really run at the same time, stay unordered and a race
// between them is still reported (scripts/tsan.sh proves it with a racy canary).
//
// In every other build these are empty inline functions: no code, no cost.
#pragma once

#if defined(__SANITIZE_THREAD__)
#define TOFGUARD_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TOFGUARD_TSAN 1
#endif
#endif

#ifdef TOFGUARD_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace tofguard::engine {

// Everything this thread did so far happens before what follows a later TsanAcquire(sync).
inline void TsanRelease(const void* sync) {
#ifdef TOFGUARD_TSAN
  __tsan_release(const_cast<void*>(sync));
#else
  (void)sync;
#endif
}

// What follows happens after everything before every earlier TsanRelease(sync).
inline void TsanAcquire(const void* sync) {
#ifdef TOFGUARD_TSAN
  __tsan_acquire(const_cast<void*>(sync));
#else
  (void)sync;
#endif
}

}  // namespace tofguard::engine
