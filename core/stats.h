// Timing statistics without locks or allocation on the hot path: a log-linear histogram of
// durations (HDR style, 128 sub-buckets per power of two, so percentiles are within 0.4 %), plus
// exact count, mean and max. Record() is thread-safe and wait-free.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace tofguard {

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

// The p99 of the last `window` durations recorded (exact, not bucketed): the speed governor's
// recent worst reaction. Sized once; Record() allocates nothing. Not thread-safe (one caller,
// the serial deliver node).
class RecentP99 {
 public:
  explicit RecentP99(int window);
  // Adds `ns` (dropping the oldest once the window is full) and returns the p99 of the window:
  // the value at rank ceil(0.99 n) of the n recorded, i.e. the maximum while n <= 100.
  int64_t Record(int64_t ns);
  void Reset();

 private:
  std::vector<int64_t> ring_;
  std::vector<int64_t> scratch_;
  size_t head_ = 0;
  size_t count_ = 0;
};

// Nanoseconds on the steady clock.
int64_t SteadyNowNs();

}  // namespace tofguard
