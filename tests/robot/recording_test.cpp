// Record and replay (robot/recording_writer.h, robot/recording_reader.h): a simulated run
// recorded and replayed gives the same scans, a damaged recording fails clearly or degrades per
// frame, the writer's backlog and disk errors never touch the live output.
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/engine.h"
#include "robot/config_file.h"
#include "robot/recording_reader.h"
#include "robot/recording_writer.h"
#include "robot/scoring.h"
#include "robot/simulated_robot.h"
#include "tests/error_of.h"

namespace tofguard::robot {
using namespace tofguard::engine;
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kCycles = 8;

// Removes the paths the tests made when the test program ends.
struct TempPaths {
  ~TempPaths() {
    std::error_code ec;
    for (const fs::path& path : paths) fs::remove_all(path, ec);
  }
  std::vector<fs::path> paths;
};

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("tofguard_recording_test_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  static TempPaths made;
  made.paths.push_back(dir);
  return dir.string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// Every cycle as it left the engine.
struct Capture : ScanSink {
  void Consume(const CycleSlot& slot) override {
    scans.push_back(slot.scan);
    truths.push_back(slot.truth);
    frame_ok.push_back(slot.frame_ok);
    std::array<cv::Mat_<uint8_t>, kDefaultCameraCount> c;
    for (int i = 0; i < kDefaultCameraCount; ++i) c[i] = slot.results[i].classes.clone();
    classes.push_back(c);
  }
  std::vector<VirtualScan> scans;
  std::vector<GroundTruth> truths;
  std::vector<std::array<bool, kMaxCameras>> frame_ok;
  std::vector<std::array<cv::Mat_<uint8_t>, kDefaultCameraCount>> classes;
};

struct Recorded {
  RobotConfig config;
  Capture live;
  RecordingStats stats;
};

// The default robot in the default scene, `cycles` cycles, recorded into `dir` when
// `with_writer`.
Recorded RecordSimulated(const std::string& dir, int cycles, bool with_writer = true) {
  Recorded r;
  r.config = LoadRobotConfig("");
  const auto scene = LoadScene("");
  SimulatedRobot robot = MakeSimulatedRobot(r.config, scene);
  std::string note;
  const std::optional<FloorModels> models = PrepareFloorModels(r.config, *scene, &note);
  Engine engine(r.config, robot.sensors(), RunSettings{2, false}, models ? &*models : nullptr);
  engine.AddSink(&r.live);
  std::unique_ptr<RecordingWriter> writer;
  if (with_writer) {
    RecordingOptions options;
    options.truth = true;
    writer = std::make_unique<RecordingWriter>(dir, r.config, models ? &*models : nullptr, options);
    engine.AddSink(writer.get());
  }
  engine.Run(cycles);
  if (writer) r.stats = writer->Close();
  return r;
}

struct Replayed {
  std::unique_ptr<Replay> replay;
  Capture capture;
  RunStats stats;
  DetectionScore score;
};

Replayed ReplayAll(const std::string& dir) {
  Replayed r;
  r.replay = OpenReplay(dir);
  Engine engine(r.replay->config, r.replay->sensors(), RunSettings{2, false},
                r.replay->floor_models ? &*r.replay->floor_models : nullptr);
  ScoreSink score;
  engine.AddSink(&r.capture);
  engine.AddSink(&score);
  engine.Run(r.replay->cycles());
  r.stats = engine.Stats();
  r.score = score.score();
  return r;
}

// A recording of the default robot shared by the tests that only read it.
const std::string& SharedRecording() {
  static const std::string dir = [] {
    const std::string d = TempDir("shared");
    RecordSimulated(d, kCycles);
    return d;
  }();
  return dir;
}

// A fresh copy of the shared recording, to damage.
std::string CopyOfRecording(const std::string& name) {
  const std::string dir = TempDir(name);
  fs::copy(SharedRecording(), dir, fs::copy_options::recursive);
  return dir;
}

std::string FramePath(const std::string& dir, const std::string& camera, int seq,
                      const char* stream) {
  char name[64];
  std::snprintf(name, sizeof(name), "/cameras/%s/%06d_%s.tiff", camera.c_str(), seq, stream);
  return dir + name;
}

TEST(RecordingTest, ReplayReproducesTheLiveScansWithinTheMillimetreQuantisation) {
  const std::string dir = TempDir("round_trip");
  const Recorded live = RecordSimulated(dir, kCycles);
  EXPECT_EQ(live.stats.cycles_written, static_cast<uint64_t>(kCycles));
  EXPECT_EQ(live.stats.dropped, 0u);
  EXPECT_EQ(live.stats.error, "");
  const Replayed replayed = ReplayAll(dir);
  ASSERT_EQ(replayed.capture.scans.size(), static_cast<size_t>(kCycles));
  EXPECT_EQ(replayed.stats.acquire_failures, 0u);
  EXPECT_EQ(replayed.replay->index->skipped_frames(), 0u);

  int beams = 0;
  int within_2mm = 0;
  int pixels = 0;
  int same_class = 0;
  for (int c = 0; c < kCycles; ++c) {
    const VirtualScan& a = live.live.scans[c];
    const VirtualScan& b = replayed.capture.scans[c];
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    ASSERT_EQ(a.range_m.size(), b.range_m.size());
    for (size_t i = 0; i < a.range_m.size(); ++i) {
      EXPECT_EQ(a.laser_range_m[i], b.laser_range_m[i]) << "the laser is recorded exactly";
      ++beams;
      const bool same = (std::isinf(a.range_m[i]) && std::isinf(b.range_m[i])) ||
                        std::abs(a.range_m[i] - b.range_m[i]) <= 0.002f;
      within_2mm += same;
    }
    EXPECT_EQ(live.live.truths[c].hazard_range_m, replayed.capture.truths[c].hazard_range_m);
    for (int cam = 0; cam < kDefaultCameraCount; ++cam) {
      const cv::Mat_<uint8_t>& x = live.live.classes[c][cam];
      const cv::Mat_<uint8_t>& y = replayed.capture.classes[c][cam];
      pixels += static_cast<int>(x.total());
      same_class += static_cast<int>(x.total()) - cv::countNonZero(x != y);
    }
  }
  EXPECT_GE(within_2mm, beams * 995 / 1000) << within_2mm << " of " << beams << " beams";
  EXPECT_GE(same_class, pixels * 99 / 100) << same_class << " of " << pixels << " pixels";
  RecordProperty("beams_within_2mm", std::to_string(within_2mm) + "/" + std::to_string(beams));
  RecordProperty("same_class", std::to_string(same_class) + "/" + std::to_string(pixels));
}

TEST(RecordingTest, ReplayRunsTheRecordedRobot) {
  const RobotConfig live = LoadRobotConfig("");
  const std::unique_ptr<Replay> replay = OpenReplay(SharedRecording());
  const RobotConfig& c = replay->config;
  EXPECT_EQ(c.preset, "safe");
  RobotConfig resolved = c;  // the preset and the model file are resolved in a recording
  resolved.preset = live.preset;
  resolved.floor_calibration.file = live.floor_calibration.file;
  EXPECT_EQ(RobotConfigYaml(resolved), RobotConfigYaml(live)) << "every option is the live run's";
  for (int i = 0; i < kDefaultCameraCount; ++i) {
    EXPECT_EQ(c.cameras[i].name, live.cameras[i].name);
    EXPECT_EQ(c.cameras[i].intrinsics.rotation_deg, 90);
    EXPECT_TRUE(c.cameras[i].intrinsics.mirror);
    EXPECT_NEAR(c.cameras[i].mount.pitch_rad, live.cameras[i].mount.pitch_rad, 1e-12);
    EXPECT_NEAR(c.cameras[i].integration_s, live.cameras[i].integration_s, 1e-15);
  }
  EXPECT_EQ(c.laser.beams, 361);
  EXPECT_NEAR(c.laser.first_angle_rad, live.laser.first_angle_rad, 1e-12);
  EXPECT_EQ(c.floor_calibration.file, SharedRecording() + "/floor_models.yaml");
  ASSERT_TRUE(replay->floor_models.has_value()) << "set A calibrates the floor";
  EXPECT_EQ(replay->cycles(), static_cast<uint64_t>(kCycles));
}

TEST(RecordingTest, ReplayWithGroundTruthScoresDetection) {
  const Replayed r = ReplayAll(SharedRecording());
  EXPECT_EQ(r.score.scans, static_cast<uint64_t>(kCycles));
  EXPECT_EQ(r.score.hazard_beams, static_cast<uint64_t>(kCycles) * 361);
  EXPECT_GT(r.score.hit, r.score.hazard_beams * 9 / 10);
}

TEST(RecordingTest, ARecordingWithoutItsLastFrameFileReadsUpToTheLastWholeCycle) {
  const std::string dir = CopyOfRecording("no_last_frame");
  fs::remove(FramePath(dir, "right", kCycles - 1, "intensity"));
  const Replayed r = ReplayAll(dir);
  EXPECT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles - 1));
  EXPECT_EQ(r.replay->index->cut_cycles(), 1u);
  EXPECT_EQ(r.stats.acquire_failures, 0u);
  EXPECT_THAT(r.replay->index->notes().back(), HasSubstr("1 trailing cycle(s) not whole"));
}

TEST(RecordingTest, ARecordingWithItsLastLaserRowCutMidwayReadsUpToTheLastWholeCycle) {
  const std::string dir = CopyOfRecording("cut_laser_row");
  const std::string text = ReadFile(dir + "/laser.csv");
  WriteFile(dir + "/laser.csv", text.substr(0, text.size() - 500));
  const Replayed r = ReplayAll(dir);
  EXPECT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles - 1));
  EXPECT_EQ(r.stats.acquire_failures, 0u);
  EXPECT_THAT(r.replay->index->notes().front(), HasSubstr("laser.csv: last line unfinished"));
}

TEST(RecordingTest, ARecordingWithoutTheLastFramesCsvRowReadsUpToTheLastWholeCycle) {
  const std::string dir = CopyOfRecording("cut_frames_row");
  const std::string path = dir + "/cameras/left/frames.csv";
  std::string text = ReadFile(path);
  text.pop_back();
  WriteFile(path, text.substr(0, text.rfind('\n') + 1));
  const Replayed r = ReplayAll(dir);
  EXPECT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles - 1));
  EXPECT_EQ(r.stats.acquire_failures, 0u);
}

TEST(RecordingTest, AMissingFrameMidRecordingIsACountedSkipThatBlocksItsSector) {
  const std::string dir = CopyOfRecording("missing_frame");
  const std::string missing = FramePath(dir, "left", 2, "amplitude");
  fs::remove(missing);
  const Replayed r = ReplayAll(dir);
  ASSERT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles)) << "the rest is usable";
  EXPECT_EQ(r.replay->index->skipped_frames(), 1u);
  EXPECT_THAT(r.replay->index->first_skip(), HasSubstr(missing + ": cannot open"));
  EXPECT_EQ(r.stats.acquire_failures, 1u);
  EXPECT_FALSE(r.capture.frame_ok[2][0]);
  EXPECT_TRUE(r.capture.frame_ok[2][1]);
  int blocked = 0;
  const VirtualScan& scan = r.capture.scans[2];
  for (size_t i = 0; i < scan.range_m.size(); ++i) {
    blocked += std::isfinite(scan.tof_range_m[i]) && scan.tof_sensor[i] == 0;
  }
  EXPECT_GT(blocked, 10) << "the camera's sector is blocked, never free";
}

TEST(RecordingTest, ATruncatedOrForeignFrameFileIsACountedSkip) {
  const std::string dir = CopyOfRecording("bad_frame");
  const std::string cut = FramePath(dir, "right", 1, "distance");
  const std::string tiff = ReadFile(cut);
  WriteFile(cut, tiff.substr(0, tiff.size() / 2));
  WriteFile(FramePath(dir, "right", 3, "intensity"), "not a tiff");
  const Replayed r = ReplayAll(dir);
  EXPECT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles));
  EXPECT_EQ(r.replay->index->skipped_frames(), 2u);
  EXPECT_THAT(r.replay->index->first_skip(), HasSubstr(cut + ": cannot decode"));
  EXPECT_EQ(r.stats.acquire_failures, 2u);
}

// The TIFF header's directory offset pointing past the file: libtiff refuses it, and the frame
// must be a counted skip, not the previous frame's pixels read as this one's distances.
TEST(RecordingTest, AFrameWithADamagedHeaderIsACountedSkipNotThePreviousImage) {
  const std::string dir = CopyOfRecording("bad_tiff_header");
  const std::string damaged = FramePath(dir, "left", 3, "distance");
  std::string tiff = ReadFile(damaged);
  ASSERT_GT(tiff.size(), 8u);
  tiff[6] = static_cast<char>(0x7f);  // little-endian offset bytes 4..7: now ~2 GB
  WriteFile(damaged, tiff);
  const Replayed r = ReplayAll(dir);
  EXPECT_EQ(r.replay->index->skipped_frames(), 1u);
  EXPECT_THAT(r.replay->index->first_skip(), HasSubstr(damaged + ": cannot decode"));
  EXPECT_FALSE(r.capture.frame_ok[3][0]);
  EXPECT_TRUE(r.capture.frame_ok[3][1]);
  EXPECT_EQ(r.stats.acquire_failures, 1u);
}

// Removes the rows of `seqs` from a CSV file whose first column is the seq.
void DropRows(const std::string& path, const std::vector<int>& seqs) {
  std::istringstream in(ReadFile(path));
  std::string out;
  std::string line;
  while (std::getline(in, line)) {
    bool drop = false;
    for (int seq : seqs) drop = drop || line.rfind(std::to_string(seq) + ",", 0) == 0;
    if (!drop) out += line + "\n";
  }
  WriteFile(path, out);
}

// A live run that dropped cycles (a stall, a full recorder backlog) leaves gaps in seq: every
// later frame is expected at the time of its own seq, so the replay refuses none of them.
TEST(RecordingTest, ARecordingWithGapsInSeqReplaysWithoutAStopScan) {
  const std::string dir = CopyOfRecording("seq_gap");
  const std::vector<int> gap = {2, 3, 4};
  for (const char* file :
       {"/laser.csv", "/truth.csv", "/cameras/left/frames.csv", "/cameras/right/frames.csv"}) {
    DropRows(dir + file, gap);
  }
  const Replayed r = ReplayAll(dir);
  ASSERT_EQ(r.replay->cycles(), static_cast<uint64_t>(kCycles) - gap.size());
  EXPECT_EQ(r.replay->index->seq(2), 5u);
  EXPECT_EQ(r.stats.stop_scans, 0u);
  EXPECT_EQ(r.stats.degraded_scans, 0u);
  for (int k = 1; k < nodes::kInputFaultCount; ++k) {
    EXPECT_EQ(r.stats.input_faults[k], 0u)
        << nodes::InputFaultName(static_cast<nodes::InputFault>(k));
  }
}

std::string OpenError(const std::string& dir) {
  return ErrorOf([&] { OpenReplay(dir); });
}

TEST(RecordingTest, MalformedManifestIsRefusedNamingTheFileLineAndKey) {
  const std::string ok =
      "format_version: 1\nrobot: robot.yaml\n"
      "scales: {distance_per_m: 1000, amplitude: 4, intensity: 4}\n";
  EXPECT_NO_THROW(ParseRecordingManifest(ok, "recording.yaml"));
  EXPECT_EQ(ErrorOf([] { ParseRecordingManifest("robot: robot.yaml\n", "recording.yaml"); }),
            "recording.yaml:1: format_version: missing required key");
  EXPECT_NO_THROW(ParseRecordingManifest("format_version: 2\nrobot: robot.yaml\n", "r.yaml"));
  EXPECT_EQ(ErrorOf([] {
              ParseRecordingManifest("format_version: 3\nrobot: robot.yaml\n", "recording.yaml");
            }),
            "recording.yaml:1: format_version: version 3 is not supported; this tofguard reads "
            "versions 1 to 2");
  EXPECT_EQ(ErrorOf([] {
              ParseRecordingManifest("format_version: 2\nrobot: robot.yaml\nscales: {}\n",
                                     "recording.yaml");
            }),
            "recording.yaml:3: scales: version 2 stores the frames as floats: it has no scales");
  EXPECT_EQ(ErrorOf([] {
              ParseRecordingManifest("format_version: 1\nrobot: robot.yaml\n", "recording.yaml");
            }),
            "recording.yaml:1: scales: missing required key");
  EXPECT_EQ(ErrorOf([] { ParseRecordingManifest("format_version: 1\n", "recording.yaml"); }),
            "recording.yaml:1: robot: missing required key");
  EXPECT_EQ(ErrorOf([&] { ParseRecordingManifest(ok + "colour: red\n", "recording.yaml"); }),
            "recording.yaml:4: colour: unknown key");
  EXPECT_EQ(ErrorOf([&] { ParseRecordingManifest(ok + "format_version: 2\n", "recording.yaml"); }),
            "recording.yaml:4: format_version: duplicate key");
  EXPECT_EQ(ErrorOf([] {
              ParseRecordingManifest("format_version: 1\nrobot: ../../etc/robot.yaml\nscales: {}\n",
                                     "r.yaml");
            }),
            "r.yaml:2: robot: expected a file name in the recording directory, got "
            "'../../etc/robot.yaml'");
  EXPECT_EQ(ErrorOf([] {
              ParseRecordingManifest(
                  "format_version: 1\nrobot: robot.yaml\nscales: {distance_per_m: 1000}\n",
                  "recording.yaml");
            }),
            "recording.yaml:3: scales.amplitude: missing required key");
}

TEST(RecordingTest, AMissingOrBrokenConfigFileIsRefusedNamingIt) {
  EXPECT_THAT(OpenError(TempDir("nothing_here")), HasSubstr("not a recording directory"));
  const std::string dir = CopyOfRecording("broken_config");
  fs::remove(dir + "/recording.yaml");
  EXPECT_EQ(OpenError(dir), dir + "/recording.yaml: cannot open: No such file or directory");
  fs::copy(SharedRecording() + "/recording.yaml", dir + "/recording.yaml");
  const std::string robot = ReadFile(dir + "/robot.yaml");
  WriteFile(dir + "/robot.yaml", robot + "wheels: 4\n");
  EXPECT_THAT(OpenError(dir), HasSubstr(dir + "/robot.yaml:"));
  EXPECT_THAT(OpenError(dir), HasSubstr("wheels: unknown key"));
}

TEST(RecordingTest, ARecordedRobotNamingAPresetFileIsRefusedBeforeAnyFileIsRead) {
  const std::string robot = RobotConfigYaml(LoadRobotConfig(""));
  ASSERT_EQ(robot.rfind("preset: safe", 0), 0u);
  EXPECT_NO_THROW(ParseRecordedRobot(robot, "robot.yaml")) << "a built-in preset";
  const std::string with_file = "preset: /dev/zero\n" + robot.substr(robot.find("rate_hz"));
  EXPECT_EQ(ErrorOf([&] { ParseRecordedRobot(with_file, "robot.yaml"); }),
            "robot.yaml:1: preset: '/dev/zero' is not a built-in preset: a preset file would be "
            "read from outside the recording (write its options out instead)");
  EXPECT_NO_THROW(ParseRecordedRobot(robot.substr(robot.find("rate_hz")), "robot.yaml"));
}

TEST(RecordingTest, AConfigFileThatNeverEndsIsRefused) {
  EXPECT_EQ(ErrorOf([] { ReadTextFile("/dev/zero"); }), "/dev/zero: not a regular file");
}

// A FIFO or a directory where a recording's CSV file belongs: refused at once, naming it, never
// waited on.
TEST(RecordingTest, AFifoOrADirectoryInPlaceOfACsvFileIsRefusedNamingIt) {
  for (const char* file : {"/laser.csv", "/cameras/left/frames.csv", "/truth.csv"}) {
    const std::string dir = CopyOfRecording("special_csv");
    const std::string path = dir + file;
    fs::remove(path);
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
    EXPECT_EQ(OpenError(dir), path + ": not a regular file");
    fs::remove(path);
    fs::create_directory(path);
    EXPECT_EQ(OpenError(dir), path + ": a directory, not a file");
    fs::remove_all(dir);
  }
}

TEST(RecordingTest, AFifoInPlaceOfTheFloorModelsIsRefusedNamingIt) {
  const std::string dir = CopyOfRecording("special_models");
  const std::string path = dir + "/floor_models.yaml";
  ASSERT_TRUE(fs::exists(path));
  fs::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_EQ(OpenError(dir), path + ": not a regular file");
}

// Replaces line `line` (1-based) of `path` with `text`.
void ReplaceLine(const std::string& path, int line, const std::string& text) {
  std::istringstream in(ReadFile(path));
  std::string out;
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? text : l) + "\n";
  WriteFile(path, out);
}

TEST(RecordingTest, MalformedCsvRowsAreRefusedNamingTheFileAndLine) {
  const std::string dir = CopyOfRecording("bad_csv");
  const std::string frames = dir + "/cameras/left/frames.csv";
  const std::string original = ReadFile(frames);
  ReplaceLine(frames, 3, "1,149300000,100200000,126000000,450");
  EXPECT_EQ(OpenError(dir), frames + ":3: expected 6 columns, got 5");
  ReplaceLine(frames, 3, "1,149300000,100200000,12600000O,450,0");
  EXPECT_EQ(OpenError(dir),
            frames + ":3: column 4 (exposure_end_ns): '12600000O' is not an integer");
  ReplaceLine(frames, 3, "0,149300000,100200000,126000000,450,0");
  EXPECT_EQ(OpenError(dir), frames +
                                ":3: seq 0 repeats the previous row's (rows must be in "
                                "increasing seq)");
  WriteFile(frames, original);
  const std::string laser = dir + "/laser.csv";
  ReplaceLine(laser, 4, "2,x,1");
  EXPECT_EQ(OpenError(dir), laser + ":4: column 2 (stamp_ns): 'x' is not an integer");
  ReplaceLine(laser, 4, "2,0,1 2 3");
  EXPECT_EQ(OpenError(dir), laser + ":4: ranges: expected 361 ranges, got 3");
  ReplaceLine(laser, 4, "2,0," + std::string(20000, '7'));
  EXPECT_THAT(OpenError(dir), HasSubstr(laser + ":4: line longer than"));
}

// A cycle of the small test robot, filled by hand.
struct SmallRig {
  SmallRig() {
    config = LoadRobotConfig("");
    config.processing.floor_method.assign(config.processing.floor_method.size(),
                                          nodes::FloorMethod::kSimple);
    for (CameraConfig& cam : config.cameras) {
      cam.intrinsics.width = 8;
      cam.intrinsics.height = 6;
    }
    for (int c = 0; c < kDefaultCameraCount; ++c) {
      slot.frames[c].distance_m = cv::Mat_<float>(6, 8, 1.5f);
      slot.frames[c].amplitude = cv::Mat_<float>(6, 8, 100.0f);
      slot.frames[c].intensity = cv::Mat_<float>(6, 8, 200.0f);
      slot.frames[c].integration_s = 450e-6;
      slot.frame_ok[c] = true;
    }
    slot.laser.ranges_m.assign(config.laser.beams, 2.0f);
    slot.laser_ok = true;
  }
  RobotConfig config;
  CycleSlot slot;
};

TEST(RecordingTest, AFullBacklogDropsAndCountsWhenToldToDrop) {
  SmallRig rig;
  RecordingOptions options;
  options.backlog = 1;
  options.when_full = WhenBacklogFull::kDrop;
  RecordingWriter writer(TempDir("drop"), rig.config, nullptr, options);
  // Each cycle takes the writer far longer (six PNG files) than Consume's copy.
  for (uint64_t c = 0; c < 200; ++c) {
    rig.slot.cycle = c;
    writer.Consume(rig.slot);
  }
  const RecordingStats s = writer.Close();
  EXPECT_GT(s.dropped, 0u);
  EXPECT_EQ(s.cycles_written + s.dropped, 200u);
  EXPECT_EQ(s.error, "");
  EXPECT_LE(s.max_backlog_seen, 1);
}

TEST(RecordingTest, AFullBacklogWaitsAndDropsNothingWhenToldToBlock) {
  SmallRig rig;
  RecordingOptions options;
  options.backlog = 1;
  options.when_full = WhenBacklogFull::kBlock;
  const std::string dir = TempDir("block");
  RecordingWriter writer(dir, rig.config, nullptr, options);
  for (uint64_t c = 0; c < 50; ++c) {
    rig.slot.cycle = c;
    writer.Consume(rig.slot);
  }
  const RecordingStats s = writer.Close();
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.cycles_written, 50u);
  EXPECT_EQ(OpenReplay(dir)->cycles(), 50u);
}

TEST(RecordingTest, ADiskErrorStopsTheRecordingOnceAndLeavesTheLiveOutputAlone) {
  const Recorded baseline = RecordSimulated("", kCycles, false);
  const std::string dir = TempDir("disk_full");
  // The writer's temporary file for cycle 3's distance image is the full device: writing it
  // fails with ENOSPC as on a full disk.
  fs::create_directories(dir + "/cameras/left");
  fs::create_symlink("/dev/full", FramePath(dir, "left", 3, "distance") + ".tmp");
  const Recorded r = RecordSimulated(dir, kCycles);
  EXPECT_EQ(r.stats.error,
            FramePath(dir, "left", 3, "distance") + ": write failed: No space left on device");
  EXPECT_EQ(r.stats.cycles_written, 3u);
  EXPECT_EQ(r.stats.lost_after_error, static_cast<uint64_t>(kCycles - 3));
  ASSERT_EQ(r.live.scans.size(), baseline.live.scans.size());
  for (size_t c = 0; c < r.live.scans.size(); ++c) {
    EXPECT_EQ(r.live.scans[c].range_m, baseline.live.scans[c].range_m) << "cycle " << c;
  }
  EXPECT_FALSE(fs::exists(FramePath(dir, "left", 3, "distance")));
  EXPECT_EQ(OpenReplay(dir)->cycles(), 3u) << "readable up to the last whole cycle";
}

TEST(RecordingTest, RecordingIntoAnExistingRecordingIsRefused) {
  SmallRig rig;
  EXPECT_EQ(ErrorOf([&] { RecordingWriter(SharedRecording(), rig.config, nullptr, {}); }),
            SharedRecording() +
                ": already holds a recording (recording.yaml); record into a new directory");
}

TEST(RecordingTest, RequestStopEndsTheRunAfterTheCyclesInFlight) {
  SmallRig rig;
  struct Stopper : ScanSink {
    void Consume(const CycleSlot& slot) override {
      if (slot.seq == 4) engine->RequestStop();
    }
    Engine* engine = nullptr;
  } stopper;
  const auto scene = LoadScene("");
  SimulatedRobot robot = MakeSimulatedRobot(rig.config, scene);
  Engine engine(rig.config, robot.sensors(), RunSettings{2, false});
  stopper.engine = &engine;
  engine.AddSink(&stopper);
  engine.Run(100000);
  const RunStats s = engine.Stats();
  EXPECT_GE(s.cycles, 5u);
  EXPECT_LE(s.cycles, 5u + rig.config.engine.max_in_flight + rig.config.engine.pending_depth);
  engine.Run(10);
  EXPECT_EQ(engine.Stats().cycles, s.cycles) << "later runs stop at once";
}

}  // namespace
}  // namespace tofguard::robot
