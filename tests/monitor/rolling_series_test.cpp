// The rolling plots' ring and percentiles, and the history that feeds them.
#include "monitor/rolling_series.h"

#include <gtest/gtest.h>

#include "monitor/history.h"

namespace tofguard::monitor {
namespace {

TEST(RollingSeriesTest, KeepsTheNewestSamplesOldestFirst) {
  RollingSeries s(3);
  for (int k = 1; k <= 5; ++k) s.Add(0.1 * k, static_cast<float>(k));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.capacity(), 3u);
  EXPECT_FLOAT_EQ(s.value(0), 3.0f);
  EXPECT_FLOAT_EQ(s.value(1), 4.0f);
  EXPECT_FLOAT_EQ(s.value(2), 5.0f);
  EXPECT_NEAR(s.span_s(), 0.2, 1e-12);
}

TEST(RollingSeriesTest, PercentilesAreNearestRankOverTheWindowOnly) {
  RollingSeries s(100);
  s.Add(0.0, 1000.0f);                                                   // pushed out below
  for (int k = 1; k <= 100; ++k) s.Add(k, static_cast<float>(101 - k));  // 100 ... 1
  const SeriesPercentiles p = s.Percentiles();
  EXPECT_EQ(p.count, 100u);
  EXPECT_FLOAT_EQ(p.p50, 50.0f);  // rank 50 of 1..100
  EXPECT_FLOAT_EQ(p.p99, 99.0f);  // rank 99
  EXPECT_FLOAT_EQ(p.min, 1.0f);
  EXPECT_FLOAT_EQ(p.max, 100.0f);
  // Percentiles leave the order of the samples alone.
  EXPECT_FLOAT_EQ(s.value(0), 100.0f);
  EXPECT_FLOAT_EQ(s.value(99), 1.0f);
}

TEST(RollingSeriesTest, P99OfAFewSamplesIsTheirMaximum) {
  RollingSeries s(600);
  for (float v : {3.0f, 9.0f, 1.0f, 4.0f}) s.Add(0.0, v);
  const SeriesPercentiles p = s.Percentiles();
  EXPECT_FLOAT_EQ(p.p99, 9.0f);
  EXPECT_FLOAT_EQ(p.p50, 3.0f);  // rank 2 of 1, 3, 4, 9
}

TEST(RollingSeriesTest, AnEmptySeriesHasNoCount) {
  RollingSeries s(4);
  EXPECT_EQ(s.Percentiles().count, 0u);
  s.Add(0.0, 2.0f);
  s.Clear();
  EXPECT_EQ(s.size(), 0u);
  EXPECT_THROW(RollingSeries(0), std::invalid_argument);
}

TEST(MonitorHistoryTest, HoldsAMinuteOfCyclesAtTheRobotsRate) {
  EXPECT_GE(MonitorHistory::CapacityFor(10.0), 600u);
  MonitorHistory h;
  robot::CycleSnapshot s;
  EXPECT_EQ(h.series(), nullptr);
  h.Record(s, 10.0);  // not valid yet: nothing
  EXPECT_EQ(h.series(), nullptr);
  s.valid = true;
  for (uint64_t k = 1; k <= 700; ++k) {
    s.seq = k;
    s.timing.start_ns = static_cast<int64_t>(k) * 100'000'000;
    s.latency_s = 0.1;
    s.step_ns[2] = 25'000;
    h.Record(s, 10.0);
    h.Record(s, 10.0);  // the same snapshot drawn again: not a new sample
  }
  const HistorySeries* series = h.series();
  ASSERT_NE(series, nullptr);
  EXPECT_EQ(series->latency_ms.size(), MonitorHistory::CapacityFor(10.0));
  EXPECT_GE(series->latency_ms.span_s(), 60.0 - 1e-9);
  EXPECT_FLOAT_EQ(series->latency_ms.Percentiles().p99, 100.0f);
  EXPECT_FLOAT_EQ(series->step_us[2].value(0), 25.0f);
}

}  // namespace
}  // namespace tofguard::monitor
