// `tofguard bench --monitor`: every point measured headless and with the monitor's sink and a
// viewer attached (the numbers themselves are the bench's business, not a test's).
#include "engine/bench.h"

#include <atomic>

#include <gtest/gtest.h>

#include "engine/latest_snapshot_sink.h"

namespace tofguard::engine {
namespace {

class CountingViewer : public SnapshotViewer {
 public:
  explicit CountingViewer(std::atomic<int>* views) : views_(views) {}
  void View(const CycleSnapshot& s) override {
    if (s.valid) views_->fetch_add(1);
  }

 private:
  std::atomic<int>* views_;
};

TEST(BenchTest, MeasuresEachPointHeadlessAndWithTheMonitorAttached) {
  BenchOptions options;
  options.presets = {"C"};  // RANSAC: no floor calibration needed
  options.sizes = {{16, 12}};
  options.threads = {1};
  options.seconds = 0.05;
  options.repeats = 1;
  options.frames = 2;
  options.monitor = true;
  std::atomic<int> made{0};
  std::atomic<int> views{0};
  options.viewer = [&](const RobotConfig&) {
    made.fetch_add(1);
    return std::make_unique<CountingViewer>(&views);
  };
  const std::vector<BenchResult> results = RunBench(options);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_FALSE(results[0].monitor);
  EXPECT_TRUE(results[1].monitor);
  EXPECT_EQ(results[1].width, 16);
  EXPECT_GT(results[1].cycles, 0u);
  EXPECT_EQ(made.load(), 1);
  // The viewer's first take comes at once, after the warm-up's cycles.
  EXPECT_GE(results[1].viewer_frames, 1u);
  EXPECT_GE(views.load(), 1);
  // The sink copies the last cycle of the run at least, never more than it was given.
  EXPECT_GE(results[1].sink_copies, 1u);
  EXPECT_LE(results[1].sink_copies, results[1].cycles);
  EXPECT_EQ(results[0].sink_copies, 0u);
  EXPECT_EQ(BenchJson(results)["results"][1]["monitor"], true);
}

}  // namespace
}  // namespace tofguard::engine
