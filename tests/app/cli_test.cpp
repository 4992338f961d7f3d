// The command line as a user meets it: exit status 2 and one message for bad input.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/shipped_config.h"
#include "core/yaml_reader.h"
#include "tests/shell_result.h"

namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;
using tofguard::test::Result;
using tofguard::test::Tofguard;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tofguard_cli_test_" + std::to_string(getpid()) + "_" + name))
      .string();
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A value that turns a fail-safe off is allowed, but said at start and in the JSON.
TEST(CliTest, ASettingThatTurnsAFailSafeOffIsWarnedAbout) {
  const std::string json = TempPath("unsafe.json");
  const Result r = Tofguard("run --cycles 2 --set engine.degraded_speed_factor=1 --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: fail-safe off: engine.degraded_speed_factor 1"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  ASSERT_EQ(j["fail_safes_off"].size(), 1u);
  const Result safe = Tofguard("run --cycles 2");
  EXPECT_THAT(safe.output, ::testing::Not(HasSubstr("fail-safe off")));
  std::filesystem::remove(json);
}

TEST(CliTest, NumbersInAConfigAreDecimal) {
  const Result r = Tofguard("run --cycles 1 --set rate_hz=0xA");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("rate_hz: expected a number, got '0xA'"));
}

// A full disk under the scan CSV: the cycles ran, so the summary and the JSON still come, then
// the CSV's error, and the exit status says the output is incomplete.
TEST(CliTest, AScanCsvOnAFullDiskStillGivesTheSummaryAndTheJson) {
  const std::string json = TempPath("full_disk.json");
  const Result r = Tofguard("run --cycles 3 --scan-csv /dev/full --json " + json);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("detection vs ground truth"));
  EXPECT_THAT(r.output, HasSubstr("SCAN CSV INCOMPLETE: /dev/full: write failed"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["cycles"], 3);
  EXPECT_EQ(j["scan_csv_error"], "/dev/full: write failed");
  std::filesystem::remove(json);
}

// A signal during the start-up (here a floor calibration of 1000 frames, 2 s or more) ends the
// run before its first cycle with the summary, as one during the run does. The signal is sent
// once /proc shows the process catching it (its handler is installed first thing). SIGINT comes
// to a background job of sh inherited as ignored; the run catches it all the same.
TEST(CliTest, ASignalDuringTheStartUpEndsTheRunWithItsSummary) {
  for (const auto& [signal, mask] : {std::pair{"INT", "2"}, std::pair{"TERM", "0x4000"}}) {
    const Result r = tofguard::test::Shell(
        std::string("(exec ") + TOFGUARD_BINARY +
        " run --cycles 20 --set floor_calibration.frames=1000) & pid=$!; "
        "for i in $(seq 1 500); do "
        "m=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status 2>/dev/null); "
        "[ -n \"$m\" ] && [ $((0x$m & " +
        mask + ")) -ne 0 ] && break; sleep 0.01; done; kill -" + signal + " $pid; wait $pid");
    EXPECT_EQ(r.status, 0) << signal << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("stopped early by SIG" + std::string(signal))) << r.output;
    EXPECT_THAT(r.output, HasSubstr("cycles 0 ")) << r.output;
  }
}

TEST(CliTest, RunWritesTheSummaryJsonAndTheScanCsv) {
  const std::string json = TempPath("summary.json");
  const std::string csv = TempPath("scans.csv");
  const Result r = Tofguard("run --cycles 20 --json " + json + " --scan-csv " + csv);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("detection vs ground truth"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["cycles"], 20);
  EXPECT_EQ(j["dropped"], 0);
  for (const char* key : {"rate_hz", "latency_ms", "detection", "max_speed_mps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["max_speed_mps"].get<double>(), 0.0);
  for (const char* key : {"p50", "p99"}) EXPECT_TRUE(j["latency_ms"].contains(key));
  for (const char* key : {"hit", "missed", "false_obstacle", "mean_error_m"}) {
    EXPECT_TRUE(j["detection"].contains(key)) << key;
  }
  std::istringstream rows(ReadFile(csv));
  std::string line;
  int lines = 0;
  while (std::getline(rows, line)) {
    ++lines;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 2 + 361 - 1) << "line " << lines;
  }
  EXPECT_EQ(lines, 21) << "header plus one row per cycle";
  std::filesystem::remove(json);
  std::filesystem::remove(csv);
}

// --scan-csv -: clean CSV on standard output, the summary on standard error, no file "-".
TEST(CliTest, AScanCsvToStandardOutputLeavesTheSummaryOnStandardError) {
  const std::string dir = TempPath("dash_dir");
  std::filesystem::create_directory(dir);
  const std::string err = TempPath("dash_err.txt");
  const Result r = tofguard::test::Shell("(cd " + dir + " && " + TOFGUARD_BINARY +
                                         " run --cycles 3 --scan-csv - 2>" + err + ")");
  ASSERT_EQ(r.status, 0) << r.output << ReadFile(err);
  std::istringstream rows(r.output);
  std::string line;
  int lines = 0;
  while (std::getline(rows, line)) {
    ++lines;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 2 + 361 - 1) << "line " << lines;
  }
  EXPECT_EQ(lines, 4) << "header plus one row per cycle";
  EXPECT_THAT(ReadFile(err), HasSubstr("detection vs ground truth"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/-"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove(err);
}

// Every --json is checked when the command line is read, before any work: a directory, or a
// file in a directory that is not there.
TEST(CliTest, AJsonPathThatCannotBeWrittenIsRefusedUpFront) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string missing = TempPath("no_such_dir") + "/out.json";
  for (const std::string command :
       {"run --cycles 100000", "bench", "evaluate", "soak --seconds 60", "drive --matrix"}) {
    const Result in_dir = Tofguard(command + " --json " + dir);
    EXPECT_EQ(in_dir.status, 2) << command << ": " << in_dir.output;
    EXPECT_THAT(in_dir.output, HasSubstr("tofguard: --json: " + dir + ": is a directory"))
        << command;
    const Result not_there = Tofguard(command + " --json " + missing);
    EXPECT_EQ(not_there.status, 2) << command << ": " << not_there.output;
    EXPECT_THAT(not_there.output,
                HasSubstr("--json: " + missing + ": cannot write: No such file or directory"))
        << command;
  }
  EXPECT_THAT(Tofguard("run --scan-csv " + dir).output, HasSubstr("--scan-csv: " + dir));
  EXPECT_THAT(Tofguard("calibrate-floor --out " + missing).output,
              HasSubstr("--out: " + missing + ": cannot write"));
}

// A run in which every scan stopped the robot (interfering free-running cameras are refused)
// reports 0 as its speed, in the summary and the JSON, never the speed eq. 4.1 would allow.
TEST(CliTest, ARunWhoseEveryScanStoppedReportsSpeedZero) {
  const std::string json = TempPath("stopped.json");
  const Result r =
      Tofguard("run --cycles 5 --no-status --set trigger.mode=free_running --json " + json);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("max safe speed 0.000 m/s (the lowest commanded; 5 of 5 scans "
                                  "stopped, 100.0 %)"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  EXPECT_EQ(j["max_speed_mps"].get<double>(), 0.0);
  EXPECT_EQ(j["stop_scans"], 5);
  EXPECT_EQ(j["stop_scan_share"].get<double>(), 1.0);
  std::filesystem::remove(json);
}

// A robot whose sensors are ROS 2 topics is never silently simulated: a floor model from a
// simulated floor, or a snapshot of a simulated scene, would pass for the real robot's.
TEST(CliTest, VerbsThatSimulateRefuseARobotOnRos2) {
  const std::string robot = std::string(TOFGUARD_SOURCE_DIR) + "/config/robots/ros2.yaml";
  const std::string model = TempPath("ros2_model.yaml");
  for (const std::string& verb :
       {"calibrate-floor --out " + model,
        "evaluate --scene-dir " + std::string(TOFGUARD_SOURCE_DIR) +
            "/config/scenes --scenes cube --cycles 1",
        std::string("soak --seconds 1"), std::string("bench --seconds 0.1 --repeats 1")}) {
    const Result r = Tofguard(verb + " --config " + robot);
    EXPECT_EQ(r.status, 2) << verb << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(robot + ": ros2.enabled: this robot's sensors are ROS 2 "
                                            "topics, so this command cannot simulate it"))
        << verb;
  }
  EXPECT_FALSE(std::filesystem::exists(model));
  const Result simulated = Tofguard("calibrate-floor --out " + model + " --config " + robot +
                                    " --set ros2.enabled=false");
  EXPECT_EQ(simulated.status, 0) << simulated.output;
  std::filesystem::remove(model);
}

TEST(CliTest, UnknownConfigKeyExitsWith2NamingFileLineAndKey) {
  const std::string path = WriteFile("bad_key.yaml", "rate_hz: 10\nrate_hzz: 12\n");
  const Result r = Tofguard("run --cycles 1 --config " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr(path + ":2: rate_hzz: unknown key"));
  std::filesystem::remove(path);
}

TEST(CliTest, WrongTypeInSceneExitsWith2) {
  const std::string path = WriteFile("bad_scene.yaml",
                                     "name: s\nboxes:\n  - {x_m: near, y_m: 0, size_x_m: 0.1, "
                                     "size_y_m: 0.1, height_m: 0.1, reflectivity: 0.5}\n");
  const Result r = Tofguard("run --cycles 1 --scene " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr(path + ":3"));
  EXPECT_THAT(r.output, HasSubstr("x_m"));
  std::filesystem::remove(path);
}

// A file of nothing but comments is a mistake (a truncated copy, the wrong file), not a scene of
// bare floor or a preset that changes nothing.
TEST(CliTest, AnEmptySceneOrPresetFileIsRefusedNamingIt) {
  const std::string path = WriteFile("empty.yaml", "# to be written\n");
  const Result scene = Tofguard("run --cycles 1 --scene " + path);
  EXPECT_EQ(scene.status, 2) << scene.output;
  EXPECT_THAT(scene.output, HasSubstr("scene file " + path + " is empty"));
  const Result preset = Tofguard("run --cycles 1 --preset " + path);
  EXPECT_EQ(preset.status, 2) << preset.output;
  EXPECT_THAT(preset.output, HasSubstr("preset file " + path + " is empty"));
  std::filesystem::remove(path);
}

// A preset named in a file is reported at its line, as every other key of the file.
TEST(CliTest, AnUnknownPresetInAConfigFileNamesTheFileAndLine) {
  const std::string robot = WriteFile("preset_z.yaml", "rate_hz: 10\npreset: Z\n");
  const Result r = Tofguard("run --cycles 1 --config " + robot);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(robot + ":2: preset: preset 'Z' is not known"));
  const std::string preset = WriteFile("base_q.yaml", "description: d\nbase: Q\n");
  const Result base = Tofguard("run --cycles 1 --preset " + preset);
  EXPECT_EQ(base.status, 2) << base.output;
  EXPECT_THAT(base.output, HasSubstr(preset + ":2: base: preset 'Q' is not known"));
  std::filesystem::remove(robot);
  std::filesystem::remove(preset);
}

TEST(CliTest, MissingFileExitsWith2) {
  const Result r = Tofguard("run --config /nonexistent/robot.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/robot.yaml"));
}

TEST(CliTest, ImpossibleValueExitsWith2) {
  const std::string path = WriteFile("bad_value.yaml", "rate_hz: -3\n");
  const Result r = Tofguard("run --cycles 1 --config " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.output, HasSubstr("rate_hz: value -3 is out of range"));
  std::filesystem::remove(path);
}

TEST(CliTest, PrintConfigShowsTheEffectiveOptionsWithSet) {
  const Result r = Tofguard("run --print-config --set floor.threshold=0.06");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output,
              ContainsRegex("  floor:\n    method: slope  #[^\n]*\n    threshold: 0.06  #"));
  EXPECT_THAT(r.output, HasSubstr("integration_us: 450"));
  EXPECT_EQ(Tofguard("run --print-config --set floor.treshold=0.05").status, 2);
}

TEST(CliTest, CalibrateFloorWritesAModelThatRunLoadsAndAMismatchIsRefused) {
  const std::string model = TempPath("floor_model.yaml");
  const Result made = Tofguard("calibrate-floor --out " + model);
  ASSERT_EQ(made.status, 0) << made.output;
  EXPECT_THAT(made.output, HasSubstr("camera left: 15 frames, 0 of 3072 pixels never valid"));
  const Result used = Tofguard("run --cycles 3 --no-status --set floor_calibration.file=" + model);
  EXPECT_EQ(used.status, 0) << used.output;
  EXPECT_THAT(used.output, HasSubstr("(floor model: " + model + ")"));
  const Result refused = Tofguard("run --cycles 3 --set floor_calibration.file=" + model +
                                  " --set cameras[0].mount.pitch_deg=40");
  EXPECT_EQ(refused.status, 2);
  EXPECT_THAT(refused.output, HasSubstr("mount pitch 45 deg in the model, 40 deg configured"));
  // Set B's 1500 us is not the 450 us the model was made at.
  const Result preset = Tofguard("run --cycles 3 --preset B --set floor_calibration.file=" + model);
  EXPECT_EQ(preset.status, 2);
  EXPECT_THAT(preset.output, HasSubstr("integration time 450 us in the model, 1500 us"));
  std::filesystem::remove(model);
}

// The cube and the tape in view are no floor: refused with the numbers, nothing written, unless
// asked; a named scene is calibrated on its free floor, as the default is.
TEST(CliTest, CalibrateFloorRefusesAFloorWithObjectsOnIt) {
  const std::string model = TempPath("objects.yaml");
  const std::string scene = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/default.yaml";
  const Result refused =
      Tofguard("calibrate-floor --out " + model + " --scene " + scene + " --with-objects");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("REFUSED, the floor in view is not free and flat"));
  EXPECT_THAT(refused.output,
              ContainsRegex("left: floor plane residual RMS [0-9.]+ mm, valid "
                            "pixels [0-9.]+ %.*: residual RMS [0-9.]+ mm > 10.0 mm"));
  EXPECT_FALSE(std::filesystem::exists(model));
  const Result anyway = Tofguard("calibrate-floor --out " + model + " --scene " + scene +
                                 " --with-objects --accept-anyway");
  EXPECT_EQ(anyway.status, 0) << anyway.output;
  EXPECT_THAT(anyway.output, HasSubstr("failed the floor check, accepted anyway"));
  EXPECT_TRUE(std::filesystem::exists(model));
  const Result free = Tofguard("calibrate-floor --out " + model + " --scene " + scene);
  EXPECT_EQ(free.status, 0) << free.output;
  EXPECT_THAT(free.output, HasSubstr("free floor of default"));
  EXPECT_THAT(free.output, ContainsRegex("right: floor plane residual RMS [0-9.]+ mm.*: pass"));
  std::filesystem::remove(model);
}

// slope's amplitude correction needs the card's amplitude slope in the floor model: without it
// the step is off, and the run says so at the start, in the summary and in the JSON.
TEST(CliTest, ARunSaysWhichFloorModelFeaturesItCannotUse) {
  const std::string json = TempPath("features.json");
  const Result r = Tofguard("run --preset slope --cycles 2 --no-status --json " + json +
                            " --set floor_calibration.card_reflectivity=0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: camera left: floor.amplitude_correction_below / "
                                  "_above is off: it needs the model's amplitudes and amplitude "
                                  "slope"));
  EXPECT_THAT(r.output, HasSubstr("left: projection.range_correction_above in use"));
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["floor_features"].size(), 6u);  // three per camera
  EXPECT_EQ(j["floor_features"][0]["option"], "floor.amplitude_correction_below / _above");
  EXPECT_EQ(j["floor_features"][0]["available"], false);
  EXPECT_EQ(j["floor_features"][1]["available"], true);
  const Result a = Tofguard("run --preset A --cycles 2 --no-status");
  EXPECT_THAT(a.output, Not(HasSubstr("in use"))) << "set A asks for none";
}

TEST(CliTest, PresetSelectsTheThesisSet) {
  const Result r = Tofguard("run --print-config --preset B");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("preset: B"));
  EXPECT_THAT(r.output, HasSubstr("integration_us: 1500"));
  EXPECT_THAT(r.output,
              ContainsRegex("  floor:\n    method: calibrated  #[^\n]*\n    threshold: 0.03  #"));
  const Result unknown = Tofguard("run --preset Q");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_THAT(unknown.output, HasSubstr("preset 'Q' is not known"));
}

TEST(CliTest, VersionNamesTheReleaseTheCommitAndTheBuildType) {
  const Result r = Tofguard("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, ContainsRegex("^tofguard " TOFGUARD_PROJECT_VERSION
                                      " \\(commit [0-9a-z-]+, [A-Za-z ]+\\)\n$"));
}

TEST(CliTest, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  const Result r = Tofguard("frobnicate --cycles 3");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("tofguard: unknown command 'frobnicate'; commands: run, bench, "
                                  "calibrate-floor"));
  EXPECT_THAT(r.output, HasSubstr("soak"));
}

TEST(CliTest, NoCommandPrintsTheUsage) {
  const Result r = Tofguard("");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("Usage: "));
  EXPECT_THAT(r.output, HasSubstr("evaluate"));
}

// One message for a number that is none, naming the option, for every numeric option.
TEST(CliTest, AValueThatIsNoNumberIsNamedWithItsOption) {
  for (const auto& [args, message] :
       {std::pair{"run --cycles abc", "--cycles: 'abc' is not a whole number"},
        std::pair{"run --cycles -3", "--cycles: '-3' is negative"},
        std::pair{"evaluate --threads 1.5", "--threads: '1.5' is not a whole number"},
        std::pair{"bench --seconds 1x", "--seconds: '1x' is not a number"},
        std::pair{"soak --seed many", "--seed: 'many' is not a whole number"}}) {
    const Result r = Tofguard(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
  }
  EXPECT_THAT(Tofguard("run --cycles abc").output, HasSubstr("Run 'tofguard run --help'"));
}

// Metavariables and defaults in words, not CLI11's type names, ranges and flag defaults.
TEST(CliTest, HelpShowsMetavariablesAndDefaultsInWords) {
  for (const char* command :
       {"run", "bench", "calibrate-floor", "evaluate", "import", "drive", "sim", "soak"}) {
    const Result r = Tofguard(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command << ": " << r.output;
    for (const char* noise : {"UINT", "TEXT", "FLOAT", "{false}", "{true}", "in [", "INT"}) {
      EXPECT_THAT(r.output, Not(HasSubstr(noise))) << command << ": " << r.output;
    }
  }
  const std::string run = Tofguard("run --help").output;
  EXPECT_THAT(run, ContainsRegex("--cycles N +Number of cycles to run [^\n]*\\(default 300\\)"));
  EXPECT_THAT(run, ContainsRegex("--config FILE +Robot config"));
  EXPECT_THAT(run, ContainsRegex("--json FILE +Write"));
  EXPECT_THAT(run, ContainsRegex("--set KEY=VALUE \\.\\.\\. +Override"));
  EXPECT_THAT(Tofguard("evaluate --help").output, ContainsRegex("\n  --no-matrix +Skip"));
  EXPECT_THAT(Tofguard("bench --help").output, ContainsRegex("WxH \\.\\.\\. +Sensor sizes"));
}

// A repeated option is singular on every command, --preset A B or --preset A --preset B, as
// run's --preset A; the old plural still works and is not shown.
TEST(CliTest, RepeatedOptionsHaveTheSingularNameAndThePluralStillWorks) {
  const std::string json = TempPath("presets.json");
  // Singular with two values; the plurals, with the singular repeated after.
  for (const std::string args :
       {"--preset A B --scene cube", "--presets A --preset B --scenes cube"}) {
    const Result r =
        Tofguard("evaluate --scene-dir " + std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes " +
                 args + " --cycles 1 --no-height-check --json " + json);
    ASSERT_EQ(r.status, 0) << args << ": " << r.output;
    const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
    ASSERT_EQ(j["results"].size(), 2u) << args;
    EXPECT_EQ(j["results"][0]["preset"], "A");
    EXPECT_EQ(j["results"][1]["preset"], "B");
  }
  std::filesystem::remove(json);
  const std::string evaluate = Tofguard("evaluate --help").output;
  const std::string bench = Tofguard("bench --help").output;
  EXPECT_THAT(evaluate, HasSubstr("--preset NAME ..."));
  EXPECT_THAT(evaluate, HasSubstr("--scene NAME ..."));
  EXPECT_THAT(bench, HasSubstr("--preset NAME ..."));
  EXPECT_THAT(bench, HasSubstr("--size WxH ..."));
  for (const std::string& help : {evaluate, bench}) {
    for (const char* plural : {"--presets", "--scenes", "--sizes"}) {
      EXPECT_THAT(help, Not(HasSubstr(plural)));
    }
  }
}

TEST(ShippedConfigTest, NoShippedDirectoryNamesTheDirectoriesTriedAndTheOption) {
  try {
    tofguard::app::FindShippedConfigDir("no_such_data", "--scene-dir");
    FAIL() << "no exception";
  } catch (const tofguard::ConfigError& e) {
    EXPECT_THAT(e.what(), ContainsRegex("^cannot find config/no_such_data: tried "
                                        "config/no_such_data, /[^ ]*/config/no_such_data, "
                                        "/[^ ]*/share/tofguard/config/no_such_data; give "
                                        "--scene-dir DIR$"));
  }
}

// The shipped scenes are found from any working directory: beside the executable's directory
// (the build directory in the repository).
TEST(CliTest, EvaluateFindsTheShippedScenesFromAnotherDirectory) {
  const Result r = tofguard::test::Shell("cd / && " + std::string(TOFGUARD_BINARY) +
                                         " evaluate --scene cube --preset A --cycles 1 "
                                         "--no-height-check 2>&1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("| cube | A |"));
}

// A real-time run says what runs when it starts, and its summary does not say it again; a fast
// run says it in its summary.
TEST(CliTest, ARealTimeRunPrintsItsHeaderAtTheStart) {
  const auto headers = [](const std::string& output) {
    size_t n = 0;
    for (size_t at = output.find("tofguard run: "); at != std::string::npos;
         at = output.find("tofguard run: ", at + 1)) {
      ++n;
    }
    return n;
  };
  const Result realtime = Tofguard("run --realtime --cycles 2");
  ASSERT_EQ(realtime.status, 0) << realtime.output;
  EXPECT_EQ(headers(realtime.output), 1u) << "said once, at the start\n" << realtime.output;
  EXPECT_THAT(realtime.output, ContainsRegex("^tofguard run: default \\([^\n]*real-time\n"));
  const Result fast = Tofguard("run --cycles 2");
  EXPECT_EQ(headers(fast.output), 1u) << fast.output;
}

TEST(CliTest, BadArgumentExitsWith2) {
  EXPECT_EQ(Tofguard("run --cycles many").status, 2);
  EXPECT_EQ(Tofguard("run --no-such-flag").status, 2);
  EXPECT_EQ(Tofguard("").status, 2);
  EXPECT_EQ(Tofguard("--help").status, 0);
}

}  // namespace
