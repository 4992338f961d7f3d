#include "core/stats.h"

#include <gtest/gtest.h>

namespace tofguard {
namespace {

TEST(DurationHistogramTest, PercentilesAreWithinHalfAPercent) {
  DurationHistogram h;
  for (int i = 1; i <= 1000; ++i) h.Record(100'000'000 + i * 10'000);  // 100.01 .. 110 ms
  const TimingSummary s = h.Summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_NEAR(s.p50_s, 0.105, 0.105 * 0.005);
  EXPECT_NEAR(s.p99_s, 0.1099, 0.1099 * 0.005);
  EXPECT_NEAR(s.max_s, 0.110, 1e-12);
  EXPECT_NEAR(s.mean_s, 0.105005, 1e-9);
}

TEST(DurationHistogramTest, SmallValuesAreExact) {
  DurationHistogram h;
  for (int v : {3, 5, 7}) h.Record(v);
  EXPECT_DOUBLE_EQ(h.Quantile(0.5), 5e-9);
  EXPECT_DOUBLE_EQ(h.Quantile(1.0), 7e-9);
}

TEST(DurationHistogramTest, ResetForgetsEverything) {
  DurationHistogram h;
  h.Record(1000);
  h.Reset();
  EXPECT_EQ(h.Summary().count, 0u);
  EXPECT_EQ(h.Quantile(0.5), 0.0);
}

TEST(RecentP99Test, IsTheWorstOfASmallWindowAndForgetsWhatLeftIt) {
  RecentP99 p(3);
  EXPECT_EQ(p.Record(10), 10);
  EXPECT_EQ(p.Record(50), 50);
  EXPECT_EQ(p.Record(20), 50);
  EXPECT_EQ(p.Record(30), 50);
  EXPECT_EQ(p.Record(40), 40);  // the 50 has left the window
  p.Reset();
  EXPECT_EQ(p.Record(5), 5);
}

TEST(RecentP99Test, SkipsTheTopPercentOfALargeWindow) {
  RecentP99 p(200);
  int64_t last = 0;
  for (int i = 1; i <= 200; ++i) last = p.Record(i);
  EXPECT_EQ(last, 198);  // rank ceil(0.99 * 200) = 198
}

}  // namespace
}  // namespace tofguard
