// `tofguard bench --monitor`: every point measured headless and with the monitor's sink and a
// viewer attached, in pairs of back-to-back runs in alternating order (the numbers themselves
// are the bench's business, not a test's).
#include "app/bench.h"

#include <algorithm>
#include <atomic>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::app {
using namespace tofguard::engine;
using namespace tofguard::robot;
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

BenchOptions SmallMonitorBench(int repeats) {
  BenchOptions options;
  options.presets = {"C"};  // RANSAC: no floor calibration needed
  options.sizes = {{16, 12}};
  options.threads = {1};
  options.seconds = 0.02;
  options.repeats = repeats;
  options.frames = 2;
  options.monitor = true;
  return options;
}

TEST(BenchTest, EachRepeatIsAPairInAlternatingOrder) {
  BenchOptions options = SmallMonitorBench(4);
  std::vector<std::pair<int, bool>> order;
  options.on_timed_run = [&](int repeat, int, bool monitor) {
    order.emplace_back(repeat, monitor);
  };
  const std::vector<BenchResult> results = RunBench(options);
  const std::vector<std::pair<int, bool>> expected = {{0, false}, {0, true}, {1, true}, {1, false},
                                                      {2, false}, {2, true}, {3, true}, {3, false}};
  EXPECT_EQ(order, expected);
  ASSERT_EQ(results.size(), 2u);
  ASSERT_EQ(results[1].paired.size(), 4u);
  for (size_t r = 0; r < 4; ++r) EXPECT_EQ(results[1].paired[r].attached_first, r % 2 == 1);
  EXPECT_TRUE(results[0].paired.empty());
}

TEST(BenchTest, HeadlessOnlyRunsNoPairs) {
  BenchOptions options = SmallMonitorBench(2);
  options.monitor = false;
  std::vector<std::pair<int, bool>> order;
  options.on_timed_run = [&](int repeat, int, bool monitor) {
    order.emplace_back(repeat, monitor);
  };
  const std::vector<BenchResult> results = RunBench(options);
  const std::vector<std::pair<int, bool>> expected = {{0, false}, {1, false}};
  EXPECT_EQ(order, expected);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(BenchJson(results)["results"][0].contains("paired"));
}

TEST(BenchTest, JsonHasThePerRepeatRatiosAndTheirMedian) {
  const std::vector<BenchResult> results = RunBench(SmallMonitorBench(3));
  ASSERT_EQ(results.size(), 2u);
  const nlohmann::json json = BenchJson(results);
  EXPECT_FALSE(json["results"][0].contains("paired"));
  const nlohmann::json& paired = json["results"][1]["paired"];
  ASSERT_EQ(paired["repeats"].size(), 3u);
  std::vector<double> rate_ratios;
  std::vector<double> p99_ratios;
  std::vector<double> headless_rates;
  for (size_t r = 0; r < 3; ++r) {
    const nlohmann::json& p = paired["repeats"][r];
    EXPECT_EQ(p["attached_first"], r == 1);
    const double headless = p["headless_cycles_per_s"];
    const double attached = p["attached_cycles_per_s"];
    ASSERT_GT(headless, 0.0);
    EXPECT_DOUBLE_EQ(p["rate_ratio"].get<double>(), attached / headless);
    const double headless_p99 = p["headless_latency_p99_ms"];
    const double attached_p99 = p["attached_latency_p99_ms"];
    ASSERT_GT(headless_p99, 0.0);
    EXPECT_DOUBLE_EQ(p["latency_p99_ratio"].get<double>(), attached_p99 / headless_p99);
    rate_ratios.push_back(p["rate_ratio"]);
    p99_ratios.push_back(p["latency_p99_ratio"]);
    headless_rates.push_back(headless);
  }
  std::sort(rate_ratios.begin(), rate_ratios.end());
  std::sort(p99_ratios.begin(), p99_ratios.end());
  std::sort(headless_rates.begin(), headless_rates.end());
  EXPECT_DOUBLE_EQ(paired["rate_ratio"]["median"].get<double>(), rate_ratios[1]);
  EXPECT_DOUBLE_EQ(paired["rate_ratio"]["min"].get<double>(), rate_ratios[0]);
  EXPECT_DOUBLE_EQ(paired["rate_ratio"]["max"].get<double>(), rate_ratios[2]);
  EXPECT_DOUBLE_EQ(paired["latency_p99_ratio"]["median"].get<double>(), p99_ratios[1]);
  EXPECT_DOUBLE_EQ(paired["latency_p99_ratio"]["min"].get<double>(), p99_ratios[0]);
  EXPECT_DOUBLE_EQ(paired["latency_p99_ratio"]["max"].get<double>(), p99_ratios[2]);
  // The per-configuration rows stay: the headless row is the median of the pairs' headless runs.
  EXPECT_DOUBLE_EQ(results[0].cycles_per_s, headless_rates[1]);
  EXPECT_GT(json["results"][1]["cycles_per_s"].get<double>(), 0.0);
}

// 1 and 2 threads are timed round by round, in reversed order every other round, and the
// speedup is the median of the per-round ratios: a load swing lands on both sides.
TEST(BenchTest, ThreadCountsAreInterleavedAndTheSpeedupIsPerRound) {
  BenchOptions options = SmallMonitorBench(3);
  options.monitor = false;
  options.threads = {1, 2};
  std::vector<std::pair<int, int>> order;
  options.on_timed_run = [&](int repeat, int threads, bool) {
    order.emplace_back(repeat, threads);
  };
  const std::vector<BenchResult> results = RunBench(options);
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {0, 2}, {1, 2},
                                                     {1, 1}, {2, 1}, {2, 2}};
  EXPECT_EQ(order, expected);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(results[0].speedups.empty());
  ASSERT_EQ(results[1].speedups.size(), 3u);
  std::vector<double> sorted = results[1].speedups;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_DOUBLE_EQ(results[1].speedup.median, sorted[1]);
  EXPECT_DOUBLE_EQ(results[1].speedup.min, sorted[0]);
  EXPECT_GT(results[1].speedup.min, 0.0);
  const BenchMachine machine = MachineNow();
  const nlohmann::json json = BenchJson(results, &machine, &machine);
  EXPECT_EQ(json["results"][1]["speedup"]["rounds"].size(), 3u);
  EXPECT_FALSE(json["results"][0].contains("speedup"));
  EXPECT_GE(json["machine"]["cores"].get<int>(), 1);
  EXPECT_FALSE(json["machine"]["cpu_model"].get<std::string>().empty());
  EXPECT_GE(json["results"][0]["load_average_1min"].get<double>(), 0.0);
}

// --cameras N: N copies of the first camera, each measured; a chain that cannot fit the rate
// is refused with the numbers, not measured as refused frames.
TEST(BenchTest, CamerasAreFannedOutAndMustFitTheTriggerChain) {
  BenchOptions options = SmallMonitorBench(1);
  options.monitor = false;
  options.cameras = 3;
  try {
    RunBench(options);
    ADD_FAILURE() << "three O3 cameras at 10 Hz do not fit the chain";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("trigger chain fits"));
  }
  options.overrides = {"trigger.phase_readout_ms=1", "trigger.readout_ms=4"};
  const std::vector<BenchResult> results = RunBench(options);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_GT(results[0].cycles_per_s, 0.0);
  EXPECT_EQ(results[0].allocations_per_cycle < 0 ? 0.0 : results[0].allocations_per_cycle, 0.0);
}

}  // namespace
}  // namespace tofguard::app
