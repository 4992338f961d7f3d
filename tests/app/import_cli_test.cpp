// `tofguard import` as a user meets it: another camera's frames (float TIFF in metres, 16-bit
// PNG in millimetres, with or without amplitude), a laser CSV and a CameraInfo YAML, stamped on
// an epoch clock, made into a recording that run, calibrate-floor and snapshot replay; and every
// broken input refused with its file and line, leaving nothing behind.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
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
namespace robot = tofguard::robot;
using ::testing::HasSubstr;
using ::testing::Not;
using tofguard::CameraConfig;
using tofguard::CameraIntrinsics;
using tofguard::test::Result;
using tofguard::test::Tofguard;
using tofguard::test::TofguardDrawing;

std::string TempPath(const std::string& name) {
  return tofguard::test::TempPath("tofguard_import_cli_test_", name);
}
using tofguard::test::ReadFile;

// The preset C robot as --print-config prints it (two cameras, left and right, 64x48).
engine::RobotConfig PresetC() {
  const Result printed = Tofguard("run --print-config --preset C");
  EXPECT_EQ(printed.status, 0);
  return robot::ParseRecordedRobot(printed.output, "robot.yaml");
}

constexpr int64_t kEpochNs = 1700000000123456789;  // the other tool's clock
constexpr int64_t kPeriodNs = 100000000;           // 10 Hz, the robot's rate
constexpr int kCycles = 20;

// An input set written from arrays: per camera a folder of frames of the flat floor seen
// through `intrinsics` (the camera's own unless given), each frame a little different (a real
// sensor's noise: identical frames are frozen ones), and a laser seeing a wall at about 2 m.
// Camera 0 is a float TIFF in metres with 16-bit amplitude, camera 1 a 16-bit PNG in
// millimetres without amplitude. `offset_ns(camera, k)` moves frame k's stamp.
struct Input {
  std::string dir;
  std::vector<std::string> folders;
  std::string laser;

  std::string Args() const {
    std::string args = " --laser " + laser;
    for (size_t c = 0; c < folders.size(); ++c) {
      args += std::string(" --camera ") + (c == 0 ? "left" : "right") + "=" + folders[c];
    }
    return args;
  }
};

Input WriteInput(const std::string& name, const engine::RobotConfig& config,
                 std::vector<CameraIntrinsics> intrinsics = {},
                 const std::function<int64_t(int, int)>& offset_ns = nullptr) {
  Input input;
  input.dir = TempPath(name);
  // The other tool's cameras are a chained pair like the robot's: each exposes when the trigger
  // chain says, 3 ms late.
  const tofguard::hw::TriggerChain chain(config.trigger, config.rate_hz,
                                         engine::IntegrationTimes(config));
  for (size_t c = 0; c < config.cameras.size(); ++c) {
    const CameraConfig& camera = config.cameras[c];
    const CameraIntrinsics in = c < intrinsics.size() ? intrinsics[c] : camera.intrinsics;
    const std::string folder = input.dir + "/" + camera.name;
    fs::create_directories(folder);
    input.folders.push_back(folder);
    std::ofstream rows(folder + "/stamps.csv");
    rows << "stamp_ns,distance,amplitude\n";
    const tofguard::PixelGeometry geometry = tofguard::ComputePixelGeometry(in, camera.mount);
    for (int k = 0; k < kCycles; ++k) {
      const int64_t stamp = kEpochNs + chain.Timing(k).camera[c].exposure_start_ns + 3000000 +
                            (offset_ns ? offset_ns(static_cast<int>(c), k) : 0);
      char file[32];
      if (c == 0) {
        cv::Mat_<float> distance = geometry.floor_range_m.clone();
        for (int v = 0; v < distance.rows; ++v) {
          for (int u = 0; u < distance.cols; ++u) distance(v, u) += 1e-4f * ((k + u + v) % 3);
        }
        std::snprintf(file, sizeof file, "d%03d.tiff", k);
        EXPECT_TRUE(cv::imwrite(folder + "/" + file, distance));
        char amplitude[32];
        std::snprintf(amplitude, sizeof amplitude, "a%03d.png", k);
        EXPECT_TRUE(cv::imwrite(folder + "/" + amplitude,
                                cv::Mat_<uint16_t>(distance.size(), uint16_t{200})));
        rows << stamp << "," << file << "," << amplitude << "\n";
      } else {
        cv::Mat_<uint16_t> mm(geometry.floor_range_m.size());
        for (int v = 0; v < mm.rows; ++v) {
          for (int u = 0; u < mm.cols; ++u) {
            const float r = geometry.floor_range_m(v, u);
            mm(v, u) = std::isfinite(r) && r < 60.0f
                           ? static_cast<uint16_t>(std::lround(r * 1000.0f) + (k + u + v) % 3)
                           : 0;
          }
        }
        std::snprintf(file, sizeof file, "depth_%03d.png", k);
        EXPECT_TRUE(cv::imwrite(folder + "/" + file, mm));
        rows << stamp << "," << file << ",\n";
      }
    }
  }
  input.laser = input.dir + "/scan.csv";
  std::ofstream laser(input.laser);
  laser << "stamp_ns,ranges\n";
  for (int k = 0; k < kCycles; ++k) {
    laser << kEpochNs + k * kPeriodNs + (k % 2) * 1000000 << ",";
    for (int beam = 0; beam < config.laser.beams; ++beam) {
      laser << (beam ? " " : "") << 2.0f + 0.001f * k;
    }
    laser << "\n";
  }
  return input;
}

// The import left nothing at `out`, not even its temporary directory.
void ExpectNothingLeft(const std::string& out) {
  EXPECT_FALSE(fs::exists(out)) << out;
  const fs::path parent = fs::path(out).parent_path();
  const std::string stem = fs::path(out).filename().string() + ".import-";
  for (const auto& entry : fs::directory_iterator(parent)) {
    EXPECT_EQ(entry.path().filename().string().rfind(stem, 0), std::string::npos) << entry.path();
  }
}

// Every row of a --scan-csv file: all beams at the laser's wall of that cycle.
void ExpectTheLasersWall(const std::string& csv, int beams) {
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
    int n = 0;
    while (std::getline(cells, cell, ',')) {
      EXPECT_NEAR(std::stod(cell), wall, 1e-6) << "cycle " << rows << " beam " << n;
      ++n;
    }
    EXPECT_EQ(n, beams);
    ++rows;
  }
  EXPECT_EQ(rows, kCycles);
}

TEST(ImportCliTest, AnotherToolsFramesReplayCalibrateAndSnapshot) {
  const engine::RobotConfig config = PresetC();
  const Input input = WriteInput("plain", config);
  const std::string out = TempPath("plain_out");
  const Result r = Tofguard("import --preset C --out " + out + input.Args());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(out + ": 20 cycles written (seq 0..19 at 10 Hz), time base " +
                                  std::to_string(kEpochNs) + " ns (from the first laser scan)"));
  EXPECT_THAT(r.output, HasSubstr("camera left: 20 frames, 20 used, 0 outside the cycles, 0 "
                                  "superseded by a nearer one; delivered nothing in 0 cycle(s); "
                                  "stamps off the trigger chain's by 3.0 ms at most, 0 beyond"));
  EXPECT_THAT(r.output, HasSubstr("camera right: 20 frames, 20 used"));
  EXPECT_THAT(r.output, HasSubstr("no amplitude"));
  EXPECT_THAT(r.output, HasSubstr("laser laser: 20 scans, 20 used"));
  EXPECT_THAT(r.output, HasSubstr("off the trigger chain's by 1.0 ms at most"));

  // The frames rebased onto the trigger chain: camera left's first frame 3 ms after its
  // expected exposure start, as its stamp was 3 ms after the first laser scan.
  const std::string rows = ReadFile(out + "/cameras/left/frames.csv");
  EXPECT_THAT(rows, HasSubstr("\n0,"));
  EXPECT_THAT(rows, HasSubstr("\n19,"));

  const std::string csv = TempPath("plain.csv");
  const std::string json = TempPath("plain.json");
  const Result replay =
      Tofguard("run --replay " + out + " --no-status --scan-csv " + csv + " --json " + json);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("inputs refused none"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["acquire_failures"], 0);
  EXPECT_EQ(j["cycles"], kCycles);
  ExpectTheLasersWall(csv, config.laser.beams);

  const std::string model = TempPath("plain_model.yaml");
  const Result calibrated = Tofguard("calibrate-floor --replay " + out + " --out " + model);
  EXPECT_EQ(calibrated.status, 0) << calibrated.output;
  EXPECT_THAT(calibrated.output, HasSubstr("left: floor plane residual RMS 0."));
  EXPECT_THAT(calibrated.output, HasSubstr("right: floor plane residual RMS 0."));
  EXPECT_THAT(calibrated.output, HasSubstr(" cm: pass"));
  if (Tofguard("--help").output.find(" snapshot ") != std::string::npos) {
    const std::string png = TempPath("plain.png");
    const Result snapshot = TofguardDrawing("snapshot --replay " + out + " --seq 4 --out " + png);
    EXPECT_EQ(snapshot.status, 0) << snapshot.output;
    EXPECT_TRUE(fs::exists(png));
  }
}

// A recorded run's frames and scans, exported as another tool would hand them over (epoch stamps,
// the exposure start per frame, all three streams), import back to the same recording: the same
// stamps and flags, and a replay gives the live run's scans bit for bit.
TEST(ImportCliTest, ARecordedRunExportedAndImportedReplaysBitForBit) {
  const std::string recorded = TempPath("round_trip_recorded");
  const std::string live = TempPath("round_trip_live.csv");
  ASSERT_EQ(Tofguard("run --preset C --cycles 30 --no-status --record " + recorded +
                     " --scan-csv " + live)
                .status,
            0);
  const std::string input = TempPath("round_trip_input");
  std::string args;
  for (const char* camera : {"left", "right"}) {
    const std::string folder = input + "/" + camera;
    fs::create_directories(folder);
    std::ifstream rows(recorded + "/cameras/" + camera + "/frames.csv");
    std::ofstream stamps(folder + "/stamps.csv");
    stamps << "stamp_ns,distance,amplitude,intensity\n";
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
      std::stringstream cells(line);
      std::string seq, ready, start;
      std::getline(cells, seq, ',');
      std::getline(cells, ready, ',');
      std::getline(cells, start, ',');
      char name[16];
      std::snprintf(name, sizeof name, "%06d_", std::stoi(seq));
      const std::string files = recorded + "/cameras/" + camera + "/" + name;
      stamps << kEpochNs + std::stoll(start) << "," << files << "distance.tiff," << files
             << "amplitude.tiff," << files << "intensity.tiff\n";
    }
    args += std::string(" --camera ") + camera + "=" + folder;
  }
  std::ifstream scans(recorded + "/laser.csv");
  std::ofstream laser(input + "/scan.csv");
  laser << "stamp_ns,ranges\n";
  std::string line;
  std::getline(scans, line);
  while (std::getline(scans, line)) {
    const size_t a = line.find(',');
    const size_t b = line.find(',', a + 1);
    laser << kEpochNs + std::stoll(line.substr(a + 1, b - a - 1)) << line.substr(b) << "\n";
  }
  laser.close();

  const std::string out = TempPath("round_trip_out");
  const Result r =
      Tofguard("import --preset C --out " + out + args + " --laser " + input + "/scan.csv");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("30 cycles written (seq 0..29 at 10 Hz)"));
  for (const char* camera : {"left", "right"}) {
    EXPECT_EQ(ReadFile(out + "/cameras/" + camera + "/frames.csv"),
              ReadFile(recorded + "/cameras/" + camera + "/frames.csv"))
        << camera;
  }
  EXPECT_EQ(ReadFile(out + "/laser.csv"), ReadFile(recorded + "/laser.csv"));
  const std::string replayed = TempPath("round_trip_replayed.csv");
  const Result replay = Tofguard("run --replay " + out + " --no-status --scan-csv " + replayed);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_TRUE(ReadFile(live) == ReadFile(replayed)) << "the replay differs from the live run";
}

// A frame missing from a cycle is the camera delivering nothing there; a frame far from its
// cycle is refused on replay as a recorded run's would be (here with a 20 ms tolerance).
TEST(ImportCliTest, AMissingFrameDeliversNothingAndAnOffFrameIsRefusedOnReplay) {
  const engine::RobotConfig config = PresetC();
  const Input input = WriteInput("timing", config, {}, [](int camera, int k) -> int64_t {
    return camera == 0 && k == 10 ? 30000000 : 0;  // left's frame 10: 33 ms after its cycle
  });
  // Right's frame 5 (line 7, after the header) removed from its list.
  std::string stamps = ReadFile(input.folders[1] + "/stamps.csv");
  const size_t at = stamps.find("depth_005.png");
  ASSERT_NE(at, std::string::npos);
  const size_t line = stamps.rfind('\n', at) + 1;
  stamps.erase(line, stamps.find('\n', at) + 1 - line);
  std::ofstream(input.folders[1] + "/stamps.csv") << stamps;

  const std::string out = TempPath("timing_out");
  const Result r =
      Tofguard("import --preset C --set engine.stamp_tolerance_s=0.02 --out " + out + input.Args());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("camera left: 20 frames, 20 used"));
  EXPECT_THAT(r.output, HasSubstr("33.0 ms at most, 1 beyond the 20 ms tolerance"));
  EXPECT_THAT(r.output, HasSubstr("camera right: 19 frames, 19 used, 0 outside the cycles, 0 "
                                  "superseded by a nearer one; delivered nothing in 1 cycle(s)"));
  const std::string right_rows = ReadFile(out + "/cameras/right/frames.csv");
  EXPECT_THAT(right_rows, HasSubstr("\n5,0,0,0,"));
  EXPECT_THAT(right_rows, HasSubstr(",2147483648\n6,"));

  const std::string json = TempPath("timing.json");
  const Result replay = Tofguard("run --replay " + out + " --no-status --json " + json);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("missing 1"));
  EXPECT_THAT(replay.output, HasSubstr("future 1"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["acquire_failures"], 1) << "right's empty cycle";
}

// A CameraInfo YAML as camera_calibration_parsers writes it replaces the camera's size, K and D.
TEST(ImportCliTest, ACameraInfoGivesTheCamerasSizeAndPinhole) {
  const engine::RobotConfig config = PresetC();
  // Another lens: focal lengths and principal point of a calibration, not of the fields of view.
  CameraIntrinsics small = config.cameras[0].intrinsics;
  small.fx_px = 84.25;
  small.fy_px = 86.5;
  small.cx_px = 31.0;
  small.cy_px = 24.0;
  const Input input = WriteInput("info", config, {small});
  const std::string info = input.dir + "/left.yaml";
  std::ostringstream k;
  std::ostringstream p;
  k.precision(17);
  p.precision(17);
  k << small.fx_px << ", 0, " << small.cx_px << ", 0, " << small.fy_px << ", " << small.cy_px
    << ", 0, 0, 1";
  p << small.fx_px << ", 0, " << small.cx_px << ", 0, 0, " << small.fy_px << ", " << small.cy_px
    << ", 0, 0, 0, 1, 0";
  std::ofstream(info) << "image_width: 64\nimage_height: 48\ncamera_name: other_tof\n"
                         "camera_matrix:\n  rows: 3\n  cols: 3\n"
                         "  data: ["
                      << k.str()
                      << "]\n"
                         "distortion_model: plumb_bob\n"
                         "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
                         "  data: [0, 0, 0, 0, 0]\n"
                         "rectification_matrix:\n  rows: 3\n  cols: 3\n"
                         "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
                         "projection_matrix:\n  rows: 3\n  cols: 4\n"
                         "  data: ["
                      << p.str() << "]\n";
  const std::string out = TempPath("info_out");
  const Result r =
      Tofguard("import --preset C --out " + out + input.Args() + " --camera-info left=" + info);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("intrinsics of " + info));
  const engine::RobotConfig recorded =
      robot::ParseRecordedRobot(ReadFile(out + "/robot.yaml"), "robot.yaml");
  const CameraIntrinsics& in = recorded.cameras[0].intrinsics;
  EXPECT_EQ(in.width, 64);
  EXPECT_EQ(in.height, 48);
  EXPECT_NEAR(in.fx_px, small.fx_px, 1e-9);
  EXPECT_NEAR(in.fy_px, small.fy_px, 1e-9);
  EXPECT_DOUBLE_EQ(in.cx_px, 31.0);
  EXPECT_DOUBLE_EQ(in.cy_px, 24.0);
  EXPECT_NEAR(in.fov_h_rad, 2.0 * std::atan(32.0 / 84.25), 1e-9);
  EXPECT_EQ(recorded.cameras[1].intrinsics.fx_px, config.cameras[1].intrinsics.fx_px)
      << "right keeps the config's";
  const std::string csv = TempPath("info.csv");
  const Result replay = Tofguard("run --replay " + out + " --no-status --scan-csv " + csv);
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_THAT(replay.output, HasSubstr("inputs refused none"));
  ExpectTheLasersWall(csv, config.laser.beams);

  // A CameraInfo of another size: the 64x48 images are not that camera's.
  std::string text = ReadFile(info);
  text.replace(text.find("image_width: 64\nimage_height: 48"), 31,
               "image_width: 32\nimage_height: 24");
  std::ofstream(info) << text;
  const std::string wrong = TempPath("info_wrong");
  const Result refused =
      Tofguard("import --preset C --out " + wrong + input.Args() + " --camera-info left=" + info);
  EXPECT_EQ(refused.status, 2);
  EXPECT_THAT(refused.output, HasSubstr(input.folders[0] + "/stamps.csv:2: " + input.folders[0] +
                                        "/d000.tiff: image is 64x48, the camera's 32x24"));
  ExpectNothingLeft(wrong);
}

TEST(ImportCliTest, ABrokenCameraInfoIsRefusedWithItsKey) {
  const engine::RobotConfig config = PresetC();
  const Input input = WriteInput("bad_info", config);
  const std::string head =
      "image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 3\n"
      "  cols: 3\n";
  const struct {
    std::string yaml;
    std::string message;
  } cases[] = {
      {head + "  data: [40, 0, 31.5, 0, 40, 23.5, 0, 0]\n",
       ":6: camera_matrix.data: 8 numbers, rows x cols = 3x3 needs 9"},
      {head + "  data: [40, 0, 31.5, 0, 40, 23.5, 0, 0, 1]\ndistortion_model: fisheye9\n",
       ":7: distortion_model: unknown distortion model 'fisheye9'"},
      {head + "  data: [40, 0, 31.5, 0, 40, 23.5, 0, 0, 1]\ndistortion_model: equidistant\n"
              "distortion_coefficients:\n  rows: 1\n  cols: 4\n  data: [0.1, 0, 0, 0]\n",
       ": distortion model 'equidistant' (only plumb_bob)"},
      {head + "  data: [40, 0, 31.5, 0, 40, 23.5, 0, 0, 1]\nimage_hieght: 48\n",
       ":7: image_hieght: unknown key"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string info = input.dir + "/info" + std::to_string(i++) + ".yaml";
    std::ofstream(info) << c.yaml;
    const std::string out = TempPath("bad_info_out");
    const Result r =
        Tofguard("import --preset C --out " + out + input.Args() + " --camera-info right=" + info);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr(info + c.message));
    ExpectNothingLeft(out);
  }
}

// Each broken input: exit status 2, one message naming the file, line and column, no recording.
TEST(ImportCliTest, BrokenInputsAreRefusedWithFileAndLineAndLeaveNoRecording) {
  const engine::RobotConfig config = PresetC();
  const Input input = WriteInput("broken", config);
  const std::string left = input.folders[0];
  const std::string stamps = ReadFile(left + "/stamps.csv");
  // The stamps of the first two frames (lines 2 and 3).
  const size_t line2 = stamps.find('\n') + 1;
  const size_t line3 = stamps.find('\n', line2) + 1;
  const std::string first = stamps.substr(line2, stamps.find(',', line2) - line2);
  const std::string second = stamps.substr(line3, stamps.find(',', line3) - line3);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = stamps;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  // The laser's first scan one range short.
  std::string laser_short = ReadFile(input.laser);
  const size_t end_of_first = laser_short.find('\n', laser_short.find('\n') + 1);
  const size_t last_space = laser_short.rfind(' ', end_of_first);
  laser_short.erase(last_space, end_of_first - last_space);
  const struct {
    const char* what;
    std::string stamps;  // left's stamps.csv ("" = as written)
    std::string laser;   // the laser CSV ("" = as written)
    std::string message;
  } cases[] = {
      {"missing file", edited("a001.png", "a001_gone.png"), "",
       left + "/stamps.csv:3: column 3 (amplitude): 'a001_gone.png': no such file"},
      {"device, not a file", edited("a001.png", "/dev/zero"), "",
       left + "/stamps.csv:3: column 3 (amplitude): '/dev/zero': not a regular file"},
      {"bad row", edited(second, second.substr(0, 5) + "x"), "",
       left + "/stamps.csv:3: column 1 (stamp_ns): '" + second.substr(0, 5) +
           "x' is not an integer"},
      {"decreasing stamp", edited(second, std::to_string(kEpochNs)), "",
       left + "/stamps.csv:3: column 1 (stamp_ns): " + std::to_string(kEpochNs) +
           " is before the previous row's " + first},
      {"columns", edited(",a001.png", ""), "",
       left + "/stamps.csv:3: expected 3 columns (stamp_ns,distance,amplitude), got 2"},
      {"mismatched beams", "", laser_short,
       input.laser + ":2: column 2 (ranges: expected 361 ranges, got 360; the robot's laser has "
                     "361 beams)"},
  };
  for (const auto& c : cases) {
    if (!c.stamps.empty()) std::ofstream(left + "/stamps.csv") << c.stamps;
    if (!c.laser.empty()) std::ofstream(input.dir + "/bad_scan.csv") << c.laser;
    const std::string out = TempPath("broken_out");
    std::string args = input.Args();
    if (!c.laser.empty())
      args.replace(args.find(input.laser), input.laser.size(), input.dir + "/bad_scan.csv");
    const Result r = Tofguard("import --preset C --out " + out + args);
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.output;
    const std::string message =
        c.laser.empty() ? c.message
                        : input.dir + "/bad_scan.csv" + c.message.substr(input.laser.size());
    EXPECT_THAT(r.output, HasSubstr(message)) << c.what;
    ExpectNothingLeft(out);
    std::ofstream(left + "/stamps.csv") << stamps;
  }

  // An image of the wrong type, found while writing: the half-written recording is removed.
  ASSERT_TRUE(cv::imwrite(left + "/d007.tiff", cv::Mat_<uint8_t>(48, 64, uint8_t{9})));
  const std::string out = TempPath("broken_type");
  const Result type = Tofguard("import --preset C --out " + out + input.Args());
  EXPECT_EQ(type.status, 2) << type.output;
  EXPECT_THAT(type.output, HasSubstr(left + "/stamps.csv:9: " + left +
                                     "/d007.tiff: a 8-bit image "
                                     "of 1 channel(s); distance must be single-channel "
                                     "32-bit float (metres) or 16-bit (millimetres)"));
  ExpectNothingLeft(out);

  // A camera of the robot without frames, one it does not have, and an existing recording.
  const Result missing = Tofguard("import --preset C --out " + out + " --camera left=" + left +
                                  " --laser " + input.laser);
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.output, HasSubstr("--camera right=FOLDER missing"));
  const Result unknown =
      Tofguard("import --preset C --out " + out + input.Args() + " --camera centre=" + left);
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.output, HasSubstr("the robot has no camera 'centre' (its cameras: left, "
                                        "right)"));
  const std::string existing = TempPath("existing");
  ASSERT_EQ(Tofguard("run --cycles 2 --no-status --record " + existing).status, 0);
  const std::string before = ReadFile(existing + "/laser.csv");
  const Result again = Tofguard("import --preset C --out " + existing + input.Args());
  EXPECT_EQ(again.status, 2);
  EXPECT_THAT(again.output, HasSubstr(existing + ": already exists and holds a recording"));
  EXPECT_EQ(ReadFile(existing + "/laser.csv"), before) << "untouched";
}

}  // namespace
