// Timing statistics without locks or allocation on the hot path: a log-linear histogram of
// durations (HDR style, 128 sub-buckets per power of two, so percentiles are within 0.4 %), plus
// exact count, mean and max. Record() is thread-safe and wait-free.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace tofguard::engine {

struct TimingSummary {
  uint64_t count = 0;
  double mean_s = 0.0;
  double p50_s = 0.0;
  double p99_s = 0.0;
  double max_s = 0.0;
};

class DurationHistogram {
 public:
  void Record(int64_t ns);
  TimingSummary Summary() const;
  // Value at quantile q in [0, 1], seconds (middle of its bucket, capped at the max).
  double Quantile(double q) const;
  uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  void Reset();

 private:
  static constexpr int kSubBits = 7;
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kBuckets = 64 * kSub;
  static int BucketOf(uint64_t ns);
  static uint64_t BucketUpperNs(int bucket);

  std::array<std::atomic<uint64_t>, kBuckets> buckets_{};
  std::atomic<uint64_t> count_{0};
  std::atomic<uint64_t> sum_ns_{0};
  std::atomic<uint64_t> max_ns_{0};
};

// Nanoseconds on the steady clock.
int64_t SteadyNowNs();

}  // namespace tofguard::engine
