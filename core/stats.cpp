#include "core/stats.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

namespace tofguard {

int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

RecentP99::RecentP99(int window)
    : ring_(static_cast<size_t>(std::max(1, window)), 0),
      scratch_(static_cast<size_t>(std::max(1, window)), 0) {}

int64_t RecentP99::Record(int64_t ns) {
  ring_[head_] = ns;
  head_ = (head_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
  std::copy_n(ring_.begin(), count_, scratch_.begin());
  const size_t rank = (count_ * 99 + 99) / 100 - 1;  // ceil(0.99 n) - 1
  const auto end = scratch_.begin() + static_cast<std::ptrdiff_t>(count_);
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(rank), end);
  return scratch_[rank];
}

void RecentP99::Reset() {
  head_ = 0;
  count_ = 0;
}

int DurationHistogram::BucketOf(uint64_t ns) {
  if (ns < static_cast<uint64_t>(kSub)) return static_cast<int>(ns);
  const int msb = 63 - std::countl_zero(ns);  // >= kSubBits
  const int shift = msb - kSubBits;
  const int sub = static_cast<int>((ns >> shift) & (kSub - 1));
  return (shift + 1) * kSub + sub;
}

uint64_t DurationHistogram::BucketUpperNs(int bucket) {
  if (bucket < kSub) return static_cast<uint64_t>(bucket);
  const int shift = bucket / kSub - 1;
  const uint64_t sub = static_cast<uint64_t>(bucket % kSub);
  return ((static_cast<uint64_t>(kSub) + sub + 1) << shift) - 1;
}

void DurationHistogram::Record(int64_t ns) {
  const uint64_t v = ns > 0 ? static_cast<uint64_t>(ns) : 0;
  buckets_[BucketOf(v)].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  sum_ns_.fetch_add(v, std::memory_order_relaxed);
  uint64_t prev = max_ns_.load(std::memory_order_relaxed);
  while (v > prev && !max_ns_.compare_exchange_weak(prev, v, std::memory_order_relaxed)) {
  }
}

double DurationHistogram::Quantile(double q) const {
  const uint64_t n = count();
  if (n == 0) return 0.0;
  const uint64_t rank = std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * n)));
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[b].load(std::memory_order_relaxed);
    if (seen >= rank) {
      const uint64_t lower = b == 0 ? 0 : BucketUpperNs(b - 1) + 1;
      const uint64_t middle = lower + (BucketUpperNs(b) - lower) / 2;
      return std::min(middle, max_ns_.load(std::memory_order_relaxed)) * 1e-9;
    }
  }
  return max_ns_.load(std::memory_order_relaxed) * 1e-9;
}

TimingSummary DurationHistogram::Summary() const {
  TimingSummary s;
  s.count = count();
  if (s.count == 0) return s;
  s.mean_s = sum_ns_.load(std::memory_order_relaxed) * 1e-9 / static_cast<double>(s.count);
  s.p50_s = Quantile(0.50);
  s.p99_s = Quantile(0.99);
  s.max_s = max_ns_.load(std::memory_order_relaxed) * 1e-9;
  return s;
}

void DurationHistogram::Reset() {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  count_.store(0);
  sum_ns_.store(0);
  max_ns_.store(0);
}

}  // namespace tofguard
