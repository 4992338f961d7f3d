// The `tofguard evaluate` job (docs/evaluation.md): every scene under every preset, many cycles
// each with fresh noise, scored against the simulator's ground truth and judged in the thesis's
// words next to the thesis's own verdict (SPEC §6); optionally an approach test, in which the
// robot drives straight at the scene's nearest object and the distance at which it is first
// found in three consecutive cycles is reported, or, for a drivable ramp, where on the way the
// scan blocks it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config.h"
#include "hw/scene.h"
#include "robot/scoring.h"

namespace tofguard::app {

// ---- Verdicts ----

// The thesis's words for a scene under a parameter set (SPEC §6), plus "drivable" for a scene
// with nothing to hit (free floor, a drivable ramp) that is judged correctly.
enum class Verdict { kNone, kDetected, kEnough, kMissed, kFails, kDrivable };
const char* VerdictName(Verdict verdict);  // "-", "detected", "enough", "missed", ...

// The thresholds of JudgeScore, per scan of 361 beams (docs/evaluation.md): false obstacles are
// budgeted as shares of the scan, 2 % for "detected", 10 % before they dominate.
struct VerdictRules {
  double detected_hit_rate = 0.9;  // share of the hazard beams hit
  double enough_hit_rate = 0.5;
  double detected_false_per_scan = 7.2;  // false obstacle beams allowed for "detected": 2 %
  // Hazards present: "fails" when the false obstacle beams per scan exceed this many and also
  // outnumber the hits per scan (they dominate what the planner sees).
  double fails_false_per_scan = 36.1;  // 10 % of the beams
  // No hazards (free floor, a drivable ramp, where any blocked beam is false): "drivable" up to
  // detected_false_per_scan, "enough" up to this, "fails" beyond.
  double enough_false_per_scan_free = 36.1;
  // "Every camera that sees it" (EveryCameraDetects): a camera sees the scene's hazards when at
  // least 2 of its beams are hazards in at least half of the scans, and detects them when it
  // finds them (DetectedInCycle) in at least this share of those scans.
  double camera_detected_share = 0.9;
  // The default against set A (DefaultAgainstA): the noise of missed beams per scan between
  // runs of a few hundred cycles (0.4 on the bottle between 100 and 500 cycles), and of an
  // approach's first detection (the drive samples the distance every 1 cm) and lost cycles.
  double dominance_missed_per_scan = 0.5;
  double dominance_detection_m = 0.02;
  int dominance_lost_cycles = 2;
};

// The verdict of one scene x preset score. Scans without hazard beams but with hazards
// elsewhere in the run are not distinguished: the rates are over the whole run.
Verdict JudgeScore(const robot::DetectionScore& score, const VerdictRules& rules = {});

// What the thesis observed for one scene under sets A, B and C (SPEC §6): the verdict in the
// same words (kNone where the thesis did not test) and its own description.
struct ThesisVerdicts {
  const char* scene;  // the scene file's name: key
  std::array<Verdict, 3> verdict;
  std::array<const char*, 3> note;
};
const std::vector<ThesisVerdicts>& ThesisTable();
// The thesis's verdict for `scene` under `preset` ("A", "B", "C"); kNone for another preset or
// a scene the thesis did not test.
Verdict ThesisVerdict(const std::string& scene, const std::string& preset);
const char* ThesisNote(const std::string& scene, const std::string& preset);  // "" if none

// ---- The evaluation ----

struct EvaluateOptions {
  std::string config_path;             // "" = embedded default robot
  std::vector<std::string> overrides;  // KEY=VALUE on top of config and preset
  std::string scene_dir;               // "" = the shipped config/scenes (app/shipped_config.h)
  std::vector<std::string> scenes;     // names in scene_dir or paths to .yaml; empty = all
  // Empty = A, B, C, drive, slope and the robot config's own preset.
  std::vector<std::string> presets;
  uint64_t cycles = 500;  // the full catalog, 5 presets: 100 runs in about a minute
  int threads = 2;
  std::string json_path;
  bool approach = false;     // also run the approach test
  bool matrix = true;        // run the scene x preset table
  bool height_check = true;  // check each preset's minimum object height (CheckMinObjectHeight)
  std::vector<std::string> approach_scenes = {"cube", "tape", "ramp"};
  // Recordings to evaluate instead of the scenes: each under its recorded options and every
  // --preset entry, scored against its truth.csv when it has one.
  std::vector<std::string> replays;
  double approach_speed_mps = 0.4;  // the thesis's test drive
  double approach_start_m = 1.0;    // object front ahead of the robot front at the start
  double approach_end_m = 0.25;     // ... and where the drive stops
  int approach_passes = 4;          // drives, each starting 1/passes of a cycle's travel later
  VerdictRules rules;
};

struct ComboResult {
  std::string scene;
  std::string scene_path;
  std::string preset;
  robot::DetectionScore score;
  // Each camera's own beams against the hazards it can see (ScoreSink), by name.
  std::vector<robot::DetectionScore> camera_score;
  std::vector<std::string> camera_name;
  Verdict verdict = Verdict::kNone;
  Verdict thesis = Verdict::kNone;
  double wall_s = 0.0;

  double hit_rate() const;  // hit / hazard beams; NaN without hazards
  double per_scan(uint64_t count) const;
};

double HitRate(const robot::DetectionScore& score);  // hit / hazard beams; NaN without hazards
double DetectingShare(
    const robot::DetectionScore& score);  // scans_detecting / scans_seeing; NaN if 0
double PerScan(const robot::DetectionScore& score, uint64_t count);  // 0 without scans

// Whether every camera that sees the scene's hazards detects them (rules.camera_detected_share);
// nullopt when no camera sees any.
std::optional<bool> EveryCameraDetects(const ComboResult& combo, const VerdictRules& rules = {});

// One drive of the approach test: per cycle the object front's distance ahead of the robot
// front, whether the object was found (DetectedInCycle) and the scan's false obstacle beams.
struct ApproachPass {
  std::vector<double> distance_m;
  std::vector<bool> detected;
  std::vector<int> false_beams;
  std::optional<double> first_detected_m;  // first of 3 consecutive detections
  int cycles_after = 0;                    // cycles from that detection to the end of the drive
  int lost_after = 0;                      // ... of which did not detect the object
};

struct ApproachResult {
  std::string scene;
  std::string object;  // the nearest object's name
  std::string preset;
  // The nearest thing is a drivable incline (a ramp): nothing to detect, and what the drive
  // shows is where on the way the scan blocks it (ApproachPass::false_beams).
  bool drivable = false;
  double speed_mps = 0.0;
  double step_m = 0.0;  // travel per cycle
  std::vector<ApproachPass> passes;
  // The floor view's limits on the object's line (y of its centre), ahead of the robot front.
  double view_near_m = 0.0;
  double view_far_m = 0.0;
};

// The false obstacle beams of a drive onto a drivable incline, over all its passes.
struct FalseBeamSummary {
  uint64_t scans = 0;
  uint64_t false_beams = 0;
  uint64_t scans_with_false = 0;
  int most_in_one_scan = 0;
  // The nearest and farthest distance (the incline's low edge ahead of the robot front) of a
  // scan with false beams; NaN without one.
  double nearest_m = NAN;
  double farthest_m = NAN;

  double per_scan() const {
    return scans > 0 ? static_cast<double>(false_beams) / static_cast<double>(scans) : 0.0;
  }
};
FalseBeamSummary SummarizeFalseBeams(const ApproachResult& approach);

// The distance at the first of `run` consecutive detections, if any.
std::optional<double> FirstConsecutiveDetection(const std::vector<double>& distance_m,
                                                const std::vector<bool>& detected, int run = 3);

// The scene moved by dx_m along x (every object, wall and drop).
hw::SceneSpec ShiftedScene(const hw::SceneSpec& spec, double dx_m);
// The smallest x of any standing object's footprint (boxes, cylinders, lying cylinders,
// tubes, wedges), and the name and centre y of that object and whether it is a drivable
// incline; nullopt if the scene has none.
struct NearestObject {
  std::string name;
  double front_x_m = 0.0;
  double y_m = 0.0;
  bool drivable = false;
};
std::optional<NearestObject> FindNearestObject(const hw::SceneSpec& spec);

ComboResult EvaluateCombo(const std::string& scene_path, const std::string& preset,
                          const EvaluateOptions& options);
ApproachResult ApproachTest(const std::string& scene_path, const std::string& preset,
                            const EvaluateOptions& options);

// ---- The minimum object height ----

// The robot's minimum object height (CameraConfig::min_object_height_m): the largest of its
// cameras', where a camera has none the height its floor window makes (floor.threshold x the
// camera's height; the RANSAC plane's inlier band). *from_key: some camera sets the key.
double MinObjectHeight(const engine::RobotConfig& config, bool* from_key);

// Both sides of the minimum object height h under a preset: a 20 x 10 cm box h - 1 cm high is
// never reported (no more false beams per scan than the free floor, within the rules' noise)
// and one h + 1 cm high is (a hit rate of at least rules.detected_hit_rate), each with its front
// 25 cm and 50 cm ahead of the robot front, the ground truth counting obstacles from h.
inline constexpr double kHeightCheckMargin_m = 0.01;
inline constexpr double kHeightCheckLowest_m = 0.002;  // no lower box is placed
inline constexpr double kHeightCheckAhead_m[] = {0.25, 0.50};
struct HeightCheck {
  std::string preset;
  double min_height_m = 0.0;
  bool from_key = false;
  ComboResult floor;  // the free floor
  struct At {
    double ahead_m = 0.0;
    ComboResult below, above;
    bool below_checked = false;  // min - 1 cm is at least kHeightCheckLowest_m
    bool below_unreported = false;
    bool above_reported = false;
  };
  std::vector<At> at;
};
// The box of HeightCheck: box_height_m high, its front front_ahead_m ahead of the robot front.
hw::SceneSpec HeightCheckScene(double box_height_m, double front_ahead_m, double robot_front_m);
HeightCheck CheckMinObjectHeight(const std::string& preset, const EvaluateOptions& options);

struct EvaluateReport {
  uint64_t cycles = 0;
  std::string default_preset;  // the robot config's own preset (config/robots/default.yaml: safe)
  std::vector<ComboResult> combos;
  std::vector<HeightCheck> heights;  // per preset, with options.matrix and height_check
  std::vector<ApproachResult> approaches;
  double wall_s = 0.0;
};

// ---- The default against set A ----

// One scene or approach on which the robot's default preset and set A both ran: whether the
// default missed no more hazard beams than A, within the rules' noise. For an approach at an
// object: found in as many drives, no nearer (dominance_detection_m) and lost for no more
// cycles after (dominance_lost_cycles); onto a drivable incline: no more false beams per scan.
struct DominanceRow {
  std::string scene;
  bool approach = false;
  double missed_a = 0.0;  // per scan; an approach: the mean first detection, m (NaN if none)
  double missed_default = 0.0;
  double false_a = 0.0;  // per scan
  double false_default = 0.0;
  bool dominates = false;
};
struct Dominance {
  std::string preset;  // the default's
  std::vector<DominanceRow> rows;
  double false_a = 0.0;  // per scan, summed over the scenes
  double false_default = 0.0;
  // Every row dominates and, with scene rows, the default's false beams over them are fewer.
  bool holds() const;
};
// Nullopt when the report lacks set A or the default, or the default is A.
std::optional<Dominance> DefaultAgainstA(const EvaluateReport& report,
                                         const VerdictRules& rules = {});

EvaluateReport Evaluate(const EvaluateOptions& options);
void PrintEvaluation(const EvaluateReport& report, const EvaluateOptions& options,
                     std::ostream& out);
nlohmann::json EvaluationJson(const EvaluateReport& report, const EvaluateOptions& options);

// `tofguard evaluate`: returns the exit status. Throws ConfigError on bad input.
int EvaluateCommand(const EvaluateOptions& options);

// The YAML files `names` name (a name in `dir`, or a path: with a '/' or ending in .yaml), or
// every *.yaml in `dir`, sorted, when there are none; `kind` ("scene", "course") names them in
// errors. `dir` "" is the shipped config/<kind>s, looked for (FindShippedConfigDir) only when
// a name needs it. Throws ConfigError.
std::vector<std::string> YamlPaths(const std::vector<std::string>& names, const std::string& dir,
                                   const std::string& kind);

}  // namespace tofguard::app
