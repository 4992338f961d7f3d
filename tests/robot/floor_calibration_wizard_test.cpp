// The monitor's floor-calibration wizard on the real engine: fed the snapshots the viewer gets,
// it collects N frames, judges the result, and only a commit changes the engine's floor models.
// Fast mode, one Run(1) per cycle, no sleeps.
#include "robot/floor_calibration_wizard.h"

#include <unistd.h>

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot/config_file.h"
#include "robot/floor_calibration_job.h"
#include "robot/floor_model_file.h"
#include "robot/simulated_robot.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

using ::testing::HasSubstr;
using State = FloorCalibrationWizard::State;

// The default robot, starting without a floor model.
RobotConfig WizardConfig() {
  RobotConfig c = LoadRobotConfig("");
  c.processing.floor_method.assign(c.processing.floor_method.size(), nodes::FloorMethod::kSimple);
  return c;
}

class FloorCalibrationWizardTest : public ::testing::Test {
 protected:
  explicit FloorCalibrationWizardTest(const char* scene = "flat_floor")
      : config_(Config()),
        robot_(MakeSimulatedRobot(config_, LoadScene(std::string(TOFGUARD_SOURCE_DIR) +
                                                     "/config/scenes/" + scene + ".yaml"))),
        engine_(config_, robot_.sensors(), RunSettings{2, false}),
        wizard_(config_) {
    engine_.AddSink(&sink_);
  }
  static RobotConfig Config() { return WizardConfig(); }
  // Runs a cycle and feeds its snapshot; returns whether the wizard used it.
  bool Cycle() {
    engine_.Run(1);
    return wizard_.Feed(sink_.Latest());
  }

  RobotConfig config_;
  SimulatedRobot robot_;
  LatestSnapshotSink sink_;
  Engine engine_;
  FloorCalibrationWizard wizard_;
};

TEST_F(FloorCalibrationWizardTest, CollectsTheFramesWithProgressThenShowsTheResult) {
  EXPECT_EQ(wizard_.state(), State::kIdle);
  EXPECT_FALSE(Cycle()) << "idle: nothing collected";
  wizard_.Start(4);
  for (int k = 1; k <= 3; ++k) {
    ASSERT_TRUE(Cycle());
    EXPECT_EQ(wizard_.state(), State::kCollecting);
    EXPECT_DOUBLE_EQ(wizard_.progress(), k / 4.0);
  }
  EXPECT_FALSE(wizard_.Feed(sink_.Latest())) << "the same cycle twice";
  EXPECT_DOUBLE_EQ(wizard_.progress(), 0.75);
  ASSERT_TRUE(Cycle());
  ASSERT_EQ(wizard_.state(), State::kReview);
  EXPECT_FALSE(Cycle()) << "reviewing: nothing more collected";
  for (const CameraCalibrationResult& r : wizard_.results()) {
    EXPECT_EQ(r.frames, 4);
    EXPECT_GT(r.valid_share, 0.9);
    EXPECT_LT(r.residual_rms_m, 0.01);
    EXPECT_LT(std::abs(r.pitch_deg), 3.0);
    EXPECT_LT(std::abs(r.roll_deg), 3.0);
    EXPECT_LT(std::abs(r.height_m), 0.06);
    EXPECT_TRUE(r.pass) << r.verdict;
    // On free floor the calibrated test finds (nearly) no obstacle or drop.
    const int pixels = 64 * 48;
    EXPECT_LT(r.after[static_cast<int>(PixelClass::kObstacle)] +
                  r.after[static_cast<int>(PixelClass::kNegative)],
              0.01 * pixels);
    EXPECT_GT(r.after[static_cast<int>(PixelClass::kFloor)], 0.8 * pixels);
    int before = 0;
    for (int n : r.before) before += n;
    EXPECT_EQ(before, pixels);
  }
  EXPECT_TRUE(wizard_.pass());
}

TEST_F(FloorCalibrationWizardTest, CommitSetsTheEnginesModelsAndWritesTheFile) {
  ASSERT_FALSE(engine_.has_floor_model(0));
  wizard_.Start(3);
  while (wizard_.state() != State::kReview) Cycle();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("tofguard_wizard_" + std::to_string(getpid()) + ".yaml"))
                               .string();
  ASSERT_EQ(wizard_.Commit(&engine_, path), "");
  EXPECT_EQ(wizard_.state(), State::kIdle);
  EXPECT_TRUE(engine_.has_floor_model(0));
  EXPECT_TRUE(engine_.has_floor_model(1));
  // The engine now accepts the calibrated floor test, and the file loads back for this robot.
  ProcessingOptions calibrated = engine_.processing_options();
  calibrated.floor_method.assign(calibrated.floor_method.size(), nodes::FloorMethod::kCalibrated);
  EXPECT_EQ(engine_.SetProcessingOptions(calibrated), "");
  const FloorModels loaded = LoadFloorModels(path, config_);
  EXPECT_EQ(loaded[1].frames, 3);
  EXPECT_NEAR(loaded[1].range_m(24, 32), wizard_.models()[1].range_m(24, 32), 1e-3);
  std::filesystem::remove(path);
}

// The wizard has no card step: a new model keeps the amplitude slope of the camera's model in
// use (the camera's, not the floor's), with the new floor's own amplitude.
TEST_F(FloorCalibrationWizardTest, ANewModelKeepsTheCamerasAmplitudeSlope) {
  wizard_.Start(2);
  while (wizard_.state() != State::kReview) Cycle();
  EXPECT_FALSE(wizard_.models()[0].log_amplitude.empty());
  ASSERT_EQ(wizard_.Commit(&engine_, ""), "");
  EXPECT_EQ(engine_.floor_amplitude_slope(0), 0.0f) << "none measured yet";
  nodes::FloorModel measured = wizard_.models()[0];
  measured.amplitude_slope_m = -0.021f;
  ASSERT_EQ(engine_.SetFloorModel(0, measured), "");
  wizard_.Start(2);
  while (wizard_.state() != State::kReview) Cycle();
  ASSERT_EQ(wizard_.Commit(&engine_, ""), "");
  EXPECT_EQ(engine_.floor_amplitude_slope(0), -0.021f);
  EXPECT_EQ(engine_.floor_amplitude_slope(1), 0.0f);
}

TEST_F(FloorCalibrationWizardTest, DiscardLeavesTheEnginesModelsAlone) {
  wizard_.Start(2);
  while (wizard_.state() != State::kReview) Cycle();
  wizard_.Discard();
  EXPECT_EQ(wizard_.state(), State::kIdle);
  EXPECT_FALSE(engine_.has_floor_model(0));
  EXPECT_FALSE(engine_.has_floor_model(1));
  EXPECT_THAT(wizard_.Commit(&engine_, ""), HasSubstr("no calibration"));
  EXPECT_FALSE(engine_.has_floor_model(0));
}

class FloorCalibrationWizardClutteredTest : public FloorCalibrationWizardTest {
 protected:
  FloorCalibrationWizardClutteredTest() : FloorCalibrationWizardTest("default") {}
};

TEST_F(FloorCalibrationWizardClutteredTest, ObjectsInViewFailTheVerdict) {
  wizard_.Start(3);
  while (wizard_.state() != State::kReview) Cycle();
  EXPECT_FALSE(wizard_.pass());
  EXPECT_THAT(wizard_.results()[0].verdict, HasSubstr("residual RMS"));
}

// calibrate-floor's job (robot::CalibrateFloor, then JudgeFloorModel) and the wizard judge the
// same frames alike: the default scene's cube and tape fail both on the residual, a free floor
// passes both (tests/app/cli_test.cpp runs the command on both).
void ExpectTheJobJudgesAsTheWizard(const std::string& scene, bool pass) {
  const RobotConfig config = WizardConfig();
  SimulatedRobot robot = MakeSimulatedRobot(
      config, LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + scene + ".yaml"));
  LatestSnapshotSink sink;
  Engine engine(config, robot.sensors(), RunSettings{2, false});
  engine.AddSink(&sink);
  FloorCalibrationWizard wizard(config);
  wizard.Start(config.floor_calibration.frames);
  while (wizard.state() != State::kReview) {
    engine.Run(1);
    wizard.Feed(sink.Latest());
  }
  SimulatedRobot fresh = MakeSimulatedRobot(
      config, LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + scene + ".yaml"));
  FloorCalibrationReport report;
  const FloorModels models =
      CalibrateFloor(config, fresh.sensors().cameras, 0, &report, /*first_cycle=*/0);
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    CameraCalibrationResult job;
    JudgeFloorModel(models[i], config.cameras[i], FloorVerdictLimits{}, &job);
    const CameraCalibrationResult& shown = wizard.results()[i];
    EXPECT_EQ(job.pass, pass) << scene << " camera " << i << ": " << job.verdict;
    EXPECT_EQ(shown.pass, pass) << scene << " camera " << i << ": " << shown.verdict;
    EXPECT_NEAR(job.residual_rms_m, shown.residual_rms_m, 0.1 * job.residual_rms_m + 0.002)
        << scene << " camera " << i;
    if (!pass) {
      EXPECT_THAT(job.verdict, HasSubstr("residual RMS"));
      EXPECT_THAT(shown.verdict, HasSubstr("residual RMS"));
    }
  }
}

TEST(FloorCalibrationRuleTest, TheCalibrateFloorJobAndTheWizardJudgeAlike) {
  ExpectTheJobJudgesAsTheWizard("default", false);
  ExpectTheJobJudgesAsTheWizard("flat_floor", true);
}

}  // namespace
}  // namespace tofguard::robot
