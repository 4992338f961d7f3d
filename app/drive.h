// The `tofguard drive` job (docs/drive.md): the closed loop of robot/drive_session.h run to
// its end, its summary, JSON and plot, and the matrix of courses and modes.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hw/course.h"
#include "hw/drive_model.h"
#include "robot/drive_config.h"
#include "robot/drive_session.h"

namespace tofguard::app {

using robot::DriveContact;
using robot::DriveOptions;
using robot::DriveResult;
using robot::DriveSample;
using robot::HazardPass;
using robot::RunDrive;

nlohmann::json DriveJson(const DriveResult& result);
void PrintDrive(std::ostream& out, const DriveResult& result);

// The matrix: every course under laser only, A, the default preset, each camera preset with
// and without memory (docs/drive.md's table).
struct DriveMatrixOptions {
  std::string course_dir;            // "" = the shipped config/courses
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
  std::string course_dir;            // "" = the shipped config/courses
  std::string json_path;
  std::string plot_path;
  std::string memory;  // "on", "off", "" = the preset's
  int jobs = 2;
};
CLI::App* AddDriveCommand(CLI::App* cli, DriveCommandOptions* options);
int DriveCommand(DriveCommandOptions options);

}  // namespace tofguard::app
