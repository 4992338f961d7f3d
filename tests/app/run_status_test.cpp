// The run's live status line (app/run_command.h).
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/run_command.h"

namespace tofguard::app {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

LiveStatus At120Of300() {
  LiveStatus s;
  s.cycles = 120;
  s.total_cycles = 300;
  s.rate_hz = 10.0;
  s.latency_ms = 1.25;
  s.nearest_m = 0.52f;
  s.max_speed_mps = 0.5;
  return s;
}

TEST(RunStatusTest, ACountedRunShowsTheCycleOfHowManyAndTheTimeLeftFirst) {
  const std::string line = StatusText(At120Of300(), 200);
  EXPECT_EQ(line,
            "cycle 120 of 300, 18 s left  10.0 Hz  latency 1.2 ms  nearest 0.52 m  max speed "
            "0.50 m/s  dropped 0");
}

TEST(RunStatusTest, TheLineFitsANarrowTerminal) {
  const std::string line = StatusText(At120Of300(), 60);
  EXPECT_EQ(line.size(), 59u);
  EXPECT_THAT(line, StartsWith("cycle 120 of 300, 18 s left"));
}

TEST(RunStatusTest, WithoutACountOrARateThereIsNoTimeLeft) {
  LiveStatus s = At120Of300();
  s.total_cycles = 0;
  s.nearest_m = INFINITY;
  EXPECT_THAT(StatusText(s, 200), StartsWith("cycle 120  10.0 Hz"));
  EXPECT_THAT(StatusText(s, 200), HasSubstr("nearest none"));
  s = At120Of300();
  s.rate_hz = 0.0;
  EXPECT_THAT(StatusText(s, 200), StartsWith("cycle 120 of 300  0.0 Hz"));
}

}  // namespace
// Faults first: a source out puts DEGRADED and its reason before everything else, a stop STOP,
// and both survive the cut to a narrow terminal.
TEST(RunStatusTest, ASourceOutComesFirstWithItsReason) {
  LiveStatus s = At120Of300();
  s.out = {"left: overlap", "right: overlap"};
  EXPECT_THAT(StatusText(s, 200), StartsWith("DEGRADED left: overlap, right: overlap | cycle 120"));
  s.max_speed_mps = 0.0;
  EXPECT_THAT(StatusText(s, 60), StartsWith("STOP left: overlap, right: overlap | cycle"));
  EXPECT_LE(StatusText(s, 60).size(), 60u);
  s.out.clear();
  EXPECT_THAT(StatusText(s, 200), StartsWith("STOP | cycle 120"));
}

}  // namespace tofguard::app
