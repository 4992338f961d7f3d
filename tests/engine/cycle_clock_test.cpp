// The engine's cycle clock (engine/cycle_clock.h) driven by hand: fast mode never drops and
// waits for tokens; real time waits for each cycle's data, and under overload the oldest
// waiting cycle gives way to the newest.
#include "engine/cycle_clock.h"

#include <vector>

#include <gtest/gtest.h>

#include "robot/config_file.h"

namespace tofguard::engine {
namespace {

class CycleClockTest : public ::testing::Test {
 protected:
  CycleClockTest()
      : config(robot::LoadRobotConfig("")),
        chain(config.trigger, config.rate_hz,
              {config.cameras[0].integration_s, config.cameras[1].integration_s}) {}

  // Wall time at which cycle `n`'s data is complete, for a run started at wall time 0 on cycle 0.
  int64_t Due(uint64_t n) const { return chain.Timing(n).complete_ns() - chain.Timing(0).start_ns; }

  RobotConfig config;
  hw::TriggerChain chain;
};

TEST_F(CycleClockTest, FastModePostsEveryCycleInOrderAndMarksTheLast) {
  CycleClock clock(&chain, /*realtime=*/false, /*pending_depth=*/1);
  clock.BeginRun(5, 0);
  std::vector<uint64_t> posted;
  for (int step = 0; step < 20; ++step) {
    const ClockAction a = clock.Next(step, /*token_free=*/true, /*stop=*/false);
    if (a.kind == ClockAction::kDone) break;
    ASSERT_EQ(a.kind, ClockAction::kPost);
    EXPECT_EQ(a.last_of_run, a.cycle == 4);
    posted.push_back(a.cycle);
  }
  EXPECT_EQ(posted, (std::vector<uint64_t>{0, 1, 2, 3, 4}));
  // The next run goes on numbering.
  clock.BeginRun(1, 100);
  EXPECT_EQ(clock.Next(100, true, false).cycle, 5u);
}

// A clock started at cycle 7 (a replay sought there) posts from 7 and, in real time, waits for
// cycle 7's data as a clock started at 0 waits for cycle 0's.
TEST_F(CycleClockTest, AClockStartedAtACycleBeginsThere) {
  for (const bool realtime : {false, true}) {
    CycleClock clock(&chain, realtime, 1, /*first_cycle=*/7);
    EXPECT_EQ(clock.next_cycle(), 7u);
    clock.BeginRun(2, 0);
    const int64_t due = Due(7) - (chain.Timing(7).start_ns - chain.Timing(0).start_ns);
    if (realtime) {
      const ClockAction wait = clock.Next(0, true, false);
      ASSERT_EQ(wait.kind, ClockAction::kWaitUntil);
      EXPECT_EQ(wait.until_ns, due);
    }
    const ClockAction post = clock.Next(due, true, false);
    ASSERT_EQ(post.kind, ClockAction::kPost) << realtime;
    EXPECT_EQ(post.cycle, 7u);
    EXPECT_EQ(clock.Next(due + Due(1), true, false).cycle, 8u) << realtime;
  }
}

TEST_F(CycleClockTest, FastModeWaitsForATokenAndNeverDrops) {
  CycleClock clock(&chain, false, 2);
  clock.BeginRun(10, 0);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(clock.Next(k, /*token_free=*/false, false).kind, ClockAction::kWaitForToken);
  }
  EXPECT_EQ(clock.next_cycle(), 2u);  // the ring holds two; nothing beyond
  EXPECT_EQ(clock.Next(10, true, false).cycle, 0u);
}

TEST_F(CycleClockTest, RealTimeWaitsUntilTheCyclesDataIsComplete) {
  CycleClock clock(&chain, /*realtime=*/true, 1);
  clock.BeginRun(3, 0);
  const ClockAction wait = clock.Next(0, true, false);
  ASSERT_EQ(wait.kind, ClockAction::kWaitUntil);
  EXPECT_EQ(wait.until_ns, Due(0));
  const ClockAction post = clock.Next(Due(0), true, false);
  ASSERT_EQ(post.kind, ClockAction::kPost);
  EXPECT_EQ(post.cycle, 0u);
  EXPECT_EQ(post.due_wall_ns, Due(0));
  EXPECT_EQ(clock.Next(Due(0), true, false).until_ns, Due(1));
}

TEST_F(CycleClockTest, RealTimeOverloadDropsTheOldestWaitingCycleForTheNewest) {
  CycleClock clock(&chain, true, 1);
  clock.BeginRun(100, 0);
  // No token for four cycles' time: cycles 0..3 become available one after another, each
  // newer one pushing out the one waiting.
  const int64_t late = Due(3);
  int dropped = 0;
  ClockAction a;
  do {
    a = clock.Next(late, /*token_free=*/false, false);
    if (a.kind == ClockAction::kDropped) ++dropped;
  } while (a.kind == ClockAction::kDropped);
  EXPECT_EQ(dropped, 3);
  EXPECT_EQ(a.kind, ClockAction::kWaitUntil);
  EXPECT_EQ(a.until_ns, Due(4));
  const ClockAction post = clock.Next(late, true, false);
  ASSERT_EQ(post.kind, ClockAction::kPost);
  EXPECT_EQ(post.cycle, 3u);  // the newest, not the oldest
}

TEST_F(CycleClockTest, AStopLetsNoNewCycleInButPostsTheWaitingOne) {
  CycleClock clock(&chain, false, 1);
  clock.BeginRun(10, 0);
  ASSERT_EQ(clock.Next(0, false, false).kind, ClockAction::kWaitForToken);  // cycle 0 waits
  const ClockAction post = clock.Next(1, true, /*stop=*/true);
  ASSERT_EQ(post.kind, ClockAction::kPost);
  EXPECT_EQ(post.cycle, 0u);
  EXPECT_TRUE(post.last_of_run);
  EXPECT_EQ(clock.Next(2, true, true).kind, ClockAction::kDone);
}

}  // namespace
}  // namespace tofguard::engine
