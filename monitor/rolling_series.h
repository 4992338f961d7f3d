// The rolling plots' memory: the last `capacity` samples of one quantity in a ring sized once
// (at the robot's 10 Hz, 600 samples are the last 60 s), with its percentiles over them. Add()
// and Percentiles() allocate nothing. Not thread-safe (the GUI thread's).
#pragma once

#include <cstddef>
#include <vector>

namespace tofguard::monitor {

struct SeriesPercentiles {
  size_t count = 0;
  float p50 = 0.0f;  // nearest rank: the value at rank ceil(q n) of the n sorted samples
  float p99 = 0.0f;
  float min = 0.0f;
  float max = 0.0f;
};

class RollingSeries {
 public:
  explicit RollingSeries(size_t capacity);  // capacity >= 1
  // Adds a sample taken at `t_s` (any clock, increasing), dropping the oldest once full.
  void Add(double t_s, float value);
  void Clear();
  size_t size() const { return size_; }
  size_t capacity() const { return values_.size(); }
  // Sample i, oldest first (i < size()).
  float value(size_t i) const { return values_[(head_ + i) % values_.size()]; }
  double time(size_t i) const { return times_[(head_ + i) % times_.size()]; }
  // Seconds from the oldest to the newest sample held.
  double span_s() const { return size_ < 2 ? 0.0 : time(size_ - 1) - time(0); }
  SeriesPercentiles Percentiles() const;

 private:
  std::vector<float> values_;
  std::vector<double> times_;
  mutable std::vector<float> scratch_;
  size_t head_ = 0;  // oldest
  size_t size_ = 0;
};

}  // namespace tofguard::monitor
