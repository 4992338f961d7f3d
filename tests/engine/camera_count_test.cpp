// 1 to 4 cameras from the config: the trigger chain, the graph, the merge, the floor
// calibration and the recording follow the configured list. The robot here has a 360 deg laser
// so that a rear camera's obstacles have beams to land on.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/yaml_reader.h"
#include "engine/engine.h"
#include "hw/scene.h"
#include "robot/config_file.h"
#include "robot/floor_model_file.h"
#include "robot/recording_reader.h"
#include "robot/recording_writer.h"
#include "robot/scoring.h"
#include "robot/simulated_robot.h"

namespace tofguard::engine {
using namespace tofguard::robot;
namespace {

// A box ahead of the robot (where the front cameras overlap) and one behind it, both below the
// laser plane.
const char* const kScene = R"(name: front_and_rear
floor: {reflectivity: 0.5}
boxes:
  - {name: front, x_m: 0.575, y_m: 0.0, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15,
     reflectivity: 0.9}
  - {name: rear, x_m: -0.65, y_m: 0.0, size_x_m: 0.15, size_y_m: 0.15, height_m: 0.15,
     reflectivity: 0.9}
)";

// The default robot with `n` cameras: the left front camera, then the right one, then one
// looking backwards from the rear (as the front ones look forwards), then one to the left.
// Chained, three O3-class cameras take 124 ms (TriggerChain::MaxInterferenceFreeRate), so
// the robot cycles at 5 Hz. Written and read back through the config file, as a user's would be.
RobotConfig WithCameras(int n) {
  RobotConfig c =
      LoadRobotConfig("", {"floor.method=simple", "rate_hz=5", "simulation.latency_offset_m=0",
                           "simulation.fixed_pattern_sd_m=0", "simulation.wiggling_amplitude_m=0",
                           "simulation.amplitude_bias_m=0"});
  const CameraConfig front = c.cameras[0];
  CameraConfig rear = front;
  rear.name = "rear";
  rear.mount = {-0.20, 0.0, 0.40, M_PI, front.mount.pitch_rad, 0.0};
  rear.seed = 37;
  CameraConfig side = front;
  side.name = "side";
  side.mount = {0.0, 0.18, 0.40, M_PI / 2, front.mount.pitch_rad, 0.0};
  side.seed = 41;
  std::vector<CameraConfig> all = {c.cameras[0], c.cameras[1], rear, side};
  c.cameras.assign(all.begin(), all.begin() + n);
  c.processing.floor_method.assign(n, nodes::FloorMethod::kSimple);
  c.laser.first_angle_rad = -M_PI;
  c.laser.beams = 720;
  return ParseRobotConfig(RobotConfigYaml(c), "<" + std::to_string(n) + " cameras>");
}

std::shared_ptr<const hw::Scene> Scene() {
  return std::make_shared<const hw::Scene>(hw::ParseScene(kScene, "<front and rear>"));
}

// Per beam over the run: cycles in which the scan was within the hit tolerance of the truth,
// and in which a camera won the beam, by camera.
class BeamCounts : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override {
    const size_t beams = slot.scan.range_m.size();
    if (hits.empty()) {
      hits.assign(beams, 0);
      truth = slot.truth.hazard_range_m;
      won.assign(slot.camera_count(), std::vector<int>(beams, 0));
    }
    ++scans;
    for (size_t i = 0; i < beams; ++i) {
      const float t = slot.truth.hazard_range_m[i];
      if (std::isfinite(t) && std::abs(slot.scan.range_m[i] - t) <= HitTolerance(t)) ++hits[i];
      const int camera = CameraOf(slot.scan.source[i]);
      if (camera >= 0) ++won[camera][i];
    }
  }
  int scans = 0;
  std::vector<int> hits;
  std::vector<float> truth;
  std::vector<std::vector<int>> won;
};

struct Box {
  int beams = 0;     // beams whose truth is this box
  int detected = 0;  // of them, hit in 90 % of the scans
  int camera = -1;   // the camera that won most of its beams
};

// The beams within `half_width_deg` of bearing `bearing_deg` whose hazard is nearer than 1 m.
Box BoxAt(const BeamCounts& s, const LaserConfig& laser, double bearing_deg) {
  Box box;
  std::vector<int> won(s.won.size(), 0);
  for (size_t i = 0; i < s.truth.size(); ++i) {
    double d = laser.BeamAngle(static_cast<int>(i)) * 180.0 / M_PI - bearing_deg;
    d = std::remainder(d, 360.0);
    if (std::abs(d) > 25.0 || !(s.truth[i] < 1.0f)) continue;
    ++box.beams;
    if (s.hits[i] >= s.scans * 9 / 10) ++box.detected;
    for (size_t c = 0; c < won.size(); ++c) won[c] += s.won[c][i];
  }
  int best = 0;
  for (size_t c = 0; c < won.size(); ++c) {
    if (won[c] > best) {
      best = won[c];
      box.camera = static_cast<int>(c);
    }
  }
  return box;
}

// Scans x beams within 30 deg of straight back that a camera won.
int CameraBeamsBehind(const BeamCounts& s, const LaserConfig& laser) {
  int n = 0;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    if (std::abs(laser.BeamAngle(static_cast<int>(i)) * 180.0 / M_PI) < 150.0) continue;
    for (const std::vector<int>& camera : s.won) n += camera[i];
  }
  return n;
}

BeamCounts RunRobot(const RobotConfig& config, int cycles) {
  SimulatedRobot robot = MakeSimulatedRobot(config, Scene());
  Engine engine(config, robot.sensors(), RunSettings{2, false});
  BeamCounts counts;
  engine.AddSink(&counts);
  engine.Run(cycles);
  EXPECT_EQ(engine.StepNames().size(), 6 * config.cameras.size() + 2);
  const RunStats stats = engine.Stats();
  EXPECT_EQ(stats.cycles, static_cast<uint64_t>(cycles));
  EXPECT_EQ(stats.degraded_scans, 0u) << "every source in, no interference";
  EXPECT_EQ(stats.floor_fallbacks.size(), config.cameras.size());
  return counts;
}

TEST(CameraCountTest, OneCameraFindsTheFrontBoxAndNothingBehind) {
  const RobotConfig config = WithCameras(1);
  const BeamCounts s = RunRobot(config, 20);
  const Box front = BoxAt(s, config.laser, 0.0);
  EXPECT_GT(front.beams, 20);
  EXPECT_GE(front.detected, front.beams * 8 / 10);
  EXPECT_EQ(front.camera, 0);
  EXPECT_EQ(CameraBeamsBehind(s, config.laser), 0) << "nothing looks backwards";
}

TEST(CameraCountTest, TheThesisPairFindsTheFrontBoxOnly) {
  const RobotConfig config = WithCameras(2);
  const BeamCounts s = RunRobot(config, 20);
  const Box front = BoxAt(s, config.laser, 0.0);
  EXPECT_GE(front.detected, front.beams * 8 / 10);
  EXPECT_EQ(CameraBeamsBehind(s, config.laser), 0);
}

TEST(CameraCountTest, ARearCameraPutsTheBoxBehindOnTheRearBeams) {
  const RobotConfig config = WithCameras(3);
  const BeamCounts s = RunRobot(config, 20);
  const Box front = BoxAt(s, config.laser, 0.0);
  EXPECT_GE(front.detected, front.beams * 8 / 10);
  EXPECT_LT(front.camera, 2);
  // The rear box's face at x = -0.575 m: from the laser at x = 0.18 m, 0.755 m straight back.
  const Box rear = BoxAt(s, config.laser, 180.0);
  EXPECT_GT(rear.beams, 10);
  EXPECT_GE(rear.detected, rear.beams * 8 / 10);
  EXPECT_EQ(rear.camera, 2);
  EXPECT_GT(CameraBeamsBehind(s, config.laser), 0);
  for (size_t i = 0; i < s.truth.size(); ++i) {
    const double bearing = config.laser.BeamAngle(static_cast<int>(i)) * 180.0 / M_PI;
    if (std::abs(bearing) < 150.0) {
      EXPECT_EQ(s.won[2][i], 0) << "rear camera on beam " << bearing;
    }
  }
}

// The table in docs/robot.md, "More cameras": 450 us, chained.
TEST(CameraCountTest, EachCameraInTheChainLowersTheInterferenceFreeRate) {
  const RobotConfig config = WithCameras(4);
  const double expected_hz[] = {38.8, 13.3, 8.0, 5.8};
  for (int n = 1; n <= 4; ++n) {
    const std::vector<double> integration(n, config.cameras[0].integration_s);
    const hw::TriggerChain chain(config.trigger, 10.0, integration);
    EXPECT_NEAR(chain.MaxInterferenceFreeRate(), expected_hz[n - 1], 0.05) << n;
    EXPECT_NEAR(chain.Timing(0).complete_ns() * 1e-6, 49.3 * n, 0.1) << n;
  }
}

TEST(CameraCountTest, ThreeChainedCamerasDoNotFitTenHertz) {
  RobotConfig config = WithCameras(3);
  config.rate_hz = 10.0;
  const hw::TriggerChain chain(config.trigger, config.rate_hz, IntegrationTimes(config));
  EXPECT_LT(chain.MaxInterferenceFreeRate(), 10.0);
  EXPECT_GT(chain.MaxInterferenceFreeRate(), 5.0);
  const hw::CycleTiming t = chain.Timing(3);
  EXPECT_EQ(t.cameras, 3);
  EXPECT_GE(t.camera[1].trigger_ns, t.camera[0].ready_ns) << "each triggers the next";
  EXPECT_GE(t.camera[2].trigger_ns, t.camera[1].ready_ns);
  EXPECT_TRUE(t.camera[0].overlap || t.camera[2].overlap) << "the last runs into the next cycle";
}

TEST(CameraCountTest, FloorCalibrationAndRecordingFollowTheCameraList) {
  const RobotConfig config = WithCameras(3);
  std::shared_ptr<const hw::Scene> scene = Scene();
  FloorCalibrationReport report;
  const FloorModels models =
      CalibrateOnFloor(config, std::make_shared<const hw::Scene>(FreeFloorOf(*scene)), 3, &report);
  ASSERT_EQ(models.size(), 3u);
  ASSERT_EQ(report.cameras.size(), 3u);
  EXPECT_EQ(report.cameras[2].name, "rear");
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("tofguard_cameras_" + std::to_string(getpid())))
          .string();
  std::filesystem::remove_all(dir);
  {
    SimulatedRobot robot = MakeSimulatedRobot(config, scene);
    Engine engine(config, robot.sensors(), RunSettings{2, false}, &models);
    RecordingOptions options;
    options.truth = true;
    RecordingWriter recorder(dir, config, &models, options);
    engine.AddSink(&recorder);
    engine.Run(5);
    recorder.Close();
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/cameras/rear/frames.csv"));
  const std::unique_ptr<Replay> replay = OpenReplay(dir);
  ASSERT_EQ(replay->config.cameras.size(), 3u);
  ASSERT_TRUE(replay->floor_models);
  EXPECT_EQ(replay->floor_models->size(), 3u);
  Engine engine(replay->config, replay->sensors(), RunSettings{2, false},
                replay->floor_models ? &*replay->floor_models : nullptr);
  BeamCounts s;
  engine.AddSink(&s);
  engine.Run(replay->cycles());
  EXPECT_EQ(s.scans, 5);
  const Box rear = BoxAt(s, replay->config.laser, 180.0);
  EXPECT_GE(rear.detected, rear.beams * 8 / 10);
  EXPECT_EQ(rear.camera, 2);
  std::filesystem::remove_all(dir);
}

// A config built in code is checked like a file before a recording's folders are made.
TEST(CameraCountTest, ARecordingRefusesTwoCamerasOfOneName) {
  RobotConfig config = WithCameras(3);
  config.cameras[2].name = config.cameras[0].name;
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("tofguard_same_name_" + std::to_string(getpid())))
          .string();
  try {
    RecordingWriter writer(dir, config, nullptr, RecordingOptions{});
    ADD_FAILURE() << "recorded two cameras of one name";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("must have a different name for each camera"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/cameras"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tofguard::engine
