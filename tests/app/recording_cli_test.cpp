// `tofguard run --record` / `--replay` as a user meets them: the summary, the exit status, a
// clean stop on SIGINT, a full disk.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/robot_model.h"
#include "engine/config.h"
#include "hw/trigger_chain.h"
#include "robot/recording_reader.h"
#include "tests/shell_result.h"
#include "tests/temp_paths.h"

namespace {

namespace fs = std::filesystem;
namespace engine = tofguard::engine;
namespace hw = tofguard::hw;
namespace robot = tofguard::robot;
using ::testing::HasSubstr;
using tofguard::CameraConfig;
using tofguard::PixelGeometry;
using tofguard::test::Result;
using tofguard::test::Tofguard;
using tofguard::test::TofguardDrawing;

std::string TempPath(const std::string& name) {
  return tofguard::test::TempPath("tofguard_recording_cli_test_", name);
}
using tofguard::test::ReadFile;

nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadFile(path)); }

// Format 2 stores the floats the live run processed: a replay is the run again, bit for bit
// (the scan CSV prints every range exactly), on any thread count.
TEST(RecordingCliTest, AReplayGivesTheRecordedRunsScansBitForBit) {
  for (const char* preset : {"A", "C", "slope"}) {
    const std::string dir = TempPath(std::string("exact_") + preset);
    const std::string live = TempPath(std::string("exact_live_") + preset + ".csv");
    const Result r = Tofguard(std::string("run --preset ") + preset +
                              " --cycles 100 --no-status --record " + dir + " --scan-csv " + live);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* threads : {"1", "2"}) {
      const std::string replayed = TempPath(std::string("exact_replay_") + preset + threads);
      const Result p = Tofguard("run --replay " + dir + " --threads " + threads +
                                " --no-status --scan-csv " + replayed);
      ASSERT_EQ(p.status, 0) << p.output;
      const std::string a = ReadFile(live);
      const std::string b = ReadFile(replayed);
      EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 101) << preset;
      EXPECT_TRUE(a == b) << preset << " with " << threads << " threads: the replay differs";
    }
  }
}

TEST(RecordingCliTest, ARecordedRunReplaysItsCyclesAndScoresDetectionAgainstItsTruth) {
  const std::string dir = TempPath("rec");
  const std::string live_json = TempPath("live.json");
  const Result live =
      Tofguard("run --cycles 6 --no-status --record " + dir + " --json " + live_json);
  ASSERT_EQ(live.status, 0) << live.output;
  EXPECT_THAT(live.output, HasSubstr("recording " + dir + ": cycles written 6  dropped"));
  const std::string replay_json = TempPath("replay.json");
  const Result replay = Tofguard("run --replay " + dir + " --no-status --json " + replay_json);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("tofguard run: replay of " + dir));
  EXPECT_THAT(replay.output, HasSubstr("replay " + dir + ": 6 whole cycles, ground truth"));
  const nlohmann::json a = Json(live_json);
  const nlohmann::json b = Json(replay_json);
  EXPECT_EQ(b["cycles"], 6) << "--cycles defaults to the recording's length";
  EXPECT_EQ(b["acquire_failures"], 0);
  EXPECT_EQ(b["preset"], "safe");
  EXPECT_EQ(b["detection"]["hazard_beams"], a["detection"]["hazard_beams"]);
  EXPECT_NEAR(b["detection"]["hit"].get<double>(), a["detection"]["hit"].get<double>(), 20.0);
  EXPECT_EQ(b["replay"]["skipped_frames"], 0);
  EXPECT_EQ(a["recording"]["cycles_written"], 6);
  EXPECT_EQ(a["recording"]["error"], "");

  const Result fewer = Tofguard("run --replay " + dir + " --cycles 2 --no-status");
  EXPECT_EQ(fewer.status, 0) << fewer.output;
  EXPECT_THAT(fewer.output, HasSubstr("cycles 2 "));
  const Result more = Tofguard("run --replay " + dir + " --cycles 7 --no-status");
  EXPECT_EQ(more.status, 2);
  EXPECT_THAT(more.output, HasSubstr("--cycles 7: " + dir + " holds 6 whole cycles"));
  const Result tuned =
      Tofguard("run --replay " + dir + " --set floor.threshold=0.03 --print-config");
  EXPECT_EQ(tuned.status, 0) << tuned.output;
  EXPECT_THAT(tuned.output, HasSubstr("threshold: 0.03"));
}

TEST(RecordingCliTest, ReplayRefusesOptionsThatDoNotApplyAndBrokenRecordings) {
  const std::string dir = TempPath("rec");
  ASSERT_EQ(Tofguard("run --cycles 2 --no-status --record " + dir).status, 0);
  const std::string scene = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml";
  const Result with_scene = Tofguard("run --replay " + dir + " --scene " + scene);
  EXPECT_EQ(with_scene.status, 2);
  EXPECT_THAT(with_scene.output, HasSubstr("--scene does not apply"));
  const Result missing = Tofguard("run --replay " + dir + " --set floor_calibration.file=/nope");
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.output, HasSubstr("--set floor_calibration.file=/nope: no such file"));
  const Result empty = Tofguard("run --replay " + dir + " --set floor_calibration.file=");
  EXPECT_EQ(empty.status, 2);
  EXPECT_THAT(empty.output, HasSubstr("from the recording, or from the file named here"));
  const Result again = Tofguard("run --cycles 2 --no-status --record " + dir);
  EXPECT_EQ(again.status, 2);
  EXPECT_THAT(again.output, HasSubstr("already holds a recording"));

  std::string manifest = ReadFile(dir + "/recording.yaml");
  manifest.replace(manifest.find("format_version: 2"), 17, "format_version: 3");
  std::ofstream(dir + "/recording.yaml") << manifest;
  const Result broken = Tofguard("run --replay " + dir);
  EXPECT_EQ(broken.status, 2);
  EXPECT_THAT(broken.output, HasSubstr(dir + "/recording.yaml:2: format_version: version 3 is "
                                             "not supported"));
}

// A replay takes its processing from --preset or --config as a live run does (the recorded
// sensors stay), and its floor models from --set floor_calibration.file when given.
TEST(RecordingCliTest, AReplayTakesAPresetAConfigAndAFloorModelFile) {
  const std::string dir = TempPath("options");
  ASSERT_EQ(Tofguard("run --cycles 4 --no-status --record " + dir).status, 0);
  const std::string json = TempPath("options.json");
  const Result slope =
      Tofguard("run --replay " + dir + " --preset slope --no-status --json " + json);
  ASSERT_EQ(slope.status, 0) << slope.output;
  EXPECT_THAT(slope.output, HasSubstr("floor test left:slope right:slope"));
  EXPECT_EQ(Json(json)["preset"], "slope");
  const std::string robot = std::string(TOFGUARD_SOURCE_DIR) + "/config/robots/ros2.yaml";
  const Result config = Tofguard("run --replay " + dir + " --config " + robot + " --no-status");
  ASSERT_EQ(config.status, 0) << config.output;
  EXPECT_THAT(config.output, HasSubstr("with the options of " + robot + ", preset C"));
  EXPECT_THAT(config.output, HasSubstr("floor test left:ransac right:ransac"));
  const std::string models = TempPath("models.yaml");
  ASSERT_EQ(Tofguard("calibrate-floor --out " + models).status, 0);
  const Result file =
      Tofguard("run --replay " + dir + " --set floor_calibration.file=" + models + " --no-status");
  ASSERT_EQ(file.status, 0) << file.output;
  EXPECT_THAT(file.output, HasSubstr("(floor model: " + models + ")"));
}

// A floor calibration from recorded frames: of free floor it is written and a replay uses it;
// of the default scene's cube and tape it is refused with the numbers, as from the simulator.
TEST(RecordingCliTest, CalibrateFloorTakesARecordingAndJudgesItsFloor) {
  const std::string flat = TempPath("calibrate_flat");
  const std::string scene = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/flat_floor.yaml";
  ASSERT_EQ(
      Tofguard("run --preset C --scene " + scene + " --cycles 20 --no-status --record " + flat)
          .status,
      0);
  const std::string model = TempPath("calibrate_flat.yaml");
  const Result made = Tofguard("calibrate-floor --replay " + flat + " --first 3 --out " + model);
  ASSERT_EQ(made.status, 0) << made.output;
  EXPECT_THAT(made.output, HasSubstr("recording " + flat + ", seq 3..17"));
  EXPECT_THAT(made.output, HasSubstr("right: floor plane residual RMS"));
  const Result used = Tofguard("run --replay " + flat + " --set floor_calibration.file=" + model +
                               " --set floor.method=calibrated --no-status");
  EXPECT_EQ(used.status, 0) << used.output;
  EXPECT_THAT(used.output, HasSubstr("(floor model: " + model + ")"));
  EXPECT_EQ(Tofguard("calibrate-floor --replay " + flat + " --first 10 --out " + model).status, 2)
      << "10 cycles left, 15 frames asked";
  EXPECT_EQ(Tofguard("calibrate-floor --first 3 --out " + model).status, 2) << "no --replay";

  const std::string objects = TempPath("calibrate_objects");
  ASSERT_EQ(Tofguard("run --preset C --cycles 15 --no-status --record " + objects).status, 0);
  const std::string refused_model = TempPath("calibrate_objects.yaml");
  const Result refused =
      Tofguard("calibrate-floor --replay " + objects + " --out " + refused_model);
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("REFUSED, the floor in view is not free and flat"));
  EXPECT_FALSE(fs::exists(refused_model));
}

// A recording written by hand in the documented format (docs/recording-format.md), not by
// --record: the robot as --print-config prints it, frames.csv rows at the trigger chain's stamps,
// float TIFFs of a flat floor (each cycle a little different, as a real sensor's: identical
// frames are frozen ones) and a laser seeing a wall at about 2 m.
TEST(RecordingCliTest, AHandWrittenRecordingReplaysCalibratesSnapshotsAndEvaluates) {
  const std::string dir = TempPath("by_hand");
  const Result printed = Tofguard("run --print-config --preset C");
  ASSERT_EQ(printed.status, 0);
  const engine::RobotConfig config = robot::ParseRecordedRobot(printed.output, "robot.yaml");
  fs::create_directories(dir);
  std::ofstream(dir + "/robot.yaml") << printed.output;
  std::ofstream(dir + "/recording.yaml") << "format_version: 2\nrobot: robot.yaml\n";
  const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  constexpr int kCycles = 20;
  std::ofstream laser(dir + "/laser.csv");
  laser << "seq,stamp_ns,ranges\n";
  for (size_t c = 0; c < config.cameras.size(); ++c) {
    const CameraConfig& camera = config.cameras[c];
    const std::string folder = dir + "/cameras/" + camera.name;
    fs::create_directories(folder);
    std::ofstream rows(folder + "/frames.csv");
    rows << "seq,stamp_ns,exposure_start_ns,exposure_end_ns,integration_us,flags\n";
    const PixelGeometry geometry = tofguard::ComputePixelGeometry(camera.intrinsics, camera.mount);
    for (int seq = 0; seq < kCycles; ++seq) {
      const hw::CycleTiming timing = chain.Timing(seq);
      const hw::ExposureTiming& t = timing.camera[c];
      rows << seq << "," << t.ready_ns << "," << t.exposure_start_ns << "," << t.exposure_end_ns
           << "," << camera.integration_s * 1e6 << ",0\n";
      cv::Mat_<float> distance = geometry.floor_range_m.clone();
      for (int v = 0; v < distance.rows; ++v) {
        for (int u = 0; u < distance.cols; ++u) distance(v, u) += 1e-4f * ((seq + u + v) % 3);
      }
      char name[32];
      std::snprintf(name, sizeof name, "/%06d_", seq);
      ASSERT_TRUE(cv::imwrite(folder + name + "distance.tiff", distance));
      ASSERT_TRUE(
          cv::imwrite(folder + name + "amplitude.tiff", cv::Mat_<float>(distance.size(), 200.0f)));
      ASSERT_TRUE(
          cv::imwrite(folder + name + "intensity.tiff", cv::Mat_<float>(distance.size(), 400.0f)));
    }
  }
  for (int seq = 0; seq < kCycles; ++seq) {
    laser << seq << "," << chain.Timing(seq).laser_stamp_ns << ",";
    for (int beam = 0; beam < config.laser.beams; ++beam) {
      laser << (beam ? " " : "") << 2.0f + 0.001f * seq;
    }
    laser << "\n";
  }
  laser.close();

  // Replayed: a flat floor, so every beam is the laser's wall.
  const std::string csv = TempPath("by_hand.csv");
  const Result replay = Tofguard("run --replay " + dir + " --no-status --scan-csv " + csv);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("inputs refused none  degraded scans 0"))
      << "the stamps are the chain's";
  EXPECT_THAT(replay.output, HasSubstr("inputs refused none"));
  std::ifstream scans(csv);
  std::string line;
  std::getline(scans, line);
  int rows = 0;
  while (std::getline(scans, line)) {
    const double wall = 2.0f + 0.001f * rows;
    std::stringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    std::getline(cells, cell, ',');
    int beams = 0;
    while (std::getline(cells, cell, ',')) {
      EXPECT_NEAR(std::stod(cell), wall, 1e-6) << "cycle " << rows << " beam " << beams;
      ++beams;
    }
    EXPECT_EQ(beams, config.laser.beams);
    ++rows;
  }
  EXPECT_EQ(rows, kCycles);
  // Calibrated from it: the floor is free and flat.
  const std::string model = TempPath("by_hand_model.yaml");
  const Result calibrated = Tofguard("calibrate-floor --replay " + dir + " --out " + model);
  EXPECT_EQ(calibrated.status, 0) << calibrated.output;
  EXPECT_THAT(calibrated.output, HasSubstr("left: floor plane residual RMS 0."));
  EXPECT_THAT(calibrated.output, HasSubstr(" cm: pass"));
  // Drawn, where the build has the monitor.
  if (Tofguard("--help").output.find(" snapshot ") != std::string::npos) {
    const std::string png = TempPath("by_hand.png");
    const Result snapshot = TofguardDrawing("snapshot --replay " + dir + " --seq 4 --out " + png);
    EXPECT_EQ(snapshot.status, 0) << snapshot.output;
    EXPECT_TRUE(fs::exists(png));
  }
  // Evaluated: no truth.csv, so the ToF obstacle beams alone; a free floor has none.
  const std::string json = TempPath("by_hand.json");
  const Result evaluated = Tofguard("evaluate --replay " + dir + " --json " + json);
  ASSERT_EQ(evaluated.status, 0) << evaluated.output;
  EXPECT_THAT(evaluated.output, HasSubstr("no ground truth: 0.0 ToF obstacle beams per scan"));
  EXPECT_EQ(Json(json)["replays"][0]["scans"], kCycles);
}

// evaluate on recordings: under the recorded options and each preset, scored against truth.csv,
// or, without one, the obstacle beams alone.
TEST(RecordingCliTest, EvaluateScoresRecordingsWithOrWithoutTruth) {
  const std::string dir = TempPath("evaluate");
  ASSERT_EQ(Tofguard("run --cycles 10 --no-status --record " + dir).status, 0);
  const std::string json = TempPath("evaluate.json");
  const Result r = Tofguard("evaluate --replay " + dir + " --presets slope --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 recording(s) x 2 option set(s)"));
  const nlohmann::json j = Json(json);
  ASSERT_EQ(j["replays"].size(), 2u);
  EXPECT_EQ(j["replays"][0]["options"], "recorded");
  EXPECT_EQ(j["replays"][1]["options"], "slope");
  EXPECT_EQ(j["replays"][1]["scans"], 10);
  EXPECT_EQ(j["replays"][1]["hazard_beams"], 3610);
  EXPECT_GT(j["replays"][1]["hit"].get<int>(), 3000);
  fs::remove(dir + "/truth.csv");
  const Result no_truth = Tofguard("evaluate --replay " + dir + " --json " + json);
  ASSERT_EQ(no_truth.status, 0) << no_truth.output;
  EXPECT_THAT(no_truth.output, HasSubstr("no ground truth:"));
  EXPECT_EQ(Json(json)["replays"][0]["truth"], false);
  EXPECT_EQ(Tofguard("evaluate --replay " + dir + " --scenes cube").status, 2);
}

// A robot.yaml as --print-config writes it (with its `preset:`) is a recording's robot; a preset
// file's path in it is refused, as it lies outside the recording.
TEST(RecordingCliTest, ARecordedRobotMayNameABuiltInPresetButNoPresetFile) {
  const std::string dir = TempPath("printed");
  ASSERT_EQ(Tofguard("run --cycles 3 --no-status --record " + dir).status, 0);
  const Result printed = Tofguard("run --print-config");
  ASSERT_EQ(printed.status, 0);
  ASSERT_THAT(printed.output, HasSubstr("preset: safe"));
  std::ofstream(dir + "/robot.yaml") << printed.output;
  const Result replay = Tofguard("run --replay " + dir + " --no-status");
  EXPECT_EQ(replay.status, 0) << replay.output;
  std::string text = printed.output;
  text.replace(text.find("preset: safe"), 12, "preset: /tmp/p.yaml");
  std::ofstream(dir + "/robot.yaml") << text;
  const Result file = Tofguard("run --replay " + dir + " --no-status");
  EXPECT_EQ(file.status, 2);
  EXPECT_THAT(file.output, HasSubstr("preset: '/tmp/p.yaml' is not a built-in preset"));
}

// Starts `tofguard run` recording a long run into `dir`, output into `out`, and returns its
// pid once a few cycles are on disk (the one wait these tests need).
pid_t StartLongRecording(const std::string& dir, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execl(TOFGUARD_BINARY, TOFGUARD_BINARY, "run", "--cycles", "100000", "--no-status", "--record",
          dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Generous: under ThreadSanitizer on a busy 2-core machine the run takes over 20 s to start
  // recording (it calibrates the floor first); the loop ends as soon as it has.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (pid > 0 && std::chrono::steady_clock::now() < deadline) {
    const std::string laser = ReadFile(dir + "/laser.csv");
    if (std::count(laser.begin(), laser.end(), '\n') > 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

TEST(RecordingCliTest, SigintStopsTheRunCleanlyWithTheRecordingWholeAndTheSummaryPrinted) {
  const std::string dir = TempPath("sigint");
  const std::string out = TempPath("sigint.out");
  const pid_t pid = StartLongRecording(dir, out);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string output = ReadFile(out);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_THAT(output, HasSubstr("stopped early by SIGINT"));
  EXPECT_THAT(output, HasSubstr("detection vs ground truth"));
  // Every delivered cycle is in the recording, and the recording replays.
  const size_t at = output.find("  cycles ");
  ASSERT_NE(at, std::string::npos);
  const int cycles = std::stoi(output.substr(at + 9));
  EXPECT_LT(cycles, 100000);
  EXPECT_THAT(output, HasSubstr("cycles written " + std::to_string(cycles) + " "));
  const Result replay = Tofguard("run --replay " + dir + " --no-status");
  EXPECT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr(std::to_string(cycles) + " whole cycles"));
}

TEST(RecordingCliTest, ARecordingCutOffByACrashReplaysUpToItsLastWholeCycle) {
  const std::string dir = TempPath("crash");
  const pid_t pid = StartLongRecording(dir, TempPath("crash.out"));
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const Result replay = Tofguard("run --replay " + dir + " --no-status");
  EXPECT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("frames skipped 0"));
  EXPECT_THAT(replay.output, HasSubstr("acquire failures 0"));
}

TEST(RecordingCliTest, AFullDiskStopsTheRecordingWhileTheRunCompletes) {
  const std::string dir = TempPath("full");
  fs::create_directories(dir + "/cameras/right");
  fs::create_symlink("/dev/full", dir + "/cameras/right/000002_amplitude.tiff.tmp");
  const std::string json = TempPath("full.json");
  const Result r = Tofguard("run --cycles 5 --no-status --record " + dir + " --json " + json);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("tofguard: recording stopped: " + dir +
                                  "/cameras/right/000002_amplitude.tiff: write failed: No space "
                                  "left on device"));
  EXPECT_THAT(r.output, HasSubstr("RECORDING STOPPED"));
  const nlohmann::json j = Json(json);
  EXPECT_EQ(j["cycles"], 5) << "the live run is unaffected";
  EXPECT_EQ(j["recording"]["cycles_written"], 2);
  EXPECT_EQ(j["recording"]["lost_after_error"], 3);
}

}  // namespace
