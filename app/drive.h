// The `tofguard drive` job (docs/drive.md): the closed loop on the simulated robot. Each cycle
// the simulator renders every sensor from the robot's true pose on a static course, the engine
// makes the virtual scan (with the obstacle memory moved by the wheel odometry), the planner
// (planner/) picks the next command from the scan and the odometry alone, the differential
// drive moves the robot, and its footprint is checked against every object and drop of the
// course. Deterministic: a run is a function of the course, the configs and the seeds.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hw/course.h"
#include "hw/drive_model.h"
#include "robot/drive_config.h"

namespace tofguard::app {

struct DriveOptions {
  std::string course_path;
  std::string config_path;             // "" = embedded default robot
  std::vector<std::string> overrides;  // KEY=VALUE on top of config and preset
  std::string drive_config_path;       // "" = embedded config/drive.yaml
  std::string preset;                  // "" = the robot config's
  bool laser_only = false;             // the planner on the laser's scan alone
  std::optional<bool> memory;          // processing.memory.enabled; unset = the preset's
  double speed_mps = 0.0;              // 0 = the course's
  std::string record_dir;              // "" = none: the inputs, as `run --record` writes them
  int threads = 1;
};

// One contact of the footprint with the course.
struct DriveContact {
  double t_s = 0.0;
  std::string object;  // the scene's object name, or "drop"
  std::string where;   // "front", "side", "rear" or "wheel drop"
  double speed_mps = 0.0;
  double x_m = 0.0, y_m = 0.0;  // course frame
};

// Per hazard of the course: the nearest the footprint came to it.
struct HazardPass {
  std::string object;
  double min_clearance_m = 0.0;
  bool touched = false;
};

// A sample per cycle, for the plot and the JSON.
struct DriveSample {
  double t_s = 0.0;
  hw::Pose2 pose;      // true
  hw::Pose2 odometry;  // as the wheel odometry has it
  double v_mps = 0.0;
  double w_radps = 0.0;
  double governed_mps = 0.0;  // the scan's max_speed_mps
  int remembered_beams = 0;
  std::string note;  // the planner's
};

struct DriveResult {
  std::string course;
  std::string mode;   // "laser only", or the preset, with "+memory" when on
  std::string fault;  // the course's scripted fault, "" if none
  bool memory = false;
  double speed_mps = 0.0;
  bool goal_reached = false;
  bool fell = false;  // a wheel dropped: the run ended there
  double time_s = 0.0;
  double path_m = 0.0;
  int cycles = 0;
  // Cycles the robot was commanded to stand, every sensor in, with no hazard of the course
  // within needless_stop_clearance_m of its footprint: stops the detection caused, not the
  // course.
  int needless_stop_cycles = 0;
  int stop_scans = 0;             // scans whose governed speed was 0
  double odometry_error_m = 0.0;  // at the end, odometry against the truth
  std::vector<DriveContact> contacts;
  std::vector<HazardPass> hazards;
  std::vector<DriveSample> samples;
  // Course-frame camera obstacle points (ToF beams of the merged scan, remembered ones apart)
  // over the run, each cycle's at the true pose: what the plot marks as detections.
  std::vector<std::array<float, 2>> detections;
  std::vector<std::array<float, 2>> remembered;
  double wall_s = 0.0;
  bool passed = false;  // the course's criterion (docs/drive.md)
  std::string verdict;  // why it passed or failed, in a few words
};

DriveResult RunDrive(const DriveOptions& options);

nlohmann::json DriveJson(const DriveResult& result);
void PrintDrive(std::ostream& out, const DriveResult& result);

// The matrix: every course under laser only, A, the default preset, each camera preset with
// and without memory (docs/drive.md's table).
struct DriveMatrixOptions {
  std::string course_dir = "config/courses";
  std::vector<std::string> courses;  // names or paths; empty = all in course_dir
  DriveOptions base;
  int jobs = 2;  // runs in parallel
};
std::vector<DriveResult> RunDriveMatrix(const DriveMatrixOptions& options);
void PrintDriveMatrix(std::ostream& out, const std::vector<DriveResult>& results);

}  // namespace tofguard::app

namespace CLI {
class App;
}

namespace tofguard::app {

// Draws the course top-down (docs/drive.md): the course's objects and drops, the path, the
// robot's outline every second, the camera detections and remembered points, the contacts.
// Throws ConfigError when the PNG cannot be written.
void WriteDrivePlot(const std::string& path, const hw::Course& course, const Footprint& footprint,
                    const hw::ContactOptions& contact, const DriveResult& result);

struct DriveCommandOptions {
  DriveOptions drive;
  std::string preset_cli;
  bool matrix = false;
  std::vector<std::string> courses;  // --matrix: names or paths (default all)
  std::string course_dir = "config/courses";
  std::string json_path;
  std::string plot_path;
  std::string memory;  // "on", "off", "" = the preset's
  int jobs = 2;
};
CLI::App* AddDriveCommand(CLI::App* cli, DriveCommandOptions* options);
int DriveCommand(DriveCommandOptions options);

}  // namespace tofguard::app
