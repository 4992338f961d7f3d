#include "monitor/rolling_series.h"

#include <algorithm>
#include <stdexcept>

namespace tofguard::monitor {

RollingSeries::RollingSeries(size_t capacity)
    : values_(capacity), times_(capacity), scratch_(capacity) {
  if (capacity == 0) throw std::invalid_argument("RollingSeries: capacity must be at least 1");
}

void RollingSeries::Add(double t_s, float value) {
  const size_t n = values_.size();
  const size_t at = (head_ + size_) % n;
  values_[at] = value;
  times_[at] = t_s;
  if (size_ < n) {
    ++size_;
  } else {
    head_ = (head_ + 1) % n;
  }
}

void RollingSeries::Clear() {
  head_ = 0;
  size_ = 0;
}

SeriesPercentiles RollingSeries::Percentiles() const {
  SeriesPercentiles p;
  p.count = size_;
  if (size_ == 0) return p;
  for (size_t i = 0; i < size_; ++i) scratch_[i] = value(i);
  const auto begin = scratch_.begin();
  const auto end = begin + static_cast<std::ptrdiff_t>(size_);
  auto rank = [&](size_t percent) {  // 1-based rank ceil(percent n / 100), in integers
    const size_t r = (percent * size_ + 99) / 100;
    const auto nth = begin + static_cast<std::ptrdiff_t>(std::clamp<size_t>(r, 1, size_) - 1);
    std::nth_element(begin, nth, end);
    return *nth;
  };
  p.p50 = rank(50);
  p.p99 = rank(99);
  const auto [lo, hi] = std::minmax_element(begin, end);
  p.min = *lo;
  p.max = *hi;
  return p;
}

}  // namespace tofguard::monitor
