#include "app/progress.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace tofguard::app {
namespace {

// Everything written to `file` so far.
std::string Written(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[256];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, n);
  return text;
}

TEST(ProgressLineTest, SaysDoneTotalShareAndTheTimeLeft) {
  EXPECT_EQ(ProgressLine("evaluate", "runs", 34, 120, 41.0),
            "evaluate: 34/120 runs (28 %), 41 s left");
  EXPECT_EQ(ProgressLine("bench", "timed runs", 0, 18, -1.0), "bench: 0/18 timed runs (0 %)");
  EXPECT_EQ(ProgressLine("drive", "runs", 6, 6, 0.0), "drive: 6/6 runs (100 %)");
}

TEST(ProgressLineTest, TimeLeftInSecondsMinutesAndHours) {
  EXPECT_EQ(TimeLeft(41.4), "41 s");
  EXPECT_EQ(TimeLeft(185), "3 min 05 s");
  EXPECT_EQ(TimeLeft(7440), "2 h 04 min");
  EXPECT_EQ(TimeLeft(-1), "0 s");
}

TEST(ProgressLineTest, ALineIsCutToOneColumnLessThanTheTerminal) {
  EXPECT_EQ(FitToWidth("evaluate: 34/120 runs", 10), "evaluate:");
  EXPECT_EQ(FitToWidth("short", 80), "short");
  EXPECT_EQ(FitToWidth("abc", 0), "");
}

TEST(ProgressTest, ATerminalGetsOneLineRewrittenInPlaceAndClearedAtTheEnd) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  double now = 100.0;
  {
    Progress progress("evaluate", "runs",
                      Progress::Output{file, true, 30, [&] { return now; }, 0.2});
    progress.Update(0, 4);
    now += 10.0;
    progress.Update(1, 4);  // 10 s a run: 30 s left
    now += 0.1;             // too soon after the last: skipped
    progress.Update(2, 4);
    now += 10.0;
    progress.Update(4, 4);  // the last is always shown
  }
  EXPECT_EQ(Written(file),
            "\revaluate: 0/4 runs (0 %)\033[K"
            "\revaluate: 1/4 runs (25 %), 30\033[K"  // cut to 29 columns
            "\revaluate: 4/4 runs (100 %)\033[K"
            "\r\033[K");
  std::fclose(file);
}

// The time before the first update (a job's set-up) is no unit's.
TEST(ProgressTest, TheTimeLeftIsTheMeanPaceSinceTheFirstUpdate) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  double now = 0.0;
  {
    Progress progress("calibrate-floor", "frames",
                      Progress::Output{file, true, 80, [&] { return now; }, 0.0});
    now = 30.0;  // the set-up
    progress.Update(1, 11);
    now = 32.0;  // 2 frames a second
    progress.Update(5, 11);
  }
  EXPECT_EQ(Written(file),
            "\rcalibrate-floor: 1/11 frames (9 %)\033[K"
            "\rcalibrate-floor: 5/11 frames (45 %), 3 s left\033[K"
            "\r\033[K");
  std::fclose(file);
}

TEST(ProgressTest, NothingIsWrittenWhenTheOutputIsNoTerminal) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    Progress progress("evaluate", "runs", file);  // a file: not a terminal
    progress.Update(1, 2);
    progress.Update(2, 2);
  }
  EXPECT_EQ(Written(file), "");
  std::fclose(file);
}

TEST(ProgressTest, TheWidthOfNoTerminalIs80) { EXPECT_EQ(TerminalWidth(-1), 80); }

}  // namespace
}  // namespace tofguard::app
