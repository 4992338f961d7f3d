// Floor calibration end to end: the job, the model file, the checks against the camera, and
// the engine's use of the model (including switching methods between cycles).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "engine/engine.h"
#include "robot/config_file.h"
#include "robot/floor_calibration_job.h"
#include "robot/floor_model_file.h"
#include "robot/simulated_robot.h"
#include "tests/error_of.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tofguard_floor_model_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::shared_ptr<const hw::Scene> FlatFloor() {
  return LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml");
}

FloorModels Calibrate(const RobotConfig& config, FloorCalibrationReport* report = nullptr) {
  SimulatedRobot robot = MakeSimulatedRobot(config, FlatFloor());
  return CalibrateFloor(config, {robot.cameras[0].get(), robot.cameras[1].get()}, 0, report);
}

TEST(FloorModelFileTest, SavedModelsLoadBackForTheSameCameras) {
  const RobotConfig config = LoadRobotConfig("");
  const FloorModels models = Calibrate(config);
  const std::string path = TempPath("model.yaml");
  SaveFloorModels(models, path, "test");
  const FloorModels back = LoadFloorModels(path, config);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_EQ(back[i].key.Mismatch(models[i].key), "");
    EXPECT_EQ(back[i].frames, 15);
    ASSERT_EQ(back[i].range_m.size(), models[i].range_m.size());
    for (int v = 0; v < back[i].range_m.rows; ++v) {
      for (int u = 0; u < back[i].range_m.cols; ++u) {
        EXPECT_NEAR(back[i].range_m(v, u), models[i].range_m(v, u), 1e-5);
      }
    }
    ASSERT_EQ(back[i].reliable_sd_m.size(), models[i].range_m.size());
    for (int v = 0; v < back[i].reliable_sd_m.rows; ++v) {
      for (int u = 0; u < back[i].reliable_sd_m.cols; ++u) {
        const float sd = models[i].reliable_sd_m(v, u);
        if (std::isnan(sd)) {
          EXPECT_TRUE(std::isnan(back[i].reliable_sd_m(v, u)));
        } else {
          EXPECT_NEAR(back[i].reliable_sd_m(v, u), sd, 1e-7);
        }
        const float dl = models[i].reliable_dl_m(v, u);
        if (std::isnan(dl)) {
          EXPECT_TRUE(std::isnan(back[i].reliable_dl_m(v, u)));
        } else {
          EXPECT_NEAR(back[i].reliable_dl_m(v, u), dl, 1e-6);  // 6 digits
        }
      }
    }
  }
  std::filesystem::remove(path);
}

TEST(FloorModelFileTest, TheAmplitudeCalibrationLoadsBack) {
  const RobotConfig config = LoadRobotConfig("");
  FloorModels models = CalibrateOnFloor(config, FlatFloor(), 0, nullptr);
  const std::string path = TempPath("amplitude.yaml");
  SaveFloorModels(models, path, "test");
  const FloorModels back = LoadFloorModels(path, config);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_NE(models[i].amplitude_slope_m, 0.0f);
    EXPECT_NEAR(back[i].amplitude_slope_m, models[i].amplitude_slope_m, 1e-8);
    ASSERT_EQ(back[i].log_amplitude.size(), models[i].log_amplitude.size());
    for (int v = 0; v < back[i].log_amplitude.rows; ++v) {
      for (int u = 0; u < back[i].log_amplitude.cols; ++u) {
        EXPECT_NEAR(back[i].log_amplitude(v, u), models[i].log_amplitude(v, u), 1e-5);
      }
    }
  }
  std::filesystem::remove(path);
}

// A model file written before the reliable readings' noise was kept still loads: without it
// the noise-aware window falls back to the relative one (PooledFloorNoise is empty).
TEST(FloorModelFileTest, AModelWithoutTheReliableNoiseLoadsWithoutIt) {
  const RobotConfig config = LoadRobotConfig("");
  const std::string path = TempPath("old_model.yaml");
  SaveFloorModels(Calibrate(config), path, "test");
  std::stringstream kept;
  {
    std::ifstream in(path);
    std::string line;
    bool skipping = false;
    while (std::getline(in, line)) {
      if (line.rfind("    reliable_sd_m:", 0) == 0 || line.rfind("    reliable_dl_m:", 0) == 0) {
        skipping = true;
        continue;
      }
      if (skipping && line.rfind("      - ", 0) == 0) continue;
      skipping = false;
      kept << line << "\n";
    }
  }
  std::ofstream(path) << kept.str();
  const FloorModels back = LoadFloorModels(path, config);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_TRUE(back[i].reliable_sd_m.empty());
    EXPECT_TRUE(back[i].reliable_dl_m.empty());
    EXPECT_FALSE(back[i].sd_m.empty());
    EXPECT_TRUE(nodes::PooledFloorNoise(back[i]).empty());
    EXPECT_EQ(nodes::FloorNoisePerDl(back[i]), 0.0f);
  }
  std::filesystem::remove(path);
}

TEST(FloorModelFileTest, AModelThatDoesNotFitTheCameraIsRefused) {
  const std::string path = TempPath("refused.yaml");
  SaveFloorModels(Calibrate(LoadRobotConfig("")), path, "");
  auto error = [&](const std::string& setting) {
    return ErrorOf([&] { LoadFloorModels(path, LoadRobotConfig("", {setting})); });
  };
  EXPECT_THAT(error("cameras[0].mount.pitch_deg=40"),
              AllOf(HasSubstr(path + ":"), HasSubstr("camera 'left'"),
                    HasSubstr("mount pitch 45 deg in the model, 40 deg configured"),
                    HasSubstr("recalibrate")));
  EXPECT_THAT(error("cameras[1].integration_us=1500"),
              AllOf(HasSubstr("camera 'right'"), HasSubstr("integration time")));
  EXPECT_THAT(error("cameras[0].width=32"), HasSubstr("resolution 64x48 in the model, 32x48"));
  EXPECT_THAT(error("cameras[0].name=front"), HasSubstr("no floor model for camera 'front'"));
  std::filesystem::remove(path);
}

// Other optics on the same sensor (a ROS 2 driver's CameraInfo replaces the configured fields of
// view) put every pixel's floor elsewhere: the model records the pixel geometry it was made with.
TEST(FloorModelFileTest, AModelMadeWithOtherOpticsIsRefused) {
  const std::string path = TempPath("optics.yaml");
  SaveFloorModels(Calibrate(LoadRobotConfig("")), path, "");
  auto error = [&](const std::string& setting) {
    return ErrorOf([&] { LoadFloorModels(path, LoadRobotConfig("", {setting})); });
  };
  EXPECT_THAT(error("cameras[0].fov_h_deg=55"),
              AllOf(HasSubstr("camera 'left'"), HasSubstr("focal length fx 87.92 px in the model"),
                    HasSubstr("recalibrate")));
  EXPECT_THAT(error("cameras[1].cy_px=20"), HasSubstr("principal point cy 23.5 px in the model"));
  EXPECT_THAT(error("cameras[0].k1=-0.2"),
              HasSubstr("distortion k1 0 in the model, -0.2 configured"));
  EXPECT_THAT(error("cameras[0].rotation_deg=180"), HasSubstr("image rotation"));
  // The same optics, written out as a pinhole, fit.
  const CameraIntrinsics in = LoadRobotConfig("").cameras[0].intrinsics;
  EXPECT_NO_THROW(
      LoadFloorModels(path, LoadRobotConfig("", {"cameras[0].fx_px=" + std::to_string(in.fx()),
                                                 "cameras[0].fy_px=" + std::to_string(in.fy())})));
  // A model of format 1 recorded no optics: refused, not trusted.
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  std::string old = text.str();
  old.replace(old.find("tofguard-floor-model-2"), 22, "tofguard-floor-model-1");
  std::ofstream(path) << old;
  EXPECT_THAT(ErrorOf([&] { LoadFloorModels(path, LoadRobotConfig("")); }),
              AllOf(HasSubstr("records no camera intrinsics"), HasSubstr("recalibrate")));
  std::filesystem::remove(path);
}

TEST(FloorModelFileTest, AMalformedFileNamesTheFileLineAndKey) {
  const std::string good = TempPath("good.yaml");
  SaveFloorModels(Calibrate(LoadRobotConfig("")), good, "");
  std::stringstream text;
  text << std::ifstream(good).rdbuf();
  std::string damaged = text.str();
  const size_t row = damaged.find("      - [", damaged.find("range_m:"));
  damaged.replace(row, 9, "      - [oops, ");
  const std::string bad = TempPath("bad.yaml");
  std::ofstream(bad) << damaged;
  EXPECT_THAT(ErrorOf([&] { LoadFloorModels(bad, LoadRobotConfig("")); }),
              AllOf(HasSubstr(bad + ":"), HasSubstr("cameras[0].range_m: row 0"),
                    HasSubstr("expected 64 numbers")));
  std::ofstream(bad) << "format: something-else\n";
  EXPECT_THAT(ErrorOf([&] { LoadFloorModels(bad, LoadRobotConfig("")); }),
              HasSubstr("not a tofguard floor model"));
  EXPECT_THAT(ErrorOf([&] { LoadFloorModels(TempPath("missing.yaml"), LoadRobotConfig("")); }),
              HasSubstr("missing.yaml"));
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
}

// With a systematic per-pixel error in the camera (fixed-pattern offsets), the calibrated floor
// is nearer to what the camera reads than the mount geometry is: the reason for calibrating.
// Smoothing is off so that the frame compared is the classification's input as it is.
TEST(FloorCalibrationJobTest, CalibratedFloorErrorIsBelowTheUncalibrated) {
  RobotConfig config =
      LoadRobotConfig("", {"simulation.fixed_pattern_sd_m=0.03", "smoothing.kind=off"});
  FloorCalibrationReport report;
  const FloorModels models = Calibrate(config, &report);
  SimulatedRobot robot = MakeSimulatedRobot(config, FlatFloor());
  const hw::TriggerChain chain(config.trigger, config.rate_hz,
                               {config.cameras[0].integration_s, config.cameras[1].integration_s});
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    const CameraConfig& cam = config.cameras[i];
    EXPECT_EQ(report.cameras[i].invalid_pixels, 0);
    TofFrame frame;
    ASSERT_TRUE(robot.cameras[i]->Acquire(7, chain.Timing(7).camera[i], &frame));
    const PixelGeometry geometry = ComputePixelGeometry(cam.intrinsics, cam.mount);
    const nodes::RelativeFloorError uncalibrated =
        nodes::MeasureRelativeFloorError(frame.distance_m, geometry.floor_range_m);
    const nodes::RelativeFloorError calibrated = nodes::MeasureRelativeFloorError(
        frame.distance_m, nodes::CalibratedFloorRange(models[i], geometry.floor_range_m));
    EXPECT_LT(calibrated.mean_abs, 0.7 * uncalibrated.mean_abs) << cam.name;
    EXPECT_LT(calibrated.max_abs, uncalibrated.max_abs) << cam.name;
  }
}

// The floor once more under a darker card measures the simulated camera's amplitude term (its
// range change per e-fold of amplitude) to within the frames' common jitter, and finds none
// where the simulator has none.
TEST(FloorCalibrationJobTest, TheCardMeasuresTheCamerasRangeChangePerEFoldOfAmplitude) {
  const RobotConfig config = LoadRobotConfig("");
  FloorCalibrationReport report;
  const FloorModels models = CalibrateOnFloor(config, FlatFloor(), 0, &report);
  const double truth = config.simulation.amplitude_bias_m;
  ASSERT_LT(truth, 0.0);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_TRUE(report.cameras[i].card);
    EXPECT_GT(report.cameras[i].amplitude.pixels, 1000);
    EXPECT_NEAR(models[i].amplitude_slope_m, truth, 0.25 * -truth) << config.cameras[i].name;
  }
  EXPECT_THAT(FormatFloorCalibrationReport(report), HasSubstr("per e-fold of amplitude"));
  const FloorModels none = CalibrateOnFloor(LoadRobotConfig("", {"simulation.amplitude_bias_m=0"}),
                                            FlatFloor(), 0, nullptr);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_LT(std::abs(none[i].amplitude_slope_m), 0.25 * -truth) << config.cameras[i].name;
  }
  const FloorModels no_card = CalibrateOnFloor(
      LoadRobotConfig("", {"floor_calibration.card_reflectivity=0"}), FlatFloor(), 0, &report);
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_EQ(no_card[i].amplitude_slope_m, 0.0f);
    EXPECT_FALSE(no_card[i].log_amplitude.empty());
    EXPECT_FALSE(report.cameras[i].card);
  }
}

// Counts obstacle pixels over a run.
struct ObstaclePixels : ScanSink {
  void Consume(const CycleSlot& slot) override {
    for (const CameraResult& r : slot.results) {
      count += r.class_count[static_cast<int>(PixelClass::kObstacle)];
    }
  }
  int64_t count = 0;
};

TEST(CalibratedFloorTest, TheOptionPicksTheExtrapolatedReferenceAndTheNoiseFromDl) {
  const RobotConfig config = LoadRobotConfig("");
  const FloorModels models = Calibrate(config);
  const CameraConfig& cam = config.cameras[0];
  const PixelGeometry geometry = ComputePixelGeometry(cam.intrinsics, cam.mount);
  const CalibratedFloor floor = CalibratedFloor::Of(models[0], geometry.floor_range_m);
  nodes::FloorOptions options;
  nodes::FloorReference r = floor.Reference(options, &geometry);
  EXPECT_EQ(r.geometry, &geometry);
  EXPECT_EQ(r.calibrated_range_m, &floor.expected_range_m);
  EXPECT_EQ(r.calibrated_noise.sd_m, &floor.noise_sd_m);
  EXPECT_EQ(r.calibrated_noise.per_dl, 0.0f) << "the thesis's model: no noise from dL";
  options.extrapolate_reference = true;
  r = floor.Reference(options, &geometry);
  EXPECT_EQ(r.calibrated_range_m, &floor.extrapolated_range_m);
  EXPECT_GT(floor.noise_per_dl, 0.0f);
  EXPECT_EQ(r.calibrated_noise.per_dl, floor.noise_per_dl);
  // The default camera's far corners are mostly unreliable on this floor: there the two
  // references differ, and the extrapolated one reads shorter (the smoothed readings' floor).
  int differ = 0, shorter = 0;
  for (int v = 0; v < geometry.height; ++v) {
    for (int u = 0; u < geometry.width; ++u) {
      const float a = floor.expected_range_m(v, u), b = floor.extrapolated_range_m(v, u);
      differ += a != b;
      shorter += b < a;
    }
  }
  EXPECT_GT(differ, 20);
  EXPECT_GT(shorter, differ / 2);
}

// The obstacle pixels of both cameras over 20 cycles of `scene` under the slope preset with
// one override, the floor models calibrated on its free floor.
int64_t SlopeObstaclePixels(const std::shared_ptr<const hw::Scene>& scene,
                            const std::string& override) {
  const RobotConfig config = LoadCommandConfig("", "slope", {override});
  SimulatedRobot robot = MakeSimulatedRobot(config, scene);
  std::string note;
  const auto models = PrepareFloorModels(config, *scene, &note);
  EXPECT_TRUE(models.has_value()) << note;
  Engine engine(config, robot.sensors(), RunSettings{2, false}, &*models);
  ObstaclePixels sink;
  engine.AddSink(&sink);
  engine.Run(20);
  return sink.count;
}

// A floor brighter than the one calibrated makes the far corners' readings reliable, and
// compared with the mean of their raw calibration readings they looked like obstacles.
TEST(CalibratedFloorTest, OnABrighterCoveringTheFarCornersStayFloorWithTheExtrapolatedReference) {
  const auto scene =
      LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/floor_covering.yaml");
  const auto obstacles = [&](const char* extrapolate) {
    return SlopeObstaclePixels(scene, std::string("floor.extrapolate_reference=") + extrapolate);
  };
  const int64_t mean_reading = obstacles("false");
  const int64_t extrapolated = obstacles("true");
  EXPECT_GT(mean_reading, 40) << "20 cycles x 2 cameras";
  EXPECT_LT(extrapolated, mean_reading / 4);
}

// A mat a third as bright as the floor it lies on reads short by the amplitude term, which the
// floor model of the bare floor does not hold: an obstacle, unless the reading is corrected.
TEST(AmplitudeCorrectionTest, ADarkMatOnTheCalibratedFloorIsFloorWithTheCorrection) {
  const std::string path = TempPath("dark_mat.yaml");
  std::ofstream(path) << "name: dark_mat\nfloor: {reflectivity: 0.5}\nboxes:\n"
                         "  - {name: mat, x_m: 0.55, y_m: 0.15, size_x_m: 0.30, size_y_m: 0.25, "
                         "height_m: 0.003, reflectivity: 0.15}\n";
  const auto scene = LoadScene(path);
  std::filesystem::remove(path);
  const auto obstacles = [&](const char* below) {
    return SlopeObstaclePixels(scene, std::string("floor.amplitude_correction_below=") + below);
  };
  const int64_t as_read = obstacles("0");
  const int64_t corrected = obstacles("0.6");
  EXPECT_GT(as_read, 400) << "20 cycles x 2 cameras";
  EXPECT_LT(corrected, as_read / 10);
}

TEST(FloorCalibrationEngineTest, TheMethodSwitchesBetweenCyclesAndNeedsAModel) {
  // A camera with a strong fixed pattern, unsmoothed: the simple test sees obstacles on the free
  // floor.
  RobotConfig config =
      LoadRobotConfig("", {"simulation.fixed_pattern_sd_m=0.05", "smoothing.kind=off"});
  config.processing.floor_method.assign(config.processing.floor_method.size(),
                                        nodes::FloorMethod::kSimple);
  SimulatedRobot robot = MakeSimulatedRobot(config, FlatFloor());
  Engine engine(config, robot.sensors(), RunSettings{2, false});
  ObstaclePixels pixels;
  engine.AddSink(&pixels);
  engine.Run(5);
  const int64_t simple = pixels.count;
  EXPECT_GT(simple, 5 * 100);

  ProcessingOptions calibrated = engine.processing_options();
  calibrated.floor_method.assign(calibrated.floor_method.size(), nodes::FloorMethod::kCalibrated);
  EXPECT_THAT(engine.SetProcessingOptions(calibrated),
              HasSubstr("camera left: floor method 'calibrated' needs a floor model"));

  const FloorModels models = Calibrate(config);
  FloorModels wrong = models;
  wrong[0].key.mount.pitch_rad += 0.1;
  EXPECT_THAT(engine.SetFloorModel(0, wrong[0]), HasSubstr("mount pitch"));
  EXPECT_FALSE(engine.has_floor_model(0));
  for (int i = 0; i < kDefaultCameraCount; ++i) EXPECT_EQ(engine.SetFloorModel(i, models[i]), "");
  EXPECT_EQ(engine.SetProcessingOptions(calibrated), "");
  pixels.count = 0;
  engine.Run(5);
  EXPECT_LT(pixels.count, simple / 20) << "calibration removed the fixed pattern";
}

TEST(FloorCalibrationEngineTest, ACalibratedConfigWithoutAModelIsRefused) {
  const RobotConfig config = LoadRobotConfig("");  // preset A: calibrated
  SimulatedRobot robot = MakeSimulatedRobot(config, FlatFloor());
  EXPECT_THAT(ErrorOf([&] {
                Engine engine(config, robot.sensors(), RunSettings{1, false});
              }),
              HasSubstr("needs a floor model"));
}

}  // namespace
}  // namespace tofguard::robot
