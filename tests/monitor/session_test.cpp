// The engine as the monitor drives it: paused, stepped, bounded, its options swapped, saved
// and loaded through the dashboard's actions.
#include "monitor/session.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "engine/config.h"
#include "monitor/preset_options.h"
#include "robot/config_file.h"
#include "tests/low_box_course.h"
#include "tests/shell_result.h"

namespace tofguard::monitor {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;

// Polls until `done` holds, at most 10 s.
template <typename Done>
bool Eventually(Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

robot::RunOptions Fast() {
  robot::RunOptions run;
  run.scene_path = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml";
  run.realtime = false;
  return run;
}

TEST(EngineRunnerTest, APausedRunnerRunsOneCyclePerStep) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 0, 4, /*start_paused=*/true);
  runner.Step();
  runner.Step();
  ASSERT_TRUE(Eventually([&] { return runner.cycles_run() == 2; }));
  runner.Stop();
  EXPECT_EQ(runner.cycles_run(), 2u);
  EXPECT_EQ(session.engine().live().cycles.load(), 2u);
  EXPECT_EQ(session.sink().Latest().cycle, 1u);
}

TEST(EngineRunnerTest, StopsAfterItsCycles) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 5, 2);
  ASSERT_TRUE(Eventually([&] { return runner.finished(); }));
  EXPECT_EQ(runner.cycles_run(), 5u);
  EXPECT_EQ(session.engine().live().cycles.load(), 5u);
}

TEST(CarryOutTest, AppliesValidOptionsAndReportsInvalidOnes) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 0, 1, true);
  ControlsState controls;
  DashboardActions apply;
  engine::ProcessingOptions bad = session.engine().processing_options();
  bad.floor.threshold = 0.0001;
  apply.apply = bad;
  CarryOut(apply, &session, &runner, &controls);
  EXPECT_TRUE(controls.message_is_error);
  EXPECT_THAT(controls.message, HasSubstr("threshold"));
  EXPECT_DOUBLE_EQ(session.engine().processing_options().floor.threshold,
                   session.config().processing.floor.threshold);

  engine::ProcessingOptions good = bad;
  good.floor.threshold = 0.1;
  apply.apply = good;
  CarryOut(apply, &session, &runner, &controls);
  EXPECT_FALSE(controls.message_is_error) << controls.message;
  EXPECT_DOUBLE_EQ(session.engine().processing_options().floor.threshold, 0.1);
}

TEST(CarryOutTest, APresetIsAppliedThroughTheEnginesValidatedSwap) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 0, 1, true);
  ControlsState controls;
  for (const char* preset : {"C", "A"}) {  // A's floor calibration: the session has the models
    DashboardActions apply;
    apply.apply = PresetRobot(session.config(), preset).processing;
    CarryOut(apply, &session, &runner, &controls);
    EXPECT_FALSE(controls.message_is_error) << preset << ": " << controls.message;
    EXPECT_THAT(DifferingOptions(session.engine().processing_options(), *apply.apply), IsEmpty())
        << preset;
  }
  EXPECT_EQ(session.engine().processing_options().floor_method[0], nodes::FloorMethod::kCalibrated);
}

TEST(CarryOutTest, ASceneSwitchRestartsTheSensorsAndKeepsTheOptions) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 0, 1, /*start_paused=*/true);
  runner.Step();
  ASSERT_TRUE(Eventually([&] { return runner.cycles_run() == 1; }));
  const uint64_t seen = session.sink().Latest().seq;
  ControlsState controls;
  DashboardActions apply;
  engine::ProcessingOptions options = session.engine().processing_options();
  options.floor.threshold = 0.11;
  apply.apply = options;
  CarryOut(apply, &session, &runner, &controls);

  DashboardActions bad;
  bad.scene = "/nonexistent/scene.yaml";
  CarryOut(bad, &session, &runner, &controls);
  EXPECT_TRUE(controls.message_is_error);
  EXPECT_THAT(controls.message, HasSubstr("/nonexistent/scene.yaml"));
  EXPECT_EQ(session.scene_path(), Fast().scene_path) << "the old scene goes on";

  DashboardActions scene;
  scene.scene = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/default.yaml";
  CarryOut(scene, &session, &runner, &controls);
  EXPECT_FALSE(controls.message_is_error) << controls.message;
  EXPECT_EQ(session.scene_path(), *scene.scene);
  EXPECT_TRUE(runner.paused());
  runner.Step();
  ASSERT_TRUE(Eventually([&] { return runner.cycles_run() == 1; }));
  const robot::CycleSnapshot& s = session.sink().Latest();
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.cycle, 0u) << "a new run";
  EXPECT_GT(s.seq, seen) << "numbered after the old sink's, so the viewer sees it as new";
  EXPECT_DOUBLE_EQ(session.engine().processing_options().floor.threshold, 0.11);
  // The default scene's cube stands in the left camera's view; the flat floor had nothing.
  EXPECT_GT(s.results[0].class_count[static_cast<int>(PixelClass::kObstacle)], 300);
}

// A recording of `cycles` cycles of the default scene under set A, made once per process by
// `tofguard run`.
std::string Recording(uint64_t cycles) {
  const std::string dir =
      (std::filesystem::temp_directory_path() /
       ("tofguard_session_replay_" + std::to_string(getpid()) + "_" + std::to_string(cycles)))
          .string();
  if (!std::filesystem::exists(dir)) {
    const test::Result r = test::Tofguard("run --preset A --cycles " + std::to_string(cycles) +
                                          " --no-status --record " + dir);
    EXPECT_EQ(r.status, 0) << r.output;
  }
  return dir;
}

robot::RunOptions ReplayOf(const std::string& dir) {
  robot::RunOptions run;
  run.replay_dir = dir;
  run.realtime = false;
  return run;
}

// A replay in the monitor plays to its end; a seek goes on from any recorded cycle, also back
// from the end, and gives that cycle's scan as playing through to it does (set A's steps keep no
// state from cycle to cycle).
TEST(CarryOutTest, AReplaySeeksToAnyCycleAndPlaysOnFromThere) {
  const std::string dir = Recording(12);
  Session through(ReplayOf(dir));
  through.engine().Run(8);
  const robot::CycleSnapshot played = through.sink().Latest();
  ASSERT_EQ(played.cycle, 7u);

  Session session(ReplayOf(dir));
  ASSERT_EQ(session.cycles_left(), 12u);
  EngineRunner runner(&session.engine(), session.cycles_left(), 4);
  ASSERT_TRUE(Eventually([&] { return runner.finished(); }));
  EXPECT_EQ(session.sink().Latest().cycle, 11u) << "played to the recording's end";
  runner.SetPaused(true);

  ControlsState controls;
  DashboardActions seek;
  seek.seek = 7;
  CarryOut(seek, &session, &runner, &controls);
  EXPECT_FALSE(controls.message_is_error) << controls.message;
  EXPECT_THAT(controls.message, HasSubstr("cycle 7 (seq 7)"));
  ASSERT_TRUE(Eventually([&] { return runner.cycles_run() == 1; })) << "paused: shows cycle 7";
  const robot::CycleSnapshot& shown = session.sink().Latest();
  EXPECT_EQ(shown.cycle, 7u);
  EXPECT_EQ(shown.scan.range_m, played.scan.range_m);
  EXPECT_EQ(shown.results[0].class_count, played.results[0].class_count);
  EXPECT_FALSE(runner.finished());

  runner.SetPaused(false);  // plays the rest: cycles 8 to 11
  ASSERT_TRUE(Eventually([&] { return runner.finished(); }));
  EXPECT_EQ(runner.cycles_run(), 5u);
  EXPECT_EQ(session.sink().Latest().cycle, 11u);

  DashboardActions past;
  past.seek = 12;
  CarryOut(past, &session, &runner, &controls);
  EXPECT_TRUE(controls.message_is_error);
  EXPECT_THAT(controls.message, HasSubstr("cycle 12 is past the recording's 12 cycles"));

  Session scene(Fast());
  EngineRunner scene_runner(&scene.engine(), 0, 1, true);
  CarryOut(seek, &scene, &scene_runner, &controls);
  EXPECT_TRUE(controls.message_is_error);
  EXPECT_THAT(controls.message, HasSubstr("only a replay can seek"));
  std::filesystem::remove_all(dir);
}

TEST(CarryOutTest, SavedOptionsLoadBackInTheEngineConfigFormat) {
  Session session(Fast());
  EngineRunner runner(&session.engine(), 0, 1, true);
  ControlsState controls;
  controls.options_path = (std::filesystem::temp_directory_path() /
                           ("tofguard_monitor_options_" + std::to_string(getpid()) + ".yaml"))
                              .string();
  controls.edit = session.config().processing;
  controls.edit.floor.threshold = 0.09;
  controls.edit.uncertainty.threshold_m = 0.3;
  controls.edit.smoothing.kind = nodes::SmoothingOptions::Kind::kMedian;
  DashboardActions save;
  save.save_options = true;
  CarryOut(save, &session, &runner, &controls);
  ASSERT_FALSE(controls.message_is_error) << controls.message;
  // The file is a whole robot config: `tofguard run --config` reads it.
  const engine::RobotConfig saved = robot::LoadRobotConfig(controls.options_path);
  EXPECT_DOUBLE_EQ(saved.processing.floor.threshold, 0.09);

  controls.edit = session.config().processing;
  DashboardActions load;
  load.load_options = true;
  CarryOut(load, &session, &runner, &controls);
  ASSERT_FALSE(controls.message_is_error) << controls.message;
  EXPECT_DOUBLE_EQ(controls.edit.floor.threshold, 0.09);
  EXPECT_DOUBLE_EQ(controls.edit.uncertainty.threshold_m, 0.3);
  EXPECT_EQ(controls.edit.smoothing.kind, nodes::SmoothingOptions::Kind::kMedian);
  std::filesystem::remove(controls.options_path);

  controls.options_path = "/nonexistent/dir/options.yaml";
  CarryOut(load, &session, &runner, &controls);
  EXPECT_TRUE(controls.message_is_error);
}

// A drive in the monitor: the runner steps the drive (not the bare engine), the input carries
// the run so far and the course map, and the runner finishes when the drive ends.
TEST(EngineRunnerTest, RunsADriveToItsEnd) {
  robot::DriveOptions drive;
  drive.course_path = test::WriteLowBoxCourse("monitor_low_box_course.yaml", 1.0);
  Session session(drive, Fast());
  EXPECT_THROW(session.SwitchScene(""), tofguard::ConfigError);
  EngineRunner runner(session.Cycles(), 0, 4, /*start_paused=*/true);
  for (int k = 0; k < 3; ++k) runner.Step();
  ASSERT_TRUE(Eventually([&] { return runner.cycles_run() == 3; }));
  {
    const DashboardInput in = session.Input(session.sink().Latest());
    ASSERT_NE(in.drive, nullptr);
    ASSERT_NE(in.course_map, nullptr);
    EXPECT_EQ(in.drive->cycles, 3);
    EXPECT_FALSE(in.drive->finished);
    EXPECT_EQ(session.sink().Latest().cycle, 2u);  // the drive's engine feeds the sink
  }
  runner.SetPaused(false);
  ASSERT_TRUE(Eventually([&] { return runner.finished(); }));
  const DashboardInput in = session.Input(session.sink().Latest());
  EXPECT_TRUE(in.drive->finished);
  EXPECT_EQ(runner.cycles_run(), static_cast<uint64_t>(in.drive->cycles));
}

TEST(EngineRunnerTest, ALaserOnlyDriveHasNothingToShow) {
  robot::DriveOptions drive;
  drive.course_path = test::WriteLowBoxCourse("monitor_low_box_course.yaml");
  drive.laser_only = true;
  EXPECT_THROW(Session(drive, Fast()), tofguard::ConfigError);
}

}  // namespace
}  // namespace tofguard::monitor
