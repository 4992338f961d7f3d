// The whole engine on the simulated robot: what a planner would see.
#include <cmath>
#include <ostream>

#include <gtest/gtest.h>

#include "engine/engine.h"
#include "hw/scene.h"
#include "nodes/speed_governor.h"
#include "robot/config_file.h"
#include "robot/scoring.h"
#include "robot/simulated_robot.h"

namespace tofguard::engine {
using namespace tofguard::robot;
namespace {

std::string Scene(const std::string& name) {
  return std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + name + ".yaml";
}

// Keeps per-beam counts over many cycles.
class BeamStats : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override {
    if (hits.empty()) {
      hits.assign(slot.scan.range_m.size(), 0);
      tof.assign(slot.scan.range_m.size(), 0);
      truth = slot.truth.hazard_range_m;
    }
    ++scans;
    for (size_t i = 0; i < slot.scan.range_m.size(); ++i) {
      if (std::isfinite(slot.scan.tof_range_m[i])) ++tof[i];
      const float t = slot.truth.hazard_range_m[i];
      if (std::isfinite(t) && std::abs(slot.scan.range_m[i] - t) <= HitTolerance(t)) ++hits[i];
    }
    ScoreScan(slot.scan, slot.truth, &score);
  }
  int scans = 0;
  std::vector<int> hits;
  std::vector<int> tof;  // cycles in which the cameras reported an obstacle on the beam
  std::vector<float> truth;
  DetectionScore score;
};

// The engine on the simulated robot in `scene`, with the floor models the config needs
// (calibrated on the scene's free floor, as `tofguard run` does).
struct SimulatedRun {
  SimulatedRun(const RobotConfig& c, std::shared_ptr<const hw::Scene> scene, int threads = 2)
      : config(c), robot(MakeSimulatedRobot(config, scene)) {
    std::string note;
    models = PrepareFloorModels(config, *scene, &note);
    engine = std::make_unique<Engine>(config, robot.sensors(), RunSettings{threads, false},
                                      models ? &*models : nullptr);
  }
  RobotConfig config;
  SimulatedRobot robot;
  std::optional<FloorModels> models;
  std::unique_ptr<Engine> engine;
};

// One floor method as the tests run it: the settings on top of the default robot and what it
// must achieve in the simulator with its thesis-faithful errors (docs/simulator.md).
struct Method {
  const char* name;
  std::vector<std::string> settings;
  double flat_false_per_scan;  // false obstacle beams per scan allowed on the empty floor
  double box_detected;         // share of the box's beams found in 90 % of the cycles
  double stairs_hit;           // share of the drop edge's beams within 5 cm of the edge
};

// Test names and failure messages show the method's name, not its bytes.
void PrintTo(const Method& method, std::ostream* os) { *os << method.name; }

// The camera's systematic range errors (docs/simulator.md) switched off: what the simple
// distance test assumes, since it compares with the mount geometry.
const std::vector<std::string> kNoSystematicErrors = {
    "simulation.latency_offset_m=0", "simulation.fixed_pattern_sd_m=0",
    "simulation.wiggling_amplitude_m=0", "simulation.amplitude_bias_m=0"};

std::vector<std::string> Join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Each method in the thesis preset made for it. Measured on this simulator (50-100 cycles):
// simple 0.2 false beams per scan, calibrated (set A) 1.1, RANSAC (set C) 27: at 1500 us the
// light scattered from the bright near floor makes the far floor read short, and an absolute
// 1 cm band calls that an obstacle, where the relative 7 % window does not. The budgets are
// about twice the measured rates.
const Method kMethods[] = {
    {"simple", Join({"floor.method=simple"}, kNoSystematicErrors), 0.5, 0.9, 0.95},
    {"calibrated", {"preset=A"}, 3.0, 0.9, 0.95},
    {"ransac", {"preset=C"}, 50.0, 0.8, 0.85},
    // Beyond the thesis: a 5 % window widened to the floor noise after the frame's offset, the
    // incline test and the 2-cycle confirmation that lets a beam backed by a blob of obstacle
    // pixels pass at once (config/presets/slope.yaml); measured 0 false beams on the empty
    // floor over 1000 cycles (docs/evaluation.md).
    {"slope", {"preset=slope"}, 0.15, 0.9, 0.95},
};

BeamStats RunScene(const std::string& scene, int cycles, const std::vector<std::string>& settings) {
  SimulatedRun run(LoadRobotConfig("", settings), LoadScene(Scene(scene)));
  Engine& engine = *run.engine;
  BeamStats stats;
  engine.AddSink(&stats);
  engine.Run(cycles);
  return stats;
}

class EveryFloorMethod : public testing::TestWithParam<Method> {};
INSTANTIATE_TEST_SUITE_P(EndToEndTest, EveryFloorMethod, testing::ValuesIn(kMethods),
                         [](const testing::TestParamInfo<Method>& info) {
                           return std::string(info.param.name);
                         });

TEST_P(EveryFloorMethod, FindsTheBoxInFrontOfTheLeftCameraAtTheRightBeamsAndRange) {
  const BeamStats s = RunScene("box_left", 50, GetParam().settings);
  // The box's front face spans y 0.085..0.235 m at x = 0.50 m; from the laser at (0.18, 0) that
  // is beams at +15..+36 deg, 0.33..0.40 m away, and a few beams just right of it enter through
  // its side face, up to 0.5 m away. The laser itself passes above it.
  const LaserConfig laser = LoadRobotConfig("").laser;
  int box_beams = 0;
  int detected = 0;
  for (size_t i = 0; i < s.truth.size(); ++i) {
    const double angle_deg = laser.BeamAngle(static_cast<int>(i)) * 180.0 / M_PI;
    if (!(s.truth[i] < 0.6f)) continue;
    EXPECT_GT(angle_deg, 10.0) << "beam " << i;
    EXPECT_LT(angle_deg, 40.0) << "beam " << i;
    EXPECT_GT(s.truth[i], 0.32) << "beam " << i;
    EXPECT_LT(s.truth[i], 0.50) << "beam " << i;
    ++box_beams;
    if (s.hits[i] >= s.scans * 9 / 10) ++detected;
  }
  EXPECT_GT(box_beams, 30);
  EXPECT_GE(detected, box_beams * GetParam().box_detected) << "box beams found in 90 % of cycles";
}

TEST_P(EveryFloorMethod, SeesAtMostItsBudgetOfFalseObstaclesOnTheFlatFloor) {
  const int scans = 100;
  const BeamStats s = RunScene("flat_floor", scans, GetParam().settings);
  int false_beams = 0;
  for (int n : s.tof) false_beams += n;
  EXPECT_LE(false_beams, GetParam().flat_false_per_scan * scans);
  EXPECT_LE(s.score.false_obstacle, GetParam().flat_false_per_scan * scans);
}

TEST_P(EveryFloorMethod, ReportsStairsDownNearTheEdgeNotAtTheFarFloor) {
  // The first step down is 20 cm ahead of the robot's front (x = 0.45 m); a hit is a scan range
  // within 5 cm of that edge on the beam (DetectionScore), not at the far floor seen past it.
  const BeamStats s = RunScene("stairs", 30, GetParam().settings);
  EXPECT_GT(s.score.hazard_beams, 0u);
  EXPECT_GT(static_cast<double>(s.score.hit) / s.score.hazard_beams, GetParam().stairs_hit);
  EXPECT_LT(s.score.mean_error_m(), 0.03);
}

// The thesis's reason for calibrating (4.5.5.2, Tables 4.5-4.7): the real camera reads the floor
// 6-13 % short, and the simple test's 7 % window then sees obstacles all over an empty floor;
// the calibrated test in the same conditions does not.
TEST(EndToEndTest, SystematicErrorsDefeatTheSimpleTestAndCalibrationRemovesThem) {
  const BeamStats simple = RunScene("flat_floor", 20, {"floor.method=simple"});
  const BeamStats calibrated = RunScene("flat_floor", 20, {"floor.method=calibrated"});
  EXPECT_GT(simple.score.false_obstacle, 20u * 50u);
  EXPECT_LT(calibrated.score.false_obstacle * 20, simple.score.false_obstacle);
}

}  // namespace
}  // namespace tofguard::engine

namespace tofguard::engine {
namespace {

// Records every merged range of a run.
class ScanRecorder : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override {
    ranges.insert(ranges.end(), slot.scan.range_m.begin(), slot.scan.range_m.end());
  }
  std::vector<float> ranges;
};

std::vector<float> RecordRun(int threads, int max_in_flight,
                             const std::vector<std::string>& settings = {}) {
  RobotConfig config = LoadRobotConfig("", settings);
  config.engine.max_in_flight = max_in_flight;
  SimulatedRun run(config, LoadScene(""), threads);
  Engine& engine = *run.engine;
  ScanRecorder recorder;
  engine.AddSink(&recorder);
  engine.Run(20);
  return recorder.ranges;
}

// The thesis's fatal RANSAC case: a flat surface that is not the floor fills the view (a low
// table top 5 cm ahead of the robot). Its plane is refused for its height, the frame falls back
// to the simple distance test (counted), and the table is an obstacle, not free floor.
TEST(EndToEndTest, RansacRefusesATableTopFillingTheViewAndFallsBack) {
  const auto scene = std::make_shared<const hw::Scene>(hw::ParseScene(
      "name: table_top\n"
      "boxes:\n"
      "  - {x_m: 0.9, y_m: 0.0, size_x_m: 1.3, size_y_m: 1.6, height_m: 0.15, reflectivity: 0.5}\n",
      "table_top.yaml"));
  SimulatedRun run(LoadRobotConfig("", {"preset=C"}), scene);
  BeamStats stats;
  run.engine->AddSink(&stats);
  run.engine->Run(10);
  const RunStats s = run.engine->Stats();
  EXPECT_EQ(s.floor_fallbacks[0], 10u);
  EXPECT_EQ(s.floor_fallbacks[1], 10u);
  // Straight ahead, where both cameras look at the table, every scan reports an obstacle.
  const LaserConfig laser = LoadRobotConfig("").laser;
  int ahead = 0;
  for (size_t i = 0; i < stats.tof.size(); ++i) {
    if (std::abs(laser.BeamAngle(static_cast<int>(i))) > 15.0 * M_PI / 180.0) continue;
    ++ahead;
    EXPECT_EQ(stats.tof[i], 10) << "beam " << i;
  }
  EXPECT_GT(ahead, 50);
}

TEST(EndToEndTest, EveryScanCarriesTheSpeedLimitForItsOwnReactionTime) {
  SimulatedRun run(LoadRobotConfig(""), LoadScene(""));
  Engine& engine = *run.engine;
  struct Check : ScanSink {
    void Consume(const CycleSlot& slot) override {
      // The chained cameras alone need 98 ms at 450 us (docs/robot.md), plus the 100 ms period.
      EXPECT_GT(slot.scan.reaction_time_s, 0.198);
      // The worst recent reaction (latency p99 over engine.reaction_window_cycles), so never
      // less than this scan's own.
      EXPECT_GE(slot.scan.reaction_time_s, 0.1 + slot.latency_s - 1e-9);
      EXPECT_NEAR(slot.scan.max_speed_mps,
                  nodes::MaxSafeSpeed(slot.scan.reaction_time_s, 0.25, 0.5), 1e-12);
      ++scans;
    }
    int scans = 0;
  } check;
  engine.AddSink(&check);
  engine.Run(10);
  EXPECT_EQ(check.scans, 10);
  const RunStats stats = engine.Stats();
  EXPECT_GE(stats.reaction_time_s, 0.1 + stats.latency.p99_s - 1e-9);
  EXPECT_NEAR(stats.reaction_speed_mps, nodes::MaxSafeSpeed(stats.reaction_time_s, 0.25, 0.5),
              1e-9);
  // At least 0.198 s of reaction time: no faster than thesis Table 5.2's 410 mm/s at 0.2 s.
  EXPECT_LT(stats.reaction_speed_mps, 0.415);
  // Every source in: the run commanded at worst its worst reaction's speed, and more than 0.
  EXPECT_GE(stats.max_speed_mps, stats.reaction_speed_mps - 1e-9);
  EXPECT_GT(stats.max_speed_mps, 0.0);
}

// The simulator's own fault: free-running cameras expose at once and light each other's frames
// (interference, kFrameExposureOverlap). Refused, so both cameras are out: blocked, stop.
TEST(EndToEndTest, InterferingFreeRunningCamerasAreRefusedAndStopTheRobot) {
  SimulatedRun run(LoadRobotConfig("", {"trigger.mode=free_running"}), LoadScene(""));
  struct Check : ScanSink {
    void Consume(const CycleSlot& slot) override {
      EXPECT_TRUE(slot.scan.degraded_any);
      EXPECT_EQ(slot.scan.sources_out, 2);
      EXPECT_EQ(slot.scan.max_speed_mps, 0.0);
      for (float r : slot.scan.range_m) EXPECT_FALSE(std::isnan(r));
    }
  } check;
  run.engine->AddSink(&check);
  run.engine->Run(5);
  const RunStats stats = run.engine->Stats();
  EXPECT_EQ(stats.input_faults[static_cast<int>(nodes::InputFault::kOverlap)], 10u);
  EXPECT_EQ(stats.stop_scans, 5u);
  EXPECT_EQ(stats.overlapped_frames, 10u);
}

TEST(EndToEndTest, InterferedFramesAreUsedWhenOverlapIsAllowed) {
  SimulatedRun run(
      LoadRobotConfig("", {"trigger.mode=free_running", "engine.reject_overlap=false"}),
      LoadScene(""));
  run.engine->Run(5);
  const RunStats stats = run.engine->Stats();
  EXPECT_EQ(stats.input_faults[static_cast<int>(nodes::InputFault::kOverlap)], 0u);
  EXPECT_EQ(stats.stop_scans, 0u);
  EXPECT_EQ(stats.overlapped_frames, 10u);
}

TEST(EndToEndTest, RunsAreDeterministicWhateverTheThreadsAndPipelining) {
  const std::vector<float> reference = RecordRun(1, 1);
  ASSERT_EQ(reference.size(), 20u * 361u);
  EXPECT_EQ(RecordRun(2, 3), reference);
  EXPECT_EQ(RecordRun(2, 8), reference);
}

// The temporal filter keeps state from cycle to cycle while cycles run concurrently: it is fed
// in cycle order, so its scans too are the same on any number of threads.
TEST(EndToEndTest, TheTemporalFilterIsDeterministicWhateverTheThreadsAndPipelining) {
  // A window narrow enough for lone false obstacles that the filter holds back (with the
  // preset's own window the default scene has none in 20 cycles).
  const std::vector<std::string> slope = {"preset=slope", "floor.threshold=0.02",
                                          "floor.noise_sigmas=0"};
  const std::vector<float> reference = RecordRun(1, 1, slope);
  ASSERT_EQ(reference.size(), 20u * 361u);
  EXPECT_EQ(RecordRun(2, 3, slope), reference);
  EXPECT_EQ(RecordRun(2, 8, slope), reference);
  // And it does filter: the memoryless scans differ.
  std::vector<std::string> memoryless = slope;
  memoryless.push_back("temporal.confirm_cycles=1");
  EXPECT_NE(RecordRun(2, 3, memoryless), reference);
}

// Odometry scripted per cycle, as the engine reads it with the laser.
class ScriptedOdometry : public hw::OdometrySource {
 public:
  bool Read(uint64_t cycle, int64_t stamp_ns, OdometryPose* pose) override {
    *pose = OdometryPose{cycle < 6, stamp_ns, cycle >= 5 ? 0.30 : 0.0, 0.0, 0.0};
    return pose->valid;
  }
};

class MemoryReports : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override {
    reports.push_back(slot.memory);
    int n = 0;
    for (uint8_t r : slot.scan.remembered) n += r;
    remembered.push_back(n);
  }
  std::vector<nodes::MemoryReport> reports;
  std::vector<int> remembered;
};

// The obstacle memory in the engine, fed by an odometry source: the cube 25 cm ahead, seen for
// five cycles, is kept once the odometry says the robot moved 0.30 m (under the view's near
// edge, where the cameras cannot see it), and the map is cleared when the odometry stops.
TEST(EndToEndTest, TheObstacleMemoryKeepsWhatOdometryMovedOutOfView) {
  RobotConfig config = LoadRobotConfig("");
  config.processing.memory.enabled = true;
  SimulatedRobot robot = MakeSimulatedRobot(config, LoadScene(Scene("box_left")));
  std::string note;
  const std::optional<FloorModels> models = PrepareFloorModels(config, *robot.scene, &note);
  ScriptedOdometry odometry;
  Sensors sensors = robot.sensors();
  sensors.odometry = &odometry;
  Engine engine(config, sensors, RunSettings{2, false}, models ? &*models : nullptr);
  MemoryReports sink;
  engine.AddSink(&sink);
  engine.Run(7);
  ASSERT_EQ(sink.reports.size(), 7u);
  // Standing, the cameras' own readings stand (a beam or two at the image border aside).
  EXPECT_LE(sink.remembered[4], 2);
  EXPECT_GT(sink.reports[4].points, 0);
  EXPECT_GT(sink.remembered[5], sink.remembered[4] + 5) << "moved under the near edge: remembered";
  EXPECT_EQ(sink.reports[5].merged_beams, sink.remembered[5]);
  EXPECT_TRUE(sink.reports[6].cleared) << "no odometry: the map cannot be moved";
  EXPECT_EQ(sink.remembered[6], 0);
}

}  // namespace
}  // namespace tofguard::engine
