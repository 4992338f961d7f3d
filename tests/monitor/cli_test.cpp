// `tofguard snapshot` and `tofguard monitor` as an operator runs them.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "monitor/png_file.h"
#include "tests/shell_result.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using tofguard::test::Result;
using tofguard::test::Shell;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tofguard_monitor_cli_" + std::to_string(getpid()) + "_" + name))
      .string();
}

std::string Scene(const std::string& name) {
  return std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + name + ".yaml";
}

// The PNG at `path` is width x height and has contrast: a drawn dashboard, not an empty
// window. Removes it.
void ExpectDashboardPng(const std::string& path, int width, int height) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << path;
  EXPECT_EQ(image.cols, width);
  EXPECT_EQ(image.rows, height);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 60.0);
  std::filesystem::remove(path);
}

TEST(MonitorCliTest, SnapshotWritesAPngOfTheRequestedSize) {
  const std::string png = TempPath("snapshot.png");
  const Result r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + png +
                         " --cycles 2 --size 800x600 --preset A --scene " + Scene("box_left"));
  ASSERT_EQ(r.status, 0) << r.output;
  // What made it travels inside it: PNG text chunks.
  const tofguard::monitor::PngText text = tofguard::monitor::ReadPngText(png);
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : text) {
      if (k == key) return v;
    }
    return std::string("(none)");
  };
  EXPECT_EQ(value("tofguard.preset"), "A");
  EXPECT_EQ(value("tofguard.floor"), "left calibrated, right calibrated");
  EXPECT_EQ(value("tofguard.cycle"), "1");
  EXPECT_THAT(value("tofguard.source"), HasSubstr("box_left"));
  EXPECT_THAT(value("Software"), HasSubstr("tofguard "));
  ExpectDashboardPng(png, 800, 600);
}

// A snapshot of a recorded cycle: the recording's robot and frames, the cycle chosen by its seq.
TEST(MonitorCliTest, SnapshotDrawsARecordedCycle) {
  const std::string dir = TempPath("recording");
  std::filesystem::remove_all(dir);
  const std::string bin = TOFGUARD_BINARY;
  ASSERT_EQ(Shell(bin + " run --cycles 8 --no-status --record " + dir).status, 0);
  const std::string png = TempPath("replay.png");
  const Result r =
      Shell(bin + " snapshot --replay " + dir + " --seq 5 --preset slope --out " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cycle 5 of the replay of " + dir + " (seq 5)"));
  ExpectDashboardPng(png, 1280, 720);
  const Result missing = Shell(bin + " snapshot --replay " + dir + " --seq 50 --out " + png);
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.output, HasSubstr("--seq 50: " + dir + " has no whole cycle with that seq"));
  const Result scene =
      Shell(bin + " snapshot --replay " + dir + " --scene " + Scene("box_left") + " --out " + png);
  EXPECT_EQ(scene.status, 2);
  EXPECT_THAT(scene.output, HasSubstr("--scene does not apply"));
  std::filesystem::remove_all(dir);
}

TEST(MonitorCliTest, SnapshotRefusesBadArguments) {
  Result r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("x.jpg"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr(".png"));
  r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("x.png") +
            " --size 12x9000");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("--size"));
  r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("x.png") +
            " --set floor.treshold=0.1");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("treshold"));
  r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("x.png") +
            " --cycles 1 --pin middle,3,3");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("no camera 'middle'"));
  // The PNG's path is checked before the run, the window's before it opens (no display needed).
  const std::string missing = TempPath("no_such_dir") + "/x.png";
  r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --cycles 1000000 --out " + missing);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("--out: " + missing + ": cannot write: No such file"));
  r = Shell("DISPLAY= " + std::string(TOFGUARD_BINARY) + " monitor --screenshot " +
            std::filesystem::temp_directory_path().string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("--screenshot: "));
  EXPECT_THAT(r.output, HasSubstr(": is a directory"));
}

// The help of both as of every command: metavariables and defaults in words.
TEST(MonitorCliTest, HelpShowsMetavariablesAndDefaultsInWords) {
  for (const char* command : {"snapshot", "monitor"}) {
    const Result r = tofguard::test::Tofguard(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command << ": " << r.output;
    for (const char* noise : {"UINT", "TEXT", "FLOAT", "{false}", "in [", "INT"}) {
      EXPECT_THAT(r.output, ::testing::Not(HasSubstr(noise))) << command << ": " << r.output;
    }
    EXPECT_THAT(r.output, ::testing::ContainsRegex(
                              "--size WxH +[A-Za-z]+ size WIDTHxHEIGHT \\(default 1280x720\\)"));
  }
}

TEST(MonitorCliTest, MonitorWithoutADisplaySaysWhatToDo) {
  const Result r = Shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(TOFGUARD_BINARY) +
                         " monitor --frames 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, HasSubstr("xvfb-run"));
}

TEST(MonitorCliTest, MonitorRunsThirtyFramesUnderXvfbAndShowsTheDashboard) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  const std::string png = TempPath("window.png");
  const Result r = Shell("xvfb-run -a -s '-screen 0 1600x1000x24' " + std::string(TOFGUARD_BINARY) +
                         " monitor --frames 30 --size 1024x640 --screenshot " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  ExpectDashboardPng(png, 1024, 640);
}

// A recording in the window: paused on its first cycle, with the seek control.
TEST(MonitorCliTest, MonitorShowsARecordingPausedOnItsFirstCycle) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  const std::string dir = TempPath("recording");
  const Result recorded =
      Shell(std::string(TOFGUARD_BINARY) + " run --cycles 5 --no-status --record " + dir);
  ASSERT_EQ(recorded.status, 0) << recorded.output;
  const std::string png = TempPath("replay_window.png");
  const Result r = Shell("xvfb-run -a -s '-screen 0 1600x1000x24' " + std::string(TOFGUARD_BINARY) +
                         " monitor --replay " + dir + " --paused --frames 20 --size 1024x640 " +
                         "--screenshot " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  ExpectDashboardPng(png, 1024, 640);
  const Result scene = Shell(std::string(TOFGUARD_BINARY) + " monitor --replay " + dir +
                             " --scene " + Scene("default") + " --frames 1");
  EXPECT_EQ(scene.status, 2) << scene.output;
  EXPECT_THAT(scene.output, HasSubstr("--scene does not apply"));
  std::filesystem::remove_all(dir);
}

// A drive in the window, live: the drive's course beside the cameras; and its options checked.
TEST(MonitorCliTest, MonitorShowsADriveLive) {
  const std::string course = std::string(TOFGUARD_SOURCE_DIR) + "/config/courses/blind_spot.yaml";
  Result r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("d.png") +
                   " --drive " + course + " --scene " + Scene("default"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("drop --scene"));
  r = Shell(std::string(TOFGUARD_BINARY) + " snapshot --out " + TempPath("d.png") + " --memory on");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("add --drive COURSE"));
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  const std::string png = TempPath("drive_window.png");
  r = Shell("xvfb-run -a -s '-screen 0 1600x1000x24' " + std::string(TOFGUARD_BINARY) +
            " monitor --drive " + course + " --memory on --frames 20 --size 1024x640 " +
            "--screenshot " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  ExpectDashboardPng(png, 1024, 640);
}

#if TOFGUARD_ROS2
// Two processes as on a robot and an operator's laptop: a headless run publishing its monitor
// stream, and `monitor --connect` under Xvfb drawing it. The robot drives on box_left, whose box
// fills much of the left camera's view: its obstacle pixels (red) must be in the window's left
// camera panel, which only the robot's data can have put there. Domain 47 of its own.
TEST(MonitorCliTest, MonitorConnectsToAHeadlessRobot) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "no xvfb-run";
  const std::string bin = TOFGUARD_BINARY;
  const std::string dds = std::string(TOFGUARD_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml";
  Result r = Shell(bin + " monitor --connect --domain 47 --dds-config " + dds + " --scene " +
                   Scene("box_left"));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("--scene does not apply"));
  r = Shell(bin + " monitor --robot bot");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("apply to --connect"));

  const std::string png = TempPath("connected.png");
  // The robot runs until the monitor is done (then SIGTERM ends it with its summary); the monitor
  // waits for it as long as a sanitized start-up may take.
  const std::string robot = bin + " run --realtime --cycles 3000 --no-status --scene " +
                            Scene("box_left") +
                            " --set ros2.monitor_rate_hz=10 --set ros2.domain_id=47"
                            " --set ros2.robot_name=bot --set ros2.dds_config=" +
                            dds;
  const std::string monitor = bin +
                              " monitor --connect --domain 47 --robot bot --connect-timeout 60"
                              " --dds-config " +
                              dds + " --frames 90 --screenshot " + png;
  r = Shell("xvfb-run -a -s '-screen 0 1600x1000x24' sh -c '" + robot +
            " > /dev/null & robot=$!; " + monitor +
            "; status=$?; kill $robot; wait $robot; exit $status'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cycles of /bot/tofguard/monitor on DDS domain 47"));
  EXPECT_THAT(r.output, Not(HasSubstr("showed 0 cycles")));
  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_EQ(image.size(), cv::Size(1280, 720));
  // The camera panels: the left and second quarters of the window, above the legend. Obstacle
  // pixels are red drawn at the class opacity over the depth colours.
  auto red_share = [&](int x0) {
    const cv::Mat panel = image(cv::Rect(x0, 0, 320, 480));
    int red = 0;
    for (int y = 0; y < panel.rows; ++y) {
      for (int x = 0; x < panel.cols; ++x) {
        const cv::Vec3b bgr = panel.at<cv::Vec3b>(y, x);
        red += bgr[2] > 150 && bgr[2] > 1.8 * bgr[1] && bgr[2] > 1.8 * bgr[0] ? 1 : 0;
      }
    }
    return static_cast<double>(red) / panel.total();
  };
  EXPECT_GT(red_share(0), 0.05) << "the box is not in the left camera's panel";
  EXPECT_LT(red_share(320), 0.01) << "the right camera sees no box";
  std::filesystem::remove(png);
}
#endif

}  // namespace
