// tofguard on the ROS 2 bus, as an integrator runs it: `tofguard sim --publish` in one process,
// `tofguard run --config config/robots/ros2.yaml` in another, and the Fast DDS peer
// (tests/ros2/fastdds_peer, an independent DDS implementation) as the ROS 2 node that reads the
// outputs or plays recorded frames in. Loopback only (config/dds/*_loopback.xml); each test on a
// domain of its own, so that tests running side by side do not hear each other.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../shell_result.h"

namespace tofguard {
namespace {

namespace fs = std::filesystem;

const std::string kSource = TOFGUARD_SOURCE_DIR;
const std::string kTofguard = TOFGUARD_BINARY;
// Under AddressSanitizer, Debian's Fast DDS 2.9 deletes a reader through a mismatched type in its
// own teardown (RTPSReader::~RTPSReader), which ASan reports and aborts on; that check is off for
// the peer only, whose library it is. tofguard's processes keep every check.
const std::string kPeer =
    std::string("ASAN_OPTIONS=\"${ASAN_OPTIONS}:new_delete_type_mismatch=0\" ") + TOFGUARD_PEER;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("tofguard_ros2_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The environment of every process: the loopback profiles, run from the source tree (the robot
// file names its Cyclone XML relative to it).
std::string Env() {
  // Separate commands: "cd X && a &" would run the cd in a's background subshell only.
  return "cd " + kSource + " || exit 1; export FASTRTPS_DEFAULT_PROFILES_FILE=" + kSource +
         "/config/dds/fastdds_loopback.xml; ";
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// A float as the peer and tofguard's CSV write it: the shortest text that reads back the same.
std::string FloatText(float v) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

double Num(const std::string& s) {
  double v = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return s == "inf" ? INFINITY : (s == "-inf" ? -INFINITY : v);
}

// tofguard's scan CSV: cycle, stamp_ns, ranges. By stamp, every row with it (the same laser
// scan may serve two cycles).
std::multimap<int64_t, std::vector<std::string>> ScansByStamp(const fs::path& csv) {
  std::multimap<int64_t, std::vector<std::string>> scans;
  auto rows = ReadCsv(csv);
  for (size_t i = 1; i < rows.size(); ++i) {
    scans.emplace(std::stoll(rows[i][1]),
                  std::vector<std::string>(rows[i].begin() + 2, rows[i].end()));
  }
  return scans;
}

// The crash test's timing: the simulator must publish at rate_hz in real time.
constexpr int kRateHz = 10;
constexpr double kMaxAgeS = 0.25;
constexpr double kMarginS = 0.25;
constexpr int kRunSeconds = 11;
constexpr int64_t kRecoverNs = 2'000'000'000;

TEST(Ros2BusTest, SimToRunToAFastDdsNodeAndThroughASimCrash) {
#ifdef TOFGUARD_SANITIZED
  // Three sanitized processes on two cores: the sanitized simulator cannot publish in real time
  // (at 3 Hz its laser was still mostly stale before the crash), so this test needs the normal
  // build. Its processes were run by hand under ASan, LSan and UBSan (docs/ros2.md).
  GTEST_SKIP() << "needs the simulator in real time";
#endif
  const fs::path dir = TempDir("bus");
  const std::string d = std::to_string(21);
  char timing[96];
  std::snprintf(timing, sizeof timing, " --set rate_hz=%d --set engine.max_age_s=%g", kRateHz,
                kMaxAgeS);
  const std::string robot = "--config config/robots/ros2.yaml --set ros2.domain_id=" + d + timing;
  // The reference: the same robot, simulated in process, no bus.
  const test::Result ref_run = test::Shell(Env() + kTofguard + " run " + robot +
                                           " --set ros2.enabled=false --cycles 20 --no-status "
                                           "--scan-csv " +
                                           (dir / "ref.csv").string());
  ASSERT_EQ(ref_run.status, 0) << ref_run.output;
  const std::string sim = kTofguard + " sim --publish " + robot + " --wait 0";
  const std::string script =
      Env() + kPeer + " --domain " + d + " --out " + (dir / "peer").string() +
      " listen --until-file " + (dir / "done").string() + " --timeout 60 > " +
      (dir / "peer.log").string() + " 2>&1 & " + sim + " > " + (dir / "sim1.log").string() +
      " 2>&1 & SIM=$!; " + kTofguard + " run " + robot + " --cycles " +
      std::to_string(kRunSeconds * kRateHz) + " --no-status --scan-csv " +
      (dir / "bus.csv").string() + " --json " + (dir / "run.json").string() + " > " +
      (dir / "run.log").string() + " 2>&1 & RUN=$!; sleep 4; date +%s%N > " +
      (dir / "kill_ns").string() + "; kill -9 $SIM; sleep 3; date +%s%N > " +
      (dir / "restart_ns").string() + "; " + sim + " > " + (dir / "sim2.log").string() +
      " 2>&1 & SIM=$!; wait $RUN; echo run $?; kill $SIM; touch " + (dir / "done").string() +
      "; wait";
  const test::Result r = test::Shell(script);
  ASSERT_NE(r.output.find("run 0"), std::string::npos)
      << r.output << test::Shell("cat " + (dir / "run.log").string()).output;

  // Every scan the Fast DDS node received is one tofguard wrote, bit for bit, with its header.
  const auto scans = ScansByStamp(dir / "bus.csv");
  const auto received = ReadCsv(dir / "peer" / "scan.csv");
  ASSERT_GT(received.size(), static_cast<size_t>(8 * kRateHz));
  size_t exact = 0;
  for (size_t i = 1; i < received.size(); ++i) {
    const auto& row = received[i];
    const int64_t stamp = std::stoll(row[1]) * 1000000000 + std::stoll(row[2]);
    EXPECT_EQ(row[3], "laser");
    EXPECT_EQ(Num(row[9]), 0.0) << "range_min";
    EXPECT_EQ(Num(row[10]), 8.0) << "range_max";
    EXPECT_EQ(std::stoi(row[11]), 361);
    EXPECT_EQ(row[4], "-1.5707964") << "angle_min, float(-pi/2)";
    EXPECT_EQ(row[5], "1.5707964") << "angle_max";
    EXPECT_EQ(row[6], "0.008726646") << "angle_increment, float(0.5 deg)";
    EXPECT_EQ(row[7], "0") << "time_increment";
    EXPECT_EQ(row[8], FloatText(1.0f / kRateHz)) << "scan_time, the period";
    EXPECT_EQ(row[12], "0") << "no intensities";
    const std::vector<std::string> ranges(row.begin() + 13, row.end());
    auto [first, last] = scans.equal_range(stamp);
    for (auto it = first; it != last; ++it) exact += it->second == ranges;
  }
  EXPECT_EQ(exact, received.size() - 1) << "scans not in tofguard's CSV, bit for bit";
  EXPECT_GE(received.size() - 1, scans.size() * 9 / 10) << "scans lost on loopback";

  // Before the crash the cube is where the simulator in process sees it: the median range of
  // each beam that is steady within 3 cm there (objects' edges flicker from frame to frame).
  const auto ref = ReadCsv(dir / "ref.csv");
  const auto bus = ReadCsv(dir / "bus.csv");
  ASSERT_GT(bus.size(), static_cast<size_t>(4 * kRateHz));
  auto median = [](const std::vector<std::vector<std::string>>& rows, size_t from, size_t to,
                   size_t beam, double* spread) {
    std::vector<double> v;
    for (size_t i = from; i < to; ++i) v.push_back(Num(rows[i][beam]));
    std::sort(v.begin(), v.end());
    *spread = v.back() - v.front();
    return v[v.size() / 2];
  };
  // The rows before the crash whose laser was in (beam 0, at -90 deg, is the laser's alone: a
  // blocked laser reads merge.laser_blocked_range_m there); a sanitized sim starts slowly.
  const int64_t kill_ns = std::stoll(test::Shell("cat " + (dir / "kill_ns").string()).output);
  std::vector<std::vector<std::string>> before = {bus[0]};
  for (size_t i = 1; i < bus.size(); ++i) {
    if (std::stoll(bus[i][1]) < kill_ns - 300'000'000 &&
        static_cast<float>(Num(bus[i][2])) != 0.05f) {
      before.push_back(bus[i]);
    }
  }
  ASSERT_GE(before.size(), 6u) << "rows with the laser in before the crash";
  int near_beams = 0;
  for (size_t beam = 2; beam < ref[1].size(); ++beam) {
    double spread = 0.0;
    const double expected = median(ref, 1, ref.size(), beam, &spread);
    if (!(expected < 1.0) || spread > 0.03) continue;
    ++near_beams;
    EXPECT_NEAR(median(before, 1, before.size(), beam, &spread), expected, 0.02)
        << "beam " << beam - 2;
  }
  EXPECT_GT(near_beams, 20);

  // The crash: within max_age and a cycle the robot is stopped (the stop speed, not Nav2's
  // "no limit" 0), after the restart it goes again.
  const int64_t restart_ns = std::stoll(test::Shell("cat " + (dir / "restart_ns").string()).output);
  const auto limits = ReadCsv(dir / "peer" / "speed_limit.csv");
  int64_t first_stop = 0;
  double last_limit = 0.0;
  int stops_after_restart = 0;
  for (size_t i = 1; i < limits.size(); ++i) {
    const int64_t stamp = std::stoll(limits[i][1]) * 1000000000 + std::stoll(limits[i][2]);
    const double limit = Num(limits[i][5]);
    EXPECT_EQ(limits[i][4], "0") << "absolute, not percent";
    EXPECT_GT(limit, 0.0) << "0 is Nav2's 'no limit'";
    if (limit == 0.001 && stamp > kill_ns && first_stop == 0) first_stop = stamp;
    if (limit == 0.001 && stamp > restart_ns + kRecoverNs) ++stops_after_restart;
    last_limit = limit;
  }
  ASSERT_GT(first_stop, 0) << "never stopped after the sim was killed";
  EXPECT_LT((first_stop - kill_ns) * 1e-9, kMaxAgeS + 1.0 / kRateHz + kMarginS)
      << "max_age + a cycle + margin";
  EXPECT_EQ(stops_after_restart, 0) << "not recovered after the restart";
  EXPECT_GT(last_limit, 0.1);

  // Diagnostics at 1 Hz: the cameras ok before, stale or missing after the crash.
  std::ifstream diag(dir / "peer" / "diagnostics.jsonl");
  std::string line;
  int arrays = 0, camera_ok = 0, camera_out = 0;
  while (std::getline(diag, line)) {
    const auto j = nlohmann::json::parse(line);
    ++arrays;
    for (const auto& s : j["status"]) {
      if (s["name"] != "tofguard: camera left") continue;
      if (s["level"] == 0 && s["message"] == "ok") ++camera_ok;
      if (s["level"] == 3) ++camera_out;
    }
  }
  EXPECT_GE(arrays, 8);
  EXPECT_GE(camera_ok, 4);
  EXPECT_GE(camera_out, 1);
  const auto run = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  EXPECT_GT(run["stop_scans"].get<int>(), 0);
  EXPECT_GT(run["input_faults"]["stale"].get<int>(), 0);
  EXPECT_GT(run["ros2_sources"]["odometry"]["received"].get<int>(), 0);

  // The classified points, in the laser frame, with the layout a costmap reads.
  const auto clouds = ReadCsv(dir / "peer" / "points.csv");
  ASSERT_GT(clouds.size(), static_cast<size_t>(8 * kRateHz));
  int with_points = 0;
  for (size_t i = 1; i < clouds.size(); ++i) {
    EXPECT_EQ(clouds[i][3], "laser");
    EXPECT_EQ(clouds[i][6], "16") << "point_step";
    std::string fields = clouds[i][10];
    for (size_t k = 11; k + 1 < clouds[i].size(); ++k) fields.append(",").append(clouds[i][k]);
    EXPECT_EQ(fields, "x:0:7:1;y:4:7:1;z:8:7:1;class:12:2:1;camera:13:2:1");
    with_points += std::stoi(clouds[i][5]) > 100;  // the cube's and the tape's pixels
  }
  EXPECT_GT(with_points, 3 * kRateHz);
  EXPECT_EQ(test::Shell("tail -n 1 " + (dir / "peer" / "points.csv").string()).output,
            "# invalid_clouds 0\n");
  fs::remove_all(dir);
}

TEST(Ros2BusTest, AFrameIdOtherThanTheConfiguredOneIsAClearError) {
  const fs::path dir = TempDir("frame");
  const std::string robot = "--config config/robots/ros2.yaml --set ros2.domain_id=24";
  const std::string body =
      Env() + kTofguard + " sim --publish " + robot + " --wait 0 > /dev/null 2>&1 & SIM=$!; " +
      kTofguard + " run " + robot +
      " --set ros2.laser_frame_id=base_scan --set ros2.connect_timeout_s=3 --cycles 5 "
      "--no-status; echo run $?; kill $SIM; wait";
  // In a subshell, so that the run's messages are captured too.
  const test::Result r = test::Shell(std::string("(").append(body).append(")"));
  EXPECT_NE(r.output.find("run 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ros2.yaml: ros2: laser (rt/scan): scan frame_id 'laser', configured "
                          "'base_scan'"),
            std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

// A recording of the ROS 2 robot, made in process (preset A: no random sampling, so that the
// result depends on the frames alone), and the peer's command line for it.
fs::path Record(const fs::path& dir) {
  const fs::path rec = dir / "rec";
  const test::Result r = test::Shell(
      Env() + kTofguard +
      " run --config config/robots/ros2.yaml --set ros2.enabled=false --preset A --cycles 12 "
      "--no-status --record " +
      rec.string());
  EXPECT_EQ(r.status, 0) << r.output;
  return rec;
}

// `run` on the bus with the recording's floor models, in the background until SIGINT.
std::string BusRun(const std::string& domain, const fs::path& rec, const fs::path& dir,
                   const std::string& extra = "") {
  return kTofguard +
         " run --config config/robots/ros2.yaml --preset A --set ros2.domain_id=" + domain +
         " --set floor_calibration.file=" + (rec / "floor_models.yaml").string() + " " + extra +
         " --cycles 100000 --no-status --scan-csv " + (dir / "bus.csv").string() + " --json " +
         (dir / "run.json").string() + " > " + (dir / "run.log").string() + " 2>&1 & RUN=$!; ";
}

TEST(Ros2BusTest, FramesPublishedByAFastDdsNodeGiveTheReplaysScans) {
  const fs::path dir = TempDir("replay");
  const fs::path rec = Record(dir);
  ASSERT_EQ(test::Shell(Env() + kTofguard + " run --replay " + rec.string() +
                        " --no-status --scan-csv " + (dir / "replay.csv").string())
                .status,
            0);
  // Each set is published once; the peer waits for three scans of it (a cycle may pair the
  // new laser scan with the cameras' previous frames), and the last one is the set's.
  const std::string d = "22";
  const test::Result r =
      test::Shell(Env() + BusRun(d, rec, dir, "--set engine.max_age_s=2") + kPeer + " --domain " +
                  d + " --out " + (dir / "peer").string() + " publish --recording " + rec.string() +
                  " --repeat 3; echo peer $?; kill -INT $RUN; wait $RUN; echo run $?");
  ASSERT_NE(r.output.find("peer 0"), std::string::npos) << r.output;
  ASSERT_NE(r.output.find("run 0"), std::string::npos) << r.output;

  std::map<int64_t, std::vector<std::string>> last;  // the last scan of each laser stamp
  for (const auto& [stamp, ranges] : ScansByStamp(dir / "bus.csv")) last[stamp] = ranges;
  const auto replay = ReadCsv(dir / "replay.csv");
  const auto published = ReadCsv(dir / "peer" / "published.csv");
  ASSERT_EQ(published.size(), 13u);
  ASSERT_EQ(replay.size(), 13u);
  for (size_t k = 1; k < published.size(); ++k) {
    const int64_t stamp = std::stoll(published[k][1]) * 1000000000 + std::stoll(published[k][2]);
    ASSERT_TRUE(last.count(stamp)) << "set " << k - 1;
    EXPECT_EQ(last[stamp], std::vector<std::string>(replay[k].begin() + 2, replay[k].end()))
        << "set " << k - 1 << ": the bus and the replay differ";
  }
  fs::remove_all(dir);
}

TEST(Ros2BusTest, BadMessagesFromTheNetworkAreRefusedAndCounted) {
  const fs::path dir = TempDir("faults");
  const fs::path rec = Record(dir);
  const std::string d = "23";
  const std::string peer = kPeer + " --domain " + d + " --out " + (dir / "peer").string() +
                           " publish --recording " + rec.string();
  const std::string rss = "grep VmRSS /proc/$RUN/status | tr -s ' ' | cut -d' ' -f2";
  // max_age 2 s: long enough for each new peer to discover tofguard's scan (up to ~1 s) and see
  // its set answered.
  std::string script = Env() + BusRun(d, rec, dir, "--set engine.max_age_s=2") + peer +
                       " --repeat 1 > /dev/null || echo peer failed first; " +
                       "echo rss_before $(" + rss + "); ";
  for (const char* fault : {"wrong_encoding", "size_mismatch", "truncated", "nan_flood",
                            "inf_flood", "future_stamp", "frame_id", "big_endian", "burst"}) {
    script +=
        peer + " --repeat 0 --fault " + fault + " > /dev/null || echo peer failed " + fault + "; ";
  }
  // Good sets at the rate again (the sources, stale after the faults, need recovery_frames new
  // ones in a row), then a second to use them.
  script += peer + " --repeat 0 > /dev/null || echo peer failed good; sleep 1; echo rss_after $(" +
            rss + "); kill -INT $RUN; wait $RUN; echo run $?";
  const test::Result r = test::Shell(script);
  ASSERT_NE(r.output.find("run 0"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("peer failed"), std::string::npos) << r.output;

  const auto run = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  const auto& sources = run["ros2_sources"];
  for (const char* camera : {"camera left", "camera right"}) {
    const auto& refused = sources[camera]["refused"];
    EXPECT_GT(refused["encoding"].get<int>(), 0) << camera;
    EXPECT_GT(refused["size"].get<int>(), 0) << camera << ": size_mismatch and truncated";
    EXPECT_GT(refused["frame_id"].get<int>(), 0) << camera;
    EXPECT_GT(refused["future"].get<int>(), 0) << camera;
    EXPECT_GT(sources[camera]["superseded"].get<int>(), 0) << camera << ": the burst";
  }
  EXPECT_GT(run["input_faults"]["invalid_flood"].get<int>(), 0);
  EXPECT_GT(sources["laser"]["refused"]["future"].get<int>(), 0);
  EXPECT_GT(run["stop_scans"].get<int>(), 0);
  // After the faults good frames are used again: scans stamped with the last good sets' laser
  // stamps, not blocked (a source stuck on a future stamp never gave them).
  const auto scans = ScansByStamp(dir / "bus.csv");
  const auto published = ReadCsv(dir / "peer" / "published.csv");
  ASSERT_EQ(published.size(), 13u);
  const int64_t last_set = std::stoll(published[12][1]) * 1000000000 + std::stoll(published[12][2]);
  EXPECT_GT(scans.count(last_set), 0u) << "the last good set's scan is not used";
  // Memory stays bounded through the burst and the floods.
  const auto number_after = [&](const std::string& key) {
    const size_t at = r.output.find(key);
    return at == std::string::npos ? 0.0 : std::stod(r.output.substr(at + key.size()));
  };
  const double before = number_after("rss_before ");
  const double after = number_after("rss_after ");
  ASSERT_GT(before, 0.0) << r.output;
  EXPECT_LT(after, before * 1.2 + 8192) << "kB";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tofguard
