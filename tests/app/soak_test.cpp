// The chaos soak (app/soak.h): its schedule is a function of the seed, its judge catches a
// source that does not come back, and a short real soak of the real-time engine passes.
#include "app/soak.h"

#include <unistd.h>

#include <filesystem>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "robot/config_file.h"

namespace tofguard::app {
using namespace tofguard::engine;
using namespace tofguard::robot;
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(SoakScheduleTest, IsTheSameListForASeedAndCoversEveryKindInTwoMinutes) {
  ScheduleOptions options;  // 1200 cycles: 2 minutes at 10 Hz
  const std::vector<ScheduledFault> a = MakeFaultSchedule(1, options);
  EXPECT_EQ(a, MakeFaultSchedule(1, options));
  EXPECT_FALSE(a == MakeFaultSchedule(2, options));
  std::set<FaultKind> kinds;
  for (size_t i = 0; i < a.size(); ++i) {
    const ScheduledFault& f = a[i];
    kinds.insert(f.kind);
    EXPECT_GE(f.duration_cycles, options.min_duration) << i;
    EXPECT_LE(f.duration_cycles, options.max_duration) << i;
    const uint64_t next = i + 1 < a.size() ? a[i + 1].start_cycle : options.cycles;
    EXPECT_GE(next, f.end_cycle() + options.min_gap) << "quiet gap after fault " << i;
    const bool camera_fault = f.kind != FaultKind::kLaserDead &&
                              f.kind != FaultKind::kLaserFrozen && f.kind != FaultKind::kOverload;
    if (camera_fault) {
      EXPECT_TRUE(f.camera == 0 || f.camera == 1) << i;
    } else {
      EXPECT_EQ(f.camera, -1) << i;
    }
  }
  EXPECT_GE(a.front().start_cycle, static_cast<uint64_t>(options.warmup_cycles));
  EXPECT_EQ(kinds.size(), static_cast<size_t>(kFaultKindCount));
}

// A healthy delivered cycle at 0.4 m/s, entering the graph at cycle x 100 ms, out 2 ms later.
SoakCycle Healthy(uint64_t cycle) {
  SoakCycle c;
  c.cycle = cycle;
  c.frame_ok = {true, true};
  c.laser_ok = true;
  c.max_speed_mps = c.full_speed_mps = c.latency_speed_mps = 0.4;
  c.post_wall_ns = static_cast<int64_t>(cycle) * 100'000'000;
  c.out_wall_ns = c.post_wall_ns + 2'000'000;
  return c;
}

// Camera 1 dead in cycles 5-7 (its Acquire 1 ms after each cycle entered), out until `back`.
std::vector<SoakCycle> CameraOneOut(uint64_t back, std::vector<ScheduledFault>* schedule,
                                    std::vector<FaultRecord>* records) {
  *schedule = {{FaultKind::kCameraDead, 1, 5, 3}};
  *records = {{501'000'000, 701'000'000, 3}};
  std::vector<SoakCycle> cycles;
  for (uint64_t k = 0; k < 20; ++k) {
    SoakCycle c = Healthy(k);
    if (k >= 5 && k < back) {
      c.frame_ok[1] = false;
      c.frame_fault[1] = k < 8 ? nodes::InputFault::kMissing : nodes::InputFault::kRecovering;
      c.degraded_any = true;
      c.max_speed_mps = 0.2;
    }
    cycles.push_back(c);
  }
  return cycles;
}

TEST(SoakJudgeTest, MeasuresTimeToSafeAndToFullSpeed) {
  std::vector<ScheduledFault> schedule;
  std::vector<FaultRecord> records;
  const std::vector<SoakCycle> cycles = CameraOneOut(10, &schedule, &records);
  RunStats stats;
  const SoakReport r = EvaluateSoak(schedule, records, cycles, stats, 3, 0.5);
  ASSERT_TRUE(r.passed()) << r.failures.front().what;
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_NEAR(r.faults[0].time_to_safe_ms, 1.0, 1e-9);  // 502 ms out - 501 ms in
  EXPECT_EQ(r.faults[0].reason, "missing");
  EXPECT_EQ(r.faults[0].ended_cycle, 7u);
  EXPECT_EQ(r.faults[0].full_speed_cycles, 3);          // cycle 10, the 3rd good one
  EXPECT_NEAR(r.faults[0].full_speed_ms, 301.0, 1e-9);  // 1002 ms - 701 ms
  EXPECT_EQ(r.kinds[static_cast<int>(FaultKind::kCameraDead)].faults, 1);
}

TEST(SoakJudgeTest, ASourceThatStaysOutFails) {
  std::vector<ScheduledFault> schedule;
  std::vector<FaultRecord> records;
  const std::vector<SoakCycle> cycles = CameraOneOut(20, &schedule, &records);
  const SoakReport r = EvaluateSoak(schedule, records, cycles, RunStats{}, 3, 0.5);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].fault, 0);
  EXPECT_EQ(r.failures[0].what, "not back at full speed before the next fault");
}

TEST(SoakJudgeTest, AFaultySourceReportedOkOrAnUncountedLostCycleFails) {
  std::vector<ScheduledFault> schedule;
  std::vector<FaultRecord> records;
  std::vector<SoakCycle> cycles = CameraOneOut(10, &schedule, &records);
  cycles[6].frame_ok[1] = true;       // the engine used camera 1 in a faulty cycle
  cycles.erase(cycles.begin() + 15);  // and cycle 15 never came out, not counted as dropped
  const SoakReport r = EvaluateSoak(schedule, records, cycles, RunStats{}, 3, 0.5);
  std::ostringstream whats;
  for (const SoakFailure& f : r.failures) whats << f.what << "\n";
  EXPECT_NE(whats.str().find("faulty source reported ok"), std::string::npos) << whats.str();
  EXPECT_NE(whats.str().find("1 cycles lost outside an overload"), std::string::npos)
      << whats.str();
  EXPECT_NE(whats.str().find("1 cycles missing from the scans, 0 counted dropped"),
            std::string::npos)
      << whats.str();
}

// 15 s on the wall clock: the real-time engine on the simulated robot, five faults (the hung
// driver and the overload among them), every check of the 2-minute soak.
TEST(SoakTest, AShortRealSoakPassesItsChecks) {
  SoakOptions options;
  options.seconds = 15.0;
  options.seed = 7;
  options.kinds = {FaultKind::kCameraHang, FaultKind::kOverload, FaultKind::kCameraFrozen,
                   FaultKind::kLaserDead, FaultKind::kClockJump};
  // AddressSanitizer's quarantine holds freed blocks (up to 256 MiB): RSS is not the engine's.
  if (kAddressSanitizer) options.memory_margin_mib = 1024.0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tofguard_soak_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  options.record_dir = dir.string();
  const SoakReport r = RunSoak(options);
  std::filesystem::remove_all(dir);
  std::ostringstream printed;
  PrintSoakReport(r, printed);
  EXPECT_TRUE(r.passed()) << printed.str();
  EXPECT_GE(r.faults.size(), 4u) << printed.str();
  EXPECT_EQ(r.delivered + r.stats.dropped, 150u);
  ASSERT_TRUE(r.recorded);
  EXPECT_EQ(r.recorded_written + r.recorded_dropped, r.delivered) << printed.str();
  EXPECT_EQ(r.replayable_cycles, r.recorded_written);
}

}  // namespace
}  // namespace tofguard::app
