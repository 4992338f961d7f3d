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
#include <set>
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

int64_t StampNs(const std::vector<std::string>& row, size_t sec_column) {
  return std::stoll(row[sec_column]) * 1000000000 + std::stoll(row[sec_column + 1]);
}

// The diagnostics the Fast DDS node recorded, one JSON object per DiagnosticArray.
std::vector<nlohmann::json> ReadDiagnostics(const fs::path& jsonl) {
  std::vector<nlohmann::json> arrays;
  std::ifstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) arrays.push_back(nlohmann::json::parse(line));
  return arrays;
}

// The status named `name` in one DiagnosticArray, or null.
const nlohmann::json* Status(const nlohmann::json& array, const std::string& name) {
  for (const auto& s : array["status"]) {
    if (s["name"] == name) return &s;
  }
  return nullptr;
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
  const auto run = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  const int64_t kill_ns = std::stoll(test::Shell("cat " + (dir / "kill_ns").string()).output);
  const int64_t restart_ns = std::stoll(test::Shell("cat " + (dir / "restart_ns").string()).output);
  const std::string blocked = "0.05";  // merge.laser_blocked_range_m: the laser out
  const float range_min = 0.0f, range_max = 8.0f;

  // The simulator's laser scans as the Fast DDS node saw them on the input topic.
  std::map<int64_t, std::vector<std::string>> laser_in;
  for (const auto& row : ReadCsv(dir / "peer" / "laser_in.csv")) {
    if (row[0] == "recv_ns") continue;
    EXPECT_EQ(row[3], "laser");
    laser_in[StampNs(row, 1)] = std::vector<std::string>(row.begin() + 7, row.end());
  }
  // The node matches each simulator's writer a second or two after it starts (kSettle in the
  // peer): of the 8 s of scans, it hears about 5.
  ASSERT_GT(laser_in.size(), static_cast<size_t>(3 * kRateHz));

  // Every scan the Fast DDS node received is one tofguard wrote, bit for bit, with its header;
  // each whose laser was in carries a laser scan the simulator published: its stamp, and its
  // ranges on the beams the laser alone sees (0 and 360, at -90 and +90 deg).
  const auto scans = ScansByStamp(dir / "bus.csv");
  const auto received = ReadCsv(dir / "peer" / "scan.csv");
  ASSERT_GT(received.size(), static_cast<size_t>(8 * kRateHz));
  size_t exact = 0, heard = 0;
  for (size_t i = 1; i < received.size(); ++i) {
    const auto& row = received[i];
    const int64_t stamp = StampNs(row, 1);
    EXPECT_EQ(row[3], "laser");
    EXPECT_EQ(Num(row[9]), range_min) << "range_min";
    EXPECT_EQ(Num(row[10]), range_max) << "range_max";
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
    if (ranges[0] == blocked) continue;  // the laser out: stamped at the cycle
    // While the node heard the simulator (two consecutive scans around this stamp; a new
    // simulator is discovered later by it than by tofguard), the stamp must be one it sent.
    auto next = laser_in.lower_bound(stamp);
    if (next == laser_in.begin() || next == laser_in.end()) continue;
    auto prev = std::prev(next);
    if (next->first != stamp && next->first - prev->first > 150'000'000) continue;
    ++heard;
    if (next->first != stamp) {
      ADD_FAILURE() << "scan " << i << " stamped " << stamp << ": no laser scan of that stamp";
      continue;
    }
    EXPECT_EQ(ranges[0], next->second[0]) << "scan " << i << ", beam 0";
    EXPECT_EQ(ranges[360], next->second[360]) << "scan " << i << ", beam 360";
  }
  EXPECT_EQ(exact, received.size() - 1) << "scans not in tofguard's CSV, bit for bit";
  EXPECT_GE(received.size() - 1, scans.size() * 9 / 10) << "scans lost on loopback";
  EXPECT_GT(heard, static_cast<size_t>(3 * kRateHz)) << "scans checked against the simulator's";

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
  // blocked laser reads merge.laser_blocked_range_m there), and every row well after the
  // restart.
  std::vector<std::vector<std::string>> before = {bus[0]}, after = {bus[0]};
  for (size_t i = 1; i < bus.size(); ++i) {
    const int64_t stamp = std::stoll(bus[i][1]);
    if (stamp < kill_ns - 300'000'000 && bus[i][2] != blocked) before.push_back(bus[i]);
    if (stamp > restart_ns + kRecoverNs) after.push_back(bus[i]);
  }
  ASSERT_GE(before.size(), 6u) << "rows with the laser in before the crash";
  ASSERT_GE(after.size(), 6u) << "rows well after the restart";
  int near_beams = 0, steady_beams = 0;
  for (size_t beam = 2; beam < ref[1].size(); ++beam) {
    double spread = 0.0;
    const double expected = median(ref, 1, ref.size(), beam, &spread);
    if (!(spread <= 0.03)) continue;
    // After the restart every steady beam is back where the reference has it.
    ++steady_beams;
    EXPECT_NEAR(median(after, 1, after.size(), beam, &spread), expected, 0.02)
        << "beam " << beam - 2 << " after the restart";
    if (!(expected < 1.0)) continue;
    ++near_beams;
    EXPECT_NEAR(median(before, 1, before.size(), beam, &spread), expected, 0.02)
        << "beam " << beam - 2;
  }
  EXPECT_GT(near_beams, 20);
  EXPECT_GT(steady_beams, 80);
  // ... and no beam of any scan then is blocked (the reference has nothing within 0.1 m).
  for (size_t i = 1; i < after.size(); ++i) {
    for (size_t b = 2; b < after[i].size(); ++b) {
      EXPECT_GT(Num(after[i][b]), 0.1) << "cycle " << after[i][0] << ", beam " << b - 2;
    }
  }

  // The crash: within max_age and a cycle (+ margin) of the kill every scan the Fast DDS node
  // receives is blocked, each beam the blocked placeholder within range_min/range_max, none
  // free; until the restart.
  const double stop_within_s = kMaxAgeS + 1.0 / kRateHz + kMarginS;
  int64_t first_blocked_ns = 0;
  int blocked_scans = 0;
  for (size_t i = 1; i < received.size(); ++i) {
    const int64_t recv = std::stoll(received[i][0]);
    if (recv < kill_ns || recv > restart_ns) continue;
    bool all_blocked = true;
    for (size_t b = 13; b < received[i].size(); ++b) {
      const double range = Num(received[i][b]);
      all_blocked = all_blocked && std::isfinite(range) && range >= range_min &&
                    range <= range_max && static_cast<float>(range) <= 0.05f;
    }
    if (all_blocked && first_blocked_ns == 0) first_blocked_ns = recv;
    if (recv > kill_ns + static_cast<int64_t>(stop_within_s * 1e9)) {
      EXPECT_TRUE(all_blocked) << "scan " << i << " received " << (recv - kill_ns) * 1e-9
                               << " s after the kill is not blocked";
      ++blocked_scans;
    }
  }
  ASSERT_GT(first_blocked_ns, 0) << "never blocked after the sim was killed";
  EXPECT_LT((first_blocked_ns - kill_ns) * 1e-9, stop_within_s) << "max_age + a cycle + margin";
  EXPECT_GE(blocked_scans, 2 * kRateHz);

  // The speed limit: one per scan, with the scan's header (stamp, frame), absolute (not
  // percent), the governor's speed of that cycle: the stop sent as the stop speed (not Nav2's
  // "no limit" 0) within max_age and a cycle, a speed again after the restart.
  std::multiset<int64_t> csv_stamps;
  for (const auto& [stamp, ranges] : scans) csv_stamps.insert(stamp);
  const auto limits = ReadCsv(dir / "peer" / "speed_limit.csv");
  std::multiset<int64_t> limit_stamps;
  std::multimap<int64_t, double> limit_by_stamp;
  int64_t first_stop = 0;
  double last_limit = 0.0, lowest = INFINITY;
  int stops = 0, stops_after_restart = 0;
  for (size_t i = 1; i < limits.size(); ++i) {
    const int64_t recv = std::stoll(limits[i][0]);
    const int64_t stamp = StampNs(limits[i], 1);
    const double limit = Num(limits[i][5]);
    EXPECT_EQ(limits[i][3], "laser") << "frame_id";
    limit_stamps.insert(stamp);
    EXPECT_EQ(limits[i][4], "0") << "absolute, not percent";
    EXPECT_GT(limit, 0.0) << "0 is Nav2's 'no limit'";
    limit_by_stamp.emplace(stamp, limit);
    lowest = std::min(lowest, limit);
    if (limit == 0.001) {
      ++stops;
      if (recv > kill_ns && first_stop == 0) first_stop = recv;
      if (recv > restart_ns + kRecoverNs) ++stops_after_restart;
    }
    last_limit = limit;
  }
  // Reliable: from the first the node got (a new reader matches after tofguard's first
  // cycles), every cycle's speed limit, with its scan's stamp.
  ASSERT_FALSE(limit_stamps.empty());
  csv_stamps.erase(csv_stamps.begin(), csv_stamps.lower_bound(*limit_stamps.begin()));
  EXPECT_TRUE(limit_stamps == csv_stamps)
      << limit_stamps.size() << " speed limits, " << csv_stamps.size() << " scans";
  EXPECT_GT(limit_stamps.size(), static_cast<size_t>((kRunSeconds - 2) * kRateHz));
  ASSERT_GT(first_stop, 0) << "never stopped after the sim was killed";
  EXPECT_LT((first_stop - kill_ns) * 1e-9, stop_within_s) << "max_age + a cycle + margin";
  EXPECT_EQ(stops_after_restart, 0) << "not recovered after the restart";
  EXPECT_GT(last_limit, 0.1);
  // One stop speed per stop scan (of the cycles before the node's reader matched, any may
  // have been one).
  const int unheard = static_cast<int>(scans.size() - limit_stamps.size());
  EXPECT_LE(stops, run["stop_scans"].get<int>());
  EXPECT_GE(stops + unheard, run["stop_scans"].get<int>());
  EXPECT_EQ(lowest, std::max(run["max_speed_mps"].get<double>(), 0.001)) << "the run's lowest";

  // Diagnostics at 1 Hz: the engine, both cameras, the laser and the odometry, each with a
  // level; the engine's rate, drops and latency p99, every source's counters; the cameras ok
  // before, stale or missing after the crash; the engine's speed that of the cycle's limit.
  const auto diagnostics = ReadDiagnostics(dir / "peer" / "diagnostics.jsonl");
  EXPECT_GE(diagnostics.size(), static_cast<size_t>(kRunSeconds - 2));
  int camera_ok = 0, camera_out = 0, speeds_compared = 0;
  int64_t last_recv = 0;
  for (size_t i = 0; i < diagnostics.size(); ++i) {
    const auto& array = diagnostics[i];
    const int64_t recv = array["recv_ns"].get<int64_t>();
    if (i > 0) {
      EXPECT_GT((recv - last_recv) * 1e-9, 0.8) << "diagnostics " << i;
      EXPECT_LT((recv - last_recv) * 1e-9, 1.3) << "diagnostics " << i;
    }
    last_recv = recv;
    for (const char* name : {"tofguard: engine", "tofguard: camera left", "tofguard: camera right",
                             "tofguard: laser", "tofguard: odometry"}) {
      const nlohmann::json* s = Status(array, name);
      if (s == nullptr) {
        ADD_FAILURE() << "diagnostics " << i << ": no '" << name << "'";
        continue;
      }
      const int level = (*s)["level"].get<int>();
      EXPECT_TRUE(level >= 0 && level <= 3) << name << " level " << level;
      EXPECT_FALSE((*s)["message"].get<std::string>().empty()) << name;
      const auto& values = (*s)["values"];
      if (std::string(name) == "tofguard: engine") {
        for (const char* key : {"rate_hz", "cycles", "dropped", "latency_p99_s", "max_speed_mps"})
          EXPECT_TRUE(values.contains(key)) << "engine: no " << key;
        if (values["rate_hz"] != "none") {  // the first has no rate yet
          const double rate = std::stod(values["rate_hz"].get<std::string>());
          EXPECT_GT(rate, kRateHz * 0.7) << "diagnostics " << i;
          EXPECT_LT(rate, kRateHz * 1.3) << "diagnostics " << i;
        }
        const double p99 = std::stod(values["latency_p99_s"].get<std::string>());
        EXPECT_TRUE(p99 > 0.0 && p99 < 1.0) << "latency_p99_s " << p99;
        // The array is stamped when it was made (ROS 2's diagnostics convention), not with a
        // sensor's time: at most a little before it was received.
        const int64_t made =
            array["stamp_sec"].get<int64_t>() * 1000000000 + array["stamp_nanosec"].get<int64_t>();
        EXPECT_LE(made, array["recv_ns"].get<int64_t>() + 5'000'000) << "diagnostics " << i;
        EXPECT_GT(made, array["recv_ns"].get<int64_t>() - 200'000'000) << "diagnostics " << i;
        // The speed limit published with that cycle's scan (scan_stamp_ns) is this speed.
        const double speed = std::stod(values["max_speed_mps"].get<std::string>());
        ASSERT_TRUE(values.contains("scan_stamp_ns"));
        const int64_t stamp = std::stoll(values["scan_stamp_ns"].get<std::string>());
        auto [first, last] = limit_by_stamp.equal_range(stamp);
        if (first == last) continue;
        bool match = false;
        for (auto it = first; it != last; ++it) {
          match = match || std::abs(it->second - std::max(speed, 0.001)) <= 0.0005;
        }
        EXPECT_TRUE(match) << "diagnostics " << i << ": engine speed " << speed << ", speed limit "
                           << first->second;
        ++speeds_compared;
      } else {
        for (const char* key : {"received", "superseded", "age_s"})
          EXPECT_TRUE(values.contains(key)) << name << ": no " << key;
      }
      if (std::string(name) == "tofguard: camera left") {
        if (level == 0 && (*s)["message"] == "ok") ++camera_ok;
        if (level == 3) ++camera_out;
      }
    }
  }
  EXPECT_GE(speeds_compared, kRunSeconds - 3);
  EXPECT_GE(camera_ok, 4);
  EXPECT_GE(camera_out, 1);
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
  // The cameras must connect first; a simulator under the sanitizers on a loaded machine takes
  // seconds to send its first frames. The wrong frame_id itself is waited out in full.
#ifdef TOFGUARD_SANITIZED
  const std::string connect = "20";
#else
  const std::string connect = "3";
#endif
  const std::string body =
      Env() + kTofguard + " sim --publish " + robot + " --wait 0 > /dev/null 2>&1 & SIM=$!; " +
      kTofguard + " run " + robot +
      " --set ros2.laser_frame_id=base_scan --set ros2.connect_timeout_s=" + connect +
      " --cycles 5 --no-status; echo run $?; kill $SIM; wait";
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
fs::path Record(const fs::path& dir, const std::string& extra = "") {
  const fs::path rec = dir / "rec";
  const test::Result r = test::Shell(
      Env() + kTofguard +
      " run --config config/robots/ros2.yaml --set ros2.enabled=false --preset A --cycles 12 "
      "--no-status --record " +
      rec.string() + " " + extra);
  EXPECT_EQ(r.status, 0) << r.output;
  return rec;
}

// `run` on the bus with the recording's floor models (if it has any), in the background until
// SIGINT.
std::string BusRun(const std::string& domain, const fs::path& rec, const fs::path& dir,
                   const std::string& extra = "") {
  return kTofguard +
         " run --config config/robots/ros2.yaml --preset A --set ros2.domain_id=" + domain +
         (fs::exists(rec / "floor_models.yaml")
              ? " --set floor_calibration.file=" + (rec / "floor_models.yaml").string()
              : std::string()) +
         " " + extra + " --cycles 100000 --no-status --scan-csv " + (dir / "bus.csv").string() +
         " --json " + (dir / "run.json").string() + " > " + (dir / "run.log").string() +
         " 2>&1 & RUN=$!; ";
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

// Beams of the laser the cameras do not see (-89, -88, +88, +89 deg), set to REP 117's -inf
// ("too near to measure") and +inf ("nothing within range") in every scan the peer publishes.
constexpr int kMinusInfBeams[] = {2, 358};
constexpr int kPlusInfBeams[] = {4, 356};

TEST(Ros2BusTest, SixteenBitImagesALensDistortionAndInfiniteBeamsDecodeAsExpected) {
  const fs::path dir = TempDir("encodings");
  // The simple floor test, which needs no floor model: a model made without the lens
  // distortion below would not fit a camera with it.
  const std::string floor = "--set processing.floor.method=simple";
  const fs::path rec = Record(dir, floor);
  // The replay with the distortion the peer's CameraInfo gives (plumb_bob k1 k2 p1 p2 k3).
  const double kD[5] = {-0.08, 0.02, 0.001, -0.002, 0.005};
  std::string d_csv, d_set;
  for (int i = 0; i < 5; ++i) {
    static const char* const kKeys[] = {"k1", "k2", "p1", "p2", "k3"};
    char number[32];
    std::snprintf(number, sizeof number, "%.17g", kD[i]);
    d_csv += (i ? "," : "") + std::string(number);
    for (int c = 0; c < 2; ++c) {
      d_set += " --set cameras[" + std::to_string(c) + "]." + kKeys[i] + "=" + number;
    }
  }
  const test::Result replay_run =
      test::Shell(Env() + kTofguard + " run --replay " + rec.string() + " " + floor + d_set +
                  " --no-status --scan-csv " + (dir / "replay.csv").string());
  ASSERT_EQ(replay_run.status, 0) << replay_run.output;

  // Four passes over the first 4 sets: floats as recorded; floats holding what 16 bits carry
  // (mm, counts); 16UC1 mm depth with mono16 amplitude and intensity; all 16UC1.
  constexpr int kSets = 4;
  std::string laser_beams;
  for (int b : kMinusInfBeams)
    laser_beams += (laser_beams.empty() ? "" : ",") + std::to_string(b) + "=-inf";
  for (int b : kPlusInfBeams) laser_beams += "," + std::to_string(b) + "=inf";
  const std::string d = "25";
  const test::Result r = test::Shell(
      Env() + BusRun(d, rec, dir, floor + " --set engine.max_age_s=2") + kPeer + " --domain " + d +
      " --out " + (dir / "peer").string() + " publish --recording " + rec.string() + " --cycles " +
      std::to_string(kSets) + " --distortion " + d_csv + " --laser-beams " + laser_beams +
      " --passes 32FC1/32FC1/32FC1,32FC1q/32FC1q/32FC1q,16UC1/mono16/mono16,16UC1/16UC1/16UC1"
      "; echo peer $?; kill -INT $RUN; wait $RUN; echo run $?");
  ASSERT_NE(r.output.find("peer 0"), std::string::npos) << r.output;
  ASSERT_NE(r.output.find("run 0"), std::string::npos) << r.output;
  const auto run = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  for (const char* camera : {"camera left", "camera right"}) {
    for (const auto& [reason, count] : run["ros2_sources"][camera]["refused"].items()) {
      EXPECT_EQ(count.get<int>(), 0) << camera << ": refused " << reason;
    }
  }

  // tofguard's scans of each set (the last of its stamp), by pass and set.
  std::map<int64_t, std::vector<std::string>> last;
  for (const auto& [stamp, ranges] : ScansByStamp(dir / "bus.csv")) last[stamp] = ranges;
  const auto published = ReadCsv(dir / "peer" / "published.csv");
  ASSERT_EQ(published.size(), 1u + 4 * kSets);
  std::vector<std::vector<std::vector<std::string>>> scan(4);  // [pass][set]
  for (size_t i = 1; i < published.size(); ++i) {
    const int64_t stamp = StampNs(published[i], 1);
    ASSERT_TRUE(last.count(stamp)) << "pass " << published[i][3] << ", set " << published[i][0];
    scan[std::stoi(published[i][3])].push_back(last[stamp]);
  }
  const auto replay = ReadCsv(dir / "replay.csv");
  ASSERT_GT(replay.size(), static_cast<size_t>(kSets));
  int quantized_differs = 0;
  for (int k = 0; k < kSets; ++k) {
    // The distorted cameras as the replay with that distortion configured, bit for bit, but
    // for the laser's infinite beams.
    std::vector<std::string> expected(replay[k + 1].begin() + 2, replay[k + 1].end());
    for (int b : kMinusInfBeams) expected[b] = "-inf";
    for (int b : kPlusInfBeams) expected[b] = "inf";
    EXPECT_EQ(scan[0][k], expected) << "set " << k << ": the bus and the replay differ";
    // 16-bit images: the scans of their 32FC1 equivalent, bit for bit.
    EXPECT_EQ(scan[2][k], scan[1][k]) << "set " << k << ": 16UC1 depth, mono16 amplitude";
    EXPECT_EQ(scan[3][k], scan[1][k]) << "set " << k << ": 16UC1 depth and amplitude";
    quantized_differs += scan[1][k] != scan[0][k];
  }
  EXPECT_GT(quantized_differs, 0) << "millimetres and counts change nothing: not exercised";

  // On the bus (REP 117): -inf as range_min (a consumer drops what is below range_min, so
  // "too near" never reads free), +inf as +inf, no other infinity.
  const auto received = ReadCsv(dir / "peer" / "scans.csv");
  ASSERT_GE(received.size(), 1u + 4 * kSets * 3);
  for (size_t i = 1; i < received.size(); ++i) {
    const std::string& range_min = received[i][5];
    EXPECT_EQ(range_min, "0");
    const std::vector<std::string> ranges(received[i].begin() + 7, received[i].end());
    ASSERT_EQ(ranges.size(), 361u);
    for (int b : kMinusInfBeams) EXPECT_EQ(ranges[b], range_min) << "beam " << b;
    for (int b : kPlusInfBeams) EXPECT_EQ(ranges[b], "inf") << "beam " << b;
    EXPECT_EQ(std::count(ranges.begin(), ranges.end(), "-inf"), 0);
  }
  fs::remove_all(dir);
}

TEST(Ros2BusTest, BadMessagesFromTheNetworkAreRefusedAndCounted) {
  const fs::path dir = TempDir("faults");
  const fs::path rec = Record(dir);
  const std::string d = "23";
  // Each step's peer writes its stamps into a folder of its own (published.csv).
  auto peer = [&](const std::string& step) {
    return kPeer + " --domain " + d + " --out " + (dir / step).string() + " publish --recording " +
           rec.string();
  };
  const std::string rss = "grep VmRSS /proc/$RUN/status | tr -s ' ' | cut -d' ' -f2";
  // A Fast DDS node records the diagnostics throughout, at 5 Hz: each source's counters and
  // the fault of the frame it judged (age_s gives that frame's stamp), step by step.
  // max_age 2 s: long enough for each new peer to discover tofguard's scan (up to ~1 s) and see
  // its set answered.
  std::string script =
      Env() + kPeer + " --domain " + d + " --out " + (dir / "listen").string() +
      " listen --laser-in-topic '' --until-file " + (dir / "done").string() + " --timeout 120 > " +
      (dir / "listen.log").string() + " 2>&1 & " +
      BusRun(d, rec, dir, "--set engine.max_age_s=2 --set ros2.diagnostics_period_s=0.2") +
      peer("first") + " --repeat 1 > /dev/null || echo peer failed first; " + "echo rss_before $(" +
      rss + "); ";
  for (const char* fault : {"wrong_encoding", "size_mismatch", "truncated", "nan_flood",
                            "inf_flood", "future_stamp", "frame_id", "big_endian", "burst"}) {
    script += peer(fault) + " --repeat 0 --fault " + fault + " > /dev/null || echo peer failed " +
              fault + "; ";
  }
  // Good sets at the rate again (the sources, stale after the faults, need recovery_frames new
  // ones in a row), then a second to use them.
  script += peer("good") + " --repeat 0 > /dev/null || echo peer failed good; sleep 1; " +
            "echo rss_after $(" + rss + "); kill -INT $RUN; wait $RUN; echo run $?; touch " +
            (dir / "done").string() + "; wait";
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
  }
  EXPECT_GT(run["input_faults"]["invalid_flood"].get<int>(), 0);
  EXPECT_GT(sources["laser"]["refused"]["future"].get<int>(), 0);
  EXPECT_GT(run["stop_scans"].get<int>(), 0);

  // Each step's sets: stamp -> step.
  std::map<int64_t, std::string> step_of;
  std::map<std::string, std::pair<int64_t, int64_t>> step_stamps;  // first, last
  for (const char* step : {"first", "nan_flood", "inf_flood", "big_endian", "burst", "good"}) {
    const auto published = ReadCsv(dir / step / "published.csv");
    ASSERT_EQ(published.size(), 13u) << step;
    for (size_t k = 1; k < published.size(); ++k) step_of[StampNs(published[k], 1)] = step;
    step_stamps[step] = {StampNs(published[1], 1), StampNs(published[12], 1)};
  }
  const auto diagnostics = ReadDiagnostics(dir / "listen" / "diagnostics.jsonl");
  ASSERT_GT(diagnostics.size(), 20u);
  // The NaN flood and the inf flood, each on its own: a camera's diagnostics say
  // "refused: invalid_flood" of a frame (stamp = received - age_s) of that step's sets.
  std::map<std::string, int> flood_refusals;  // "step/camera"
  for (const auto& array : diagnostics) {
    const int64_t recv = array["recv_ns"].get<int64_t>();
    for (const char* camera : {"camera left", "camera right"}) {
      const nlohmann::json* s = Status(array, std::string("tofguard: ") + camera);
      ASSERT_NE(s, nullptr);
      if ((*s)["message"] != "refused: invalid_flood") continue;
      EXPECT_EQ((*s)["level"], 2) << camera << ": an error";
      const int64_t stamp =
          recv - static_cast<int64_t>(std::stod((*s)["values"]["age_s"].get<std::string>()) * 1e9);
      // The step whose sets span that stamp: from its first set (age_s has ms) to 1 s after
      // its last (the diagnostics reach this node late, never early; steps are > 1.5 s apart).
      std::string step = "other";
      for (const auto& [name, span] : step_stamps) {
        if (stamp >= span.first - 5'000'000 && stamp <= span.second + 1'000'000'000) step = name;
      }
      if (step == "other") {
        auto nearest = step_of.lower_bound(stamp);
        ADD_FAILURE() << camera << ": invalid_flood for a frame stamped " << stamp
                      << ", no step's; next set "
                      << (nearest == step_of.end() ? 0 : nearest->first - stamp) << " ns later";
      }
      ++flood_refusals[step + "/" + camera];
    }
  }
  for (const char* step : {"nan_flood", "inf_flood"}) {
    for (const char* camera : {"camera left", "camera right"}) {
      EXPECT_GT(flood_refusals[std::string(step) + "/" + camera], 0)
          << step << ", " << camera << ": no frame of it refused as invalid_flood";
    }
  }
  for (const char* step : {"first", "big_endian", "burst", "good"}) {
    for (const char* camera : {"camera left", "camera right"}) {
      EXPECT_EQ(flood_refusals[std::string(step) + "/" + camera], 0)
          << step << ", " << camera << ": good frames refused as invalid_flood";
    }
  }

  // The burst: the superseded counters grow from the last diagnostics before its first set to
  // the first after its last (the next step sends nothing for over 1.5 s); nothing else
  // supersedes there (the paced steps before it left them unchanged).
  auto counter_at = [&](const nlohmann::json& array, const std::string& source) {
    const nlohmann::json* s = Status(array, "tofguard: " + source);
    return s == nullptr ? -1 : std::stoi((*s)["values"]["superseded"].get<std::string>());
  };
  const auto [burst_first, burst_last] = step_stamps["burst"];
  const nlohmann::json* before = nullptr;
  const nlohmann::json* after = nullptr;
  for (const auto& array : diagnostics) {
    const int64_t recv = array["recv_ns"].get<int64_t>();
    if (recv < burst_first) before = &array;
    if (recv > burst_last + 400'000'000 && after == nullptr) after = &array;
  }
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  EXPECT_LT((*after)["recv_ns"].get<int64_t>(), step_stamps["good"].first) << "not the burst alone";
  // Of the 12 sets in ~140 ms, a cycle takes the newest; what arrived before it in the same
  // period is superseded. Beyond the readers' depth of 5, DDS drops the older ones before
  // tofguard takes them, uncounted: with the burst in one period, 4 are counted.
  for (const char* source : {"camera left", "camera right", "laser"}) {
    EXPECT_GE(counter_at(*after, source) - counter_at(*before, source), 4)
        << source << ": superseded by the burst of 12 sets at 10x the rate";
  }

  // After the faults good frames are used again: scans stamped with the last good sets' laser
  // stamps, not blocked (a source stuck on a future stamp never gave them).
  const auto scans = ScansByStamp(dir / "bus.csv");
  EXPECT_GT(scans.count(step_stamps["good"].second), 0u) << "the last good set's scan is not used";
  // Memory stays bounded through the burst and the floods.
  const auto number_after = [&](const std::string& key) {
    const size_t at = r.output.find(key);
    return at == std::string::npos ? 0.0 : std::stod(r.output.substr(at + key.size()));
  };
  const double before_kb = number_after("rss_before ");
  const double after_kb = number_after("rss_after ");
  ASSERT_GT(before_kb, 0.0) << r.output;
  EXPECT_LT(after_kb, before_kb * 1.2 + 8192) << "kB";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tofguard
