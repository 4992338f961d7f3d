// `tofguard evaluate`: the verdict rules, the thesis's table, a tiny run end to end.
#include "app/evaluate.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/engine.h"
#include "hw/ground_truth.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {
using namespace tofguard::engine;
using namespace tofguard::robot;
namespace {

// A run of `scans` scans with the given beam counts.
DetectionScore Score(uint64_t scans, uint64_t hazard, uint64_t hit, uint64_t false_obstacle) {
  DetectionScore s;
  s.scans = scans;
  s.hazard_beams = hazard;
  s.hit = hit;
  s.missed = hazard - hit;
  s.false_obstacle = false_obstacle;
  s.free_beams = scans * 361 - hazard;
  return s;
}

TEST(VerdictRulesTest, MostHazardBeamsHitAndFewFalseObstaclesIsDetected) {
  EXPECT_EQ(JudgeScore(Score(100, 5000, 4600, 100)), Verdict::kDetected);  // 0.92, 1 per scan
}

TEST(VerdictRulesTest, HalfTheHazardOrMoreIsEnough) {
  EXPECT_EQ(JudgeScore(Score(100, 5000, 2500, 0)), Verdict::kEnough);
  // Hit well, but more false obstacles than the 2 % budget of "detected".
  EXPECT_EQ(JudgeScore(Score(100, 5000, 4800, 1000)), Verdict::kEnough);
}

TEST(VerdictRulesTest, LessThanHalfTheHazardIsMissed) {
  EXPECT_EQ(JudgeScore(Score(100, 5000, 2499, 0)), Verdict::kMissed);
  EXPECT_EQ(JudgeScore(Score(10, 50, 0, 0)), Verdict::kMissed);
}

TEST(VerdictRulesTest, FalseObstaclesThatOutnumberTheHitsFail) {
  // 40 false beams per scan (over 10 % of the scan) against 30 hits per scan.
  EXPECT_EQ(JudgeScore(Score(100, 5000, 3000, 4000)), Verdict::kFails);
  // As many false beams, but fewer than the hits: the object dominates what the planner sees.
  EXPECT_EQ(JudgeScore(Score(100, 10000, 9500, 4000)), Verdict::kEnough);
}

TEST(VerdictRulesTest, AFreeFloorOrRampIsJudgedByItsFalseObstaclesOnly) {
  EXPECT_EQ(JudgeScore(Score(100, 0, 0, 100)), Verdict::kDrivable);
  EXPECT_EQ(JudgeScore(Score(100, 0, 0, 2000)), Verdict::kEnough);
  EXPECT_EQ(JudgeScore(Score(100, 0, 0, 13000)), Verdict::kFails);  // a ramp read as obstacle
}

// "Every camera that sees it": a camera that sees hazards in most scans must find them itself.
TEST(VerdictRulesTest, EveryCameraThatSeesAHazardMustFindIt) {
  const auto camera = [](uint64_t seeing, uint64_t detecting) {
    DetectionScore d = Score(100, 5 * seeing, 4 * seeing, 0);
    d.scans_seeing = seeing;
    d.scans_detecting = detecting;
    return d;
  };
  ComboResult c;
  c.camera_score = {camera(100, 95), camera(100, 90)};
  EXPECT_EQ(EveryCameraDetects(c), true);
  c.camera_score[1] = camera(100, 89);  // the other camera may cover it: this one fails
  EXPECT_EQ(EveryCameraDetects(c), false);
  c.camera_score[1] = camera(49, 0);  // sees something in under half of the scans
  EXPECT_EQ(EveryCameraDetects(c), true);
  c.camera_score[0] = camera(0, 0);
  EXPECT_EQ(EveryCameraDetects(c), std::nullopt) << "no camera sees a hazard";
}

TEST(VerdictRulesTest, NoScansHaveNoVerdict) {
  EXPECT_EQ(JudgeScore(DetectionScore{}), Verdict::kNone);
  EXPECT_STREQ(VerdictName(Verdict::kNone), "-");
}

TEST(ThesisTableTest, HasEverySceneOfSpecSection6) {
  const std::set<std::string> spec = {"cube",   "tape",          "pencil_case",   "cup",
                                      "ramp",   "stairs",        "corner",        "tin",
                                      "bottle", "range_cube_50", "range_cube_80", "range_tape_50"};
  std::set<std::string> table;
  for (const ThesisVerdicts& t : ThesisTable()) table.insert(t.scene);
  EXPECT_EQ(table, spec);
  for (const std::string& scene : spec) {
    EXPECT_TRUE(std::filesystem::exists(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" +
                                        scene + ".yaml"))
        << scene;
  }
}

TEST(ThesisTableTest, GivesTheThesisWordsPerPresetAndNoneElsewhere) {
  EXPECT_EQ(ThesisVerdict("cup", "A"), Verdict::kMissed);
  EXPECT_EQ(ThesisVerdict("cup", "B"), Verdict::kDetected);
  EXPECT_EQ(ThesisVerdict("ramp", "A"), Verdict::kFails);
  EXPECT_EQ(ThesisVerdict("range_cube_80", "B"), Verdict::kMissed);
  EXPECT_EQ(ThesisVerdict("range_cube_80", "A"), Verdict::kNone);
  EXPECT_EQ(ThesisVerdict("cube", "drive"), Verdict::kNone);
  EXPECT_EQ(ThesisVerdict("flat_floor", "A"), Verdict::kNone);
}

TEST(ApproachDriveTest, ReportsTheFirstOfThreeConsecutiveDetections) {
  const std::vector<double> d = {1.0, 0.96, 0.92, 0.88, 0.84, 0.80, 0.76};
  EXPECT_EQ(FirstConsecutiveDetection(d, {false, true, true, false, true, true, true}), 0.84);
  EXPECT_EQ(FirstConsecutiveDetection(d, {true, true, false, true, true, false, true}),
            std::nullopt);
}

TEST(ApproachDriveTest, ShiftsEveryObjectAndFindsTheNearestFront) {
  hw::SceneSpec spec;
  hw::Box box;
  box.name = "cube";
  box.x_m = 0.575;
  box.size_x_m = box.size_y_m = box.height_m = 0.15;
  spec.boxes.push_back(box);
  hw::Tube tube;
  tube.name = "tape";
  tube.x_m = 0.70;
  tube.outer_radius_m = 0.05;
  spec.tubes.push_back(tube);
  spec.drops.push_back({1.0, 1.5, -1.0, 1.0, 0.2});
  const hw::SceneSpec moved = ShiftedScene(spec, 0.25);
  EXPECT_DOUBLE_EQ(moved.boxes[0].x_m, 0.825);
  EXPECT_DOUBLE_EQ(moved.tubes[0].x_m, 0.95);
  EXPECT_DOUBLE_EQ(moved.drops[0].x_min_m, 1.25);
  const std::optional<NearestObject> nearest = FindNearestObject(moved);
  ASSERT_TRUE(nearest);
  EXPECT_EQ(nearest->name, "cube");
  EXPECT_NEAR(nearest->front_x_m, 0.75, 1e-12);
}

TEST(ApproachDriveTest, DrivesOntoARampWhenItIsTheNearestThing) {
  hw::SceneSpec spec;
  hw::Wedge ramp;
  ramp.name = "ramp";
  ramp.x_m = 0.50;
  ramp.y_m = 0.1;
  ramp.length_m = 1.0;
  ramp.width_m = 1.2;
  ramp.height_m = 0.176;
  spec.wedges.push_back(ramp);
  std::optional<NearestObject> nearest = FindNearestObject(spec);
  ASSERT_TRUE(nearest);
  EXPECT_EQ(nearest->name, "ramp");
  EXPECT_NEAR(nearest->front_x_m, 0.50, 1e-12);
  EXPECT_NEAR(nearest->y_m, 0.1, 1e-12);
  EXPECT_TRUE(nearest->drivable);

  // Rising towards the robot, its high end is its front; a box ahead of it is nearer.
  spec.wedges[0].yaw_rad = std::numbers::pi;
  spec.wedges[0].drivable = false;
  nearest = FindNearestObject(spec);
  ASSERT_TRUE(nearest);
  EXPECT_NEAR(nearest->front_x_m, -0.50, 1e-9);
  EXPECT_FALSE(nearest->drivable);
  hw::Box box;
  box.name = "box";
  box.x_m = -0.6;
  box.size_x_m = box.size_y_m = box.height_m = 0.1;
  spec.boxes.push_back(box);
  nearest = FindNearestObject(spec);
  ASSERT_TRUE(nearest);
  EXPECT_EQ(nearest->name, "box");
  EXPECT_FALSE(nearest->drivable);
}

TEST(ApproachDriveTest, SummarizesWhereOnTheDriveTheScanHadFalseBeams) {
  ApproachResult a;
  a.drivable = true;
  ApproachPass p;
  p.distance_m = {0.60, 0.56, 0.52, 0.48};
  p.false_beams = {0, 3, 0, 7};
  a.passes.push_back(p);
  p.distance_m = {0.58, 0.54, 0.50, 0.46};
  p.false_beams = {0, 0, 2, 0};
  a.passes.push_back(p);
  const FalseBeamSummary f = SummarizeFalseBeams(a);
  EXPECT_EQ(f.scans, 8u);
  EXPECT_EQ(f.false_beams, 12u);
  EXPECT_DOUBLE_EQ(f.per_scan(), 1.5);
  EXPECT_EQ(f.scans_with_false, 3u);
  EXPECT_EQ(f.most_in_one_scan, 7);
  EXPECT_DOUBLE_EQ(f.nearest_m, 0.48);
  EXPECT_DOUBLE_EQ(f.farthest_m, 0.56);

  const FalseBeamSummary none = SummarizeFalseBeams(ApproachResult{});
  EXPECT_EQ(none.scans, 0u);
  EXPECT_DOUBLE_EQ(none.per_scan(), 0.0);
  EXPECT_TRUE(std::isnan(none.nearest_m));
}

// The thesis's ramp fails under set A (5.1.1); `slope` takes it for floor from its foot 45 cm
// ahead onwards (docs/evaluation.md: the drive onto it).
TEST(EvaluateTest, ADriveOntoTheRampCountsTheFalseBeamsSetAPutsOnIt) {
  EvaluateOptions options;
  options.approach_start_m = 0.45;
  options.approach_end_m = 0.25;
  options.approach_passes = 1;
  const std::string ramp = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/ramp.yaml";
  const ApproachResult a = ApproachTest(ramp, "A", options);
  EXPECT_TRUE(a.drivable);
  EXPECT_EQ(a.object, "ramp");
  ASSERT_EQ(a.passes.size(), 1u);
  ASSERT_EQ(a.passes[0].false_beams.size(), 6u);  // 0.45, 0.41, ... 0.25
  EXPECT_FALSE(a.passes[0].first_detected_m);
  const FalseBeamSummary under_a = SummarizeFalseBeams(a);
  EXPECT_EQ(under_a.scans_with_false, 6u);
  EXPECT_GT(under_a.per_scan(), 50.0);

  const FalseBeamSummary under_slope = SummarizeFalseBeams(ApproachTest(ramp, "slope", options));
  EXPECT_EQ(under_slope.scans, 6u);
  EXPECT_EQ(under_slope.false_beams, 0u);

  EvaluateReport report;
  report.approaches.push_back(a);
  std::ostringstream text;
  PrintEvaluation(report, options, text);
  EXPECT_NE(text.str().find("| ramp | ramp | A | "), std::string::npos) << text.str();
  EXPECT_EQ(text.str().find("first detected"), std::string::npos) << text.str();
  const nlohmann::json json = EvaluationJson(report, options);
  EXPECT_EQ(json["approach"]["results"][0]["drivable"], true);
  EXPECT_EQ(json["approach"]["results"][0]["scans_with_false"], 6);
}

// The corner's bright walls read 5-12 cm short of themselves (the camera's uncalibrated range);
// projected at their calibrated range less 4 cm they are where they are. The cup returns less
// than twice its floor's light and keeps its reading, and with it its hits.
TEST(EvaluateTest, BrightObstaclePixelsAtTheirCalibratedRangeTakeTheCornersFalseBeams) {
  EvaluateOptions options;
  options.cycles = 30;
  const std::string scenes = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/";
  const auto run = [&](const std::string& scene, const char* above) {
    options.overrides = {std::string("projection.range_correction_above=") + above};
    return EvaluateCombo(scenes + scene + ".yaml", "slope", options);
  };
  const ComboResult as_read = run("corner", "0");
  const ComboResult calibrated = run("corner", "2");
  EXPECT_GT(as_read.per_scan(as_read.score.false_obstacle), 0.8);
  EXPECT_LT(calibrated.per_scan(calibrated.score.false_obstacle),
            as_read.per_scan(as_read.score.false_obstacle) / 4);
  EXPECT_GE(calibrated.hit_rate(), as_read.hit_rate());
  EXPECT_EQ(calibrated.score.missed, 0u);
  const ComboResult cup_as_read = run("cup", "0");
  const ComboResult cup = run("cup", "2");
  EXPECT_EQ(cup.score.hit, cup_as_read.score.hit);
  EXPECT_EQ(cup.score.missed, cup_as_read.score.missed);
}

// A scene's row under `preset` with `missed` and `false_obstacle` beams over 10 scans.
ComboResult Row(const std::string& scene, const std::string& preset, uint64_t missed,
                uint64_t false_obstacle) {
  ComboResult c;
  c.scene = scene;
  c.scene_path = scene + ".yaml";
  c.preset = preset;
  c.score = Score(10, 200, 200 - missed, false_obstacle);
  return c;
}

TEST(DominanceTest, TheDefaultDominatesWhenItMissesNoMoreOnAnySceneAndHasFewerFalseBeams) {
  EvaluateReport report;
  report.default_preset = "safe";
  report.combos = {Row("cube", "A", 10, 40), Row("cube", "safe", 14, 20),  // 0.4 more: noise
                   Row("tin", "A", 200, 5), Row("tin", "safe", 50, 30)};
  std::optional<Dominance> d = DefaultAgainstA(report);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->rows.size(), 2u);
  EXPECT_TRUE(d->rows[0].dominates);
  EXPECT_DOUBLE_EQ(d->rows[1].missed_a, 20.0);
  EXPECT_DOUBLE_EQ(d->false_a, 4.5);
  EXPECT_DOUBLE_EQ(d->false_default, 5.0);
  EXPECT_FALSE(d->holds()) << "as many false beams in all as A, or more";
  report.combos[3] = Row("tin", "safe", 50, 20);
  EXPECT_TRUE(DefaultAgainstA(report)->holds());
  report.combos[1] = Row("cube", "safe", 16, 20);  // 0.6 more per scan
  d = DefaultAgainstA(report);
  EXPECT_FALSE(d->rows[0].dominates);
  EXPECT_FALSE(d->holds());
  std::ostringstream text;
  PrintEvaluation(report, {}, text);
  EXPECT_NE(text.str().find("| cube | 1.0 | 1.6 | 4.0 | 2.0 | NO |"), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("the default does NOT dominate set A"), std::string::npos);
  report.default_preset = "A";
  EXPECT_FALSE(DefaultAgainstA(report)) << "nothing to compare";
}

TEST(DominanceTest, AnApproachNeedsTheObjectFoundAsOftenAndNoNearer) {
  const auto drive = [](const std::string& preset, std::vector<double> found, int lost) {
    ApproachResult a;
    a.scene = "cube";
    a.preset = preset;
    for (double d : found) {
      ApproachPass p;
      p.first_detected_m = d;
      p.lost_after = lost;
      a.passes.push_back(p);
    }
    return a;
  };
  EvaluateReport report;
  report.default_preset = "safe";
  report.approaches = {drive("A", {0.70, 0.68}, 0), drive("safe", {0.69, 0.68}, 1)};
  EXPECT_TRUE(DefaultAgainstA(report)->rows[0].dominates) << "1 cm nearer in the mean: noise";
  EXPECT_TRUE(DefaultAgainstA(report)->holds()) << "approaches alone: no scenes' false beams";
  report.approaches[1] = drive("safe", {0.66, 0.66}, 0);
  EXPECT_FALSE(DefaultAgainstA(report)->rows[0].dominates) << "3 cm nearer";
  report.approaches[1] = drive("safe", {0.70, 0.70}, 2);
  EXPECT_FALSE(DefaultAgainstA(report)->rows[0].dominates) << "lost for 4 cycles more";
  report.approaches[1] = drive("safe", {0.75}, 0);
  report.approaches[1].passes.push_back(ApproachPass{});
  EXPECT_FALSE(DefaultAgainstA(report)->rows[0].dominates) << "one drive never found it";
}

// The robot's default preset against set A over the whole catalog (issue 22): it misses no
// more hazard beams than A on any scene, within the noise of VerdictRules, and has fewer false
// beams in all. Too long to repeat under the sanitizers (scripts/sanitize.sh skips CatalogTest),
// and its code is the other evaluate tests'.
TEST(CatalogTest, TheDefaultMissesNoMoreThanSetAOnAnySceneAndHasFewerFalseBeams) {
  EvaluateOptions options;
  options.scene_dir = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes";
  options.presets = {"A", LoadCommandConfig("", "", {}).preset};
  options.cycles = 40;
  options.height_check = false;
  const EvaluateReport report = Evaluate(options);
  const std::optional<Dominance> d = DefaultAgainstA(report);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->preset, "safe");
  EXPECT_EQ(d->rows.size(), report.combos.size() / 2);
  for (const DominanceRow& r : d->rows) {
    EXPECT_TRUE(r.dominates) << r.scene << ": missed per scan " << r.missed_default
                             << " against A's " << r.missed_a;
  }
  EXPECT_LT(d->false_default, d->false_a);
}

// A minimum object height of 4 cm set on both cameras replaces slope's 5 % window (2 cm at
// 0.40 m): a box 3 cm high is not reported, one 5 cm high is.
TEST(EvaluateTest, BothSidesOfTheMinimumObjectHeightAreChecked) {
  EvaluateOptions options;
  options.cycles = 10;
  options.overrides = {"cameras[0].min_object_height_m=0.04",
                       "cameras[1].min_object_height_m=0.04"};
  const HeightCheck set = CheckMinObjectHeight("slope", options);
  EXPECT_DOUBLE_EQ(set.min_height_m, 0.04);
  EXPECT_TRUE(set.from_key);
  ASSERT_EQ(set.at.size(), 2u);
  EXPECT_EQ(set.at[0].ahead_m, 0.25);
  EXPECT_EQ(set.at[0].below.score.false_obstacle, 0u) << "3 cm under a 4 cm minimum";
  EXPECT_TRUE(set.at[0].below_unreported);
  EXPECT_GT(set.at[0].above.score.hazard_beams, 0u);
  EXPECT_GE(set.at[0].above.hit_rate(), 0.9) << "5 cm";
  EXPECT_TRUE(set.at[0].above_reported);

  bool from_key = true;
  EXPECT_NEAR(MinObjectHeight(LoadCommandConfig("", "slope", {}), &from_key), 0.02, 1e-9)
      << "without the key: 5 % of the cameras' 0.40 m";
  EXPECT_FALSE(from_key);
  // Set C's RANSAC band of 1 cm has no box 1 cm below it.
  options.overrides.clear();
  options.cycles = 2;
  const HeightCheck c = CheckMinObjectHeight("C", options);
  EXPECT_DOUBLE_EQ(c.min_height_m, 0.01);
  EXPECT_FALSE(c.at[0].below_checked);
  EXPECT_EQ(c.at[0].below.score.scans, 0u);
  EXPECT_GT(c.at[0].above.score.scans, 0u);
}

TEST(EvaluateTest, ATinyRunPrintsOneTableRowAndWellFormedJson) {
  EvaluateOptions options;
  options.scene_dir = std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes";
  options.scenes = {"cube"};
  options.presets = {"A"};
  options.cycles = 5;
  options.height_check = false;
  const EvaluateReport report = Evaluate(options);
  ASSERT_EQ(report.combos.size(), 1u);
  const ComboResult& c = report.combos[0];
  EXPECT_EQ(c.scene, "cube");
  EXPECT_EQ(c.score.scans, 5u);
  EXPECT_GT(c.score.hazard_beams, 0u);
  EXPECT_EQ(c.thesis, Verdict::kDetected);
  EXPECT_NE(c.verdict, Verdict::kNone);

  std::ostringstream text;
  PrintEvaluation(report, options, text);
  EXPECT_NE(text.str().find("| scene | preset |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("| cube | A | "), std::string::npos) << text.str();

  const nlohmann::json json = nlohmann::json::parse(EvaluationJson(report, options).dump());
  ASSERT_EQ(json["results"].size(), 1u);
  const nlohmann::json& r = json["results"][0];
  EXPECT_EQ(r["scene"], "cube");
  EXPECT_EQ(r["preset"], "A");
  EXPECT_EQ(r["scans"], 5);
  EXPECT_EQ(r["thesis"], "detected");
  EXPECT_EQ(r["verdict"], VerdictName(c.verdict));
  EXPECT_NEAR(r["hit_rate"].get<double>(), c.hit_rate(), 1e-12);
  EXPECT_TRUE(json["rules"].contains("detected_hit_rate"));

  // Both cameras see the cube: each is scored on its own beams.
  for (size_t k = 0; k < c.camera_score.size(); ++k) {
    EXPECT_EQ(c.camera_score[k].scans, 5u);
    EXPECT_GT(c.camera_score[k].hazard_beams, 0u) << k;
    EXPECT_LE(c.camera_score[k].hazard_beams, c.score.hazard_beams);
    EXPECT_EQ(r["cameras"][k]["hit"], c.camera_score[k].hit);
  }
  EXPECT_EQ(r["cameras"][0]["name"], c.camera_name[0]);
  EXPECT_TRUE(r["every_camera_detects"].is_boolean());
  EXPECT_NE(text.str().find("every camera |"), std::string::npos) << text.str();
}

TEST(EvaluateTest, AShortDriveAtTheCubeFindsItInsideTheFloorView) {
  EvaluateOptions options;
  options.approach_start_m = 0.60;
  options.approach_end_m = 0.30;
  options.approach_passes = 1;
  const ApproachResult a =
      ApproachTest(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/cube.yaml", "A", options);
  EXPECT_EQ(a.object, "styrofoam_cube");
  EXPECT_NEAR(a.step_m, 0.04, 1e-12);
  ASSERT_EQ(a.passes.size(), 1u);
  EXPECT_EQ(a.passes[0].distance_m.size(), 8u);  // 0.60, 0.56, ... 0.32
  ASSERT_TRUE(a.passes[0].first_detected_m);
  EXPECT_GE(*a.passes[0].first_detected_m, 0.52);  // thesis: the 15 cm cube at about 50 cm
  EXPECT_GE(a.passes[0].cycles_after, 3);
  EXPECT_LE(a.passes[0].lost_after, a.passes[0].cycles_after - 3);
  EXPECT_LT(a.view_near_m, 0.2);
  EXPECT_GT(a.view_far_m, 0.7);
}

// The command line: stdout and stderr, and the exit status.
std::pair<int, std::string> Tofguard(const std::string& args) {
  const std::string command = std::string(TOFGUARD_BINARY) + " " + args + " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, output};
  std::array<char, 4096> buffer;
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(EvaluateCliTest, WritesTheTableAndTheJson) {
  const std::string json_path = (std::filesystem::temp_directory_path() /
                                 ("tofguard_evaluate_test_" + std::to_string(getpid()) + ".json"))
                                    .string();
  const auto [status, output] = Tofguard(
      "evaluate --scene-dir " + std::string(TOFGUARD_SOURCE_DIR) +
      "/config/scenes --scenes tape --presets B --cycles 3 --no-height-check --json " + json_path);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("| tape | B | "), std::string::npos) << output;
  std::ifstream in(json_path);
  const nlohmann::json json = nlohmann::json::parse(in);
  ASSERT_EQ(json["results"].size(), 1u);
  EXPECT_EQ(json["results"][0]["thesis"], "detected");  // thesis: "good"
  std::filesystem::remove(json_path);
}

TEST(EvaluateCliTest, RefusesAnUnknownSceneWithStatus2) {
  const auto [status, output] = Tofguard("evaluate --scenes no_such_scene --cycles 1");
  EXPECT_EQ(status, 2);
  EXPECT_NE(output.find("no_such_scene"), std::string::npos) << output;
}

// ---- The scenes added beyond the thesis's (docs/evaluation.md, "Scenes beyond the thesis") ----

ComboResult Scored(const std::string& scene, const char* preset) {
  EvaluateOptions options;
  options.cycles = 10;
  options.threads = 1;
  return EvaluateCombo(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + scene + ".yaml",
                       preset, options);
}

// 3.5 cm high across the path: a hazard only the cameras see; found on every beam under slope.
TEST(AddedSceneTest, ADoorThresholdIsAHazardOnEveryBeamAndIsFound) {
  const ComboResult c = Scored("door_threshold", "slope");
  EXPECT_EQ(c.per_scan(c.score.hazard_beams), 151.0) << "every beam the cameras see it on";
  EXPECT_GT(c.hit_rate(), 0.95);
  EXPECT_LT(c.per_scan(c.score.missed), 1.0);
}

TEST(AddedSceneTest, ACurbDropIsFoundAtItsEdge) {
  const ComboResult c = Scored("curb_drop", "slope");
  EXPECT_GT(c.per_scan(c.score.hazard_beams), 100.0);
  EXPECT_GT(c.hit_rate(), 0.95);
  EXPECT_EQ(c.score.missed, 0u);
}

// 6 deg is drivable: no hazard in the truth; slope's incline test leaves it free, the thesis's
// floor calibration (set A) sees the rising floor as an obstacle.
TEST(AddedSceneTest, AShallowRampIsDrivableUnderSlopeButNotUnderA) {
  const ComboResult slope = Scored("ramp_shallow", "slope");
  EXPECT_EQ(slope.score.hazard_beams, 0u);
  EXPECT_LT(slope.per_scan(slope.score.false_obstacle), 1.0);
  const ComboResult a = Scored("ramp_shallow", "A");
  EXPECT_GT(a.per_scan(a.score.false_obstacle), 50.0);
}

// 1.5 cm is under the 3 cm a hazard needs: the robot may drive over it, and slope lets it.
TEST(AddedSceneTest, AFlatCableIsNoHazardAndIsNotReported) {
  const ComboResult c = Scored("flat_cable", "slope");
  EXPECT_EQ(c.score.hazard_beams, 0u);
  EXPECT_LT(c.per_scan(c.score.false_obstacle), 1.0);
}

// 2.5 cm legs are found; the false beams behind them (the smoothing spreads a leg's range into
// the floor behind it) are measured in docs/evaluation.md.
TEST(AddedSceneTest, ChairLegsAreFound) {
  const ComboResult c = Scored("chair_legs", "slope");
  EXPECT_GT(c.per_scan(c.score.hazard_beams), 10.0);
  EXPECT_GT(c.hit_rate(), 0.95);
  EXPECT_EQ(c.score.missed, 0u);
}

// The default's outline test (flying_pixels.outline_fraction) takes the mixed pixels beside
// each leg out of the streak behind it, and costs the tape and the black pencil case nothing.
TEST(AddedSceneTest, TheOutlineTestShortensTheStreakBehindChairLegsAtNoCost) {
  const auto run = [](const std::string& scene, bool outline) {
    EvaluateOptions options;
    options.cycles = 10;
    options.threads = 1;
    if (!outline) options.overrides = {"flying_pixels.outline_fraction=0"};
    return EvaluateCombo(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + scene + ".yaml",
                         "safe", options);
  };
  const ComboResult with = run("chair_legs", true), without = run("chair_legs", false);
  EXPECT_EQ(with.score.missed, 0u);
  EXPECT_LT(with.per_scan(with.score.false_obstacle),
            without.per_scan(without.score.false_obstacle) - 2.0);
  // Each camera alone too: a camera out leaves the other's beams.
  for (const char* scene : {"tape", "pencil_case"}) {
    const ComboResult a = run(scene, true), b = run(scene, false);
    EXPECT_GE(a.hit_rate(), b.hit_rate() - 0.01) << scene;
    EXPECT_LE(a.score.missed, b.score.missed) << scene;
    ASSERT_EQ(a.camera_score.size(), b.camera_score.size());
    for (size_t c = 0; c < a.camera_score.size(); ++c) {
      EXPECT_GE(HitRate(a.camera_score[c]), HitRate(b.camera_score[c]) - 0.01) << scene << c;
      EXPECT_LE(PerScan(a.camera_score[c], a.camera_score[c].missed),
                PerScan(b.camera_score[c], b.camera_score[c].missed) + 0.2)
          << scene << " camera " << c;
    }
  }
}

// Cameras turned 22 deg outward leave an unseen strip straight ahead between their floor views.
// On the beams beside it, each camera's inner view edge runs almost along the beams, which meet
// only the curb's far pixels: its drop must still be placed where it begins (docs/evaluation.md,
// "Drops beside the unseen strip"), within 2 cm on the innermost beam each side.
TEST(AddedSceneTest, ACurbIsPlacedAtItsEdgeOnTheBeamsBesideTheUnseenStrip) {
  const engine::RobotConfig config = robot::LoadCommandConfig(
      "", "safe", {"cameras[0].mount.yaw_deg=22", "cameras[1].mount.yaw_deg=-22"});
  const auto scene =
      robot::LoadScene(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/curb_drop.yaml");
  robot::SimulatedRobot sim = robot::MakeSimulatedRobot(config, scene);
  sim.truth = std::make_unique<hw::SceneTruth>(
      scene, std::vector<CameraConfig>(config.cameras.begin(), config.cameras.end()), config.laser);
  std::string note;
  const std::optional<engine::FloorModels> models =
      robot::PrepareFloorModels(config, *scene, &note);
  engine::Engine engine(config, sim.sensors(), engine::RunSettings{1, false},
                        models ? &*models : nullptr);
  struct Sink : engine::ScanSink {
    int scans = 0, strip_beams = 0;
    std::vector<double> worst_error_m;  // per side: right of the strip, left of it
    void Consume(const engine::CycleSlot& slot) override {
      const std::vector<float>& truth = slot.truth.hazard_range_m;
      const std::vector<float>& range = slot.scan.range_m;
      const int centre = static_cast<int>(range.size()) / 2;
      if (worst_error_m.empty()) worst_error_m.assign(2, 0.0);
      int left = centre, right = centre;  // the strip: beams around 0 deg without a hazard
      while (left < static_cast<int>(truth.size()) && std::isinf(truth[left])) ++left;
      while (right >= 0 && std::isinf(truth[right])) --right;
      if (left >= static_cast<int>(truth.size()) || right < 0) return;
      ++scans;
      strip_beams = left - right - 1;
      worst_error_m[0] = std::max(worst_error_m[0], std::abs(double(range[right]) - truth[right]));
      worst_error_m[1] = std::max(worst_error_m[1], std::abs(double(range[left]) - truth[left]));
    }
  } sink;
  engine.AddSink(&sink);
  engine.Run(10);
  ASSERT_GT(sink.scans, 5);
  EXPECT_GT(sink.strip_beams, 10) << "no unseen strip: the test's mount is wrong";
  EXPECT_LT(sink.worst_error_m[0], 0.02);
  EXPECT_LT(sink.worst_error_m[1], 0.02);
}

// 16 cm, under the laser's 30 cm plane: the cameras alone find it.
TEST(AddedSceneTest, AStepUpIsFound) {
  const ComboResult c = Scored("step_up", "slope");
  EXPECT_EQ(c.per_scan(c.score.hazard_beams), 151.0);
  EXPECT_GT(c.hit_rate(), 0.95);
  EXPECT_LT(c.per_scan(c.score.missed), 1.0);
}

// processing.hidden_obstacles on slope: the see-through cup and bottle and the mirroring tin,
// which the floor window passes, are found; the mats of other coverings stay as they were.
TEST(HiddenObstacleSceneTest, SeeThroughAndMirroringObjectsAreFoundAndMatsAreNot) {
  EvaluateOptions options;
  options.cycles = 10;
  options.threads = 1;
  const auto scored = [&](const char* scene) {
    return EvaluateCombo(std::string(TOFGUARD_SOURCE_DIR) + "/config/scenes/" + scene + ".yaml",
                         "slope", options);
  };
  const ComboResult mats_before = scored("floor_mats");
  options.overrides = {"processing.hidden_obstacles.amplitude_below=0.8",
                       "processing.hidden_obstacles.unreliable_short=0.2"};
  for (const char* scene : {"tin", "cup", "bottle"}) {
    const ComboResult c = scored(scene);
    EXPECT_GT(c.hit_rate(), 0.9) << scene;
    EXPECT_LT(c.per_scan(c.score.missed), 0.1 * c.per_scan(c.score.hazard_beams)) << scene;
  }
  const ComboResult mats = scored("floor_mats");
  EXPECT_LE(mats.per_scan(mats.score.false_obstacle),
            mats_before.per_scan(mats_before.score.false_obstacle) + 1.0);
}

}  // namespace
}  // namespace tofguard::app
