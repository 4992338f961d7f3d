// The closed-loop drive on the simulated robot (docs/drive.md), one cycle per Step(): the
// simulator renders every sensor from the robot's true pose on a static course, the engine
// makes the virtual scan (with the obstacle memory moved by the wheel odometry), the planner
// (planner/) picks the next command from the scan and the odometry alone, the differential
// drive moves the robot, and its footprint is checked against every object and drop of the
// course. Deterministic: a run is a function of the course, the configs and the seeds.
// `tofguard drive` runs it to the end; the monitor steps it and shows it as it goes.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/engine.h"
#include "hw/course.h"
#include "hw/drive_model.h"
#include "robot/drive_config.h"

namespace tofguard::robot {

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
  bool finished = false;  // the drive has ended: the fields below are final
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
  double odometry_error_m = 0.0;  // odometry against the truth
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

class DriveSession {
 public:
  // Loads the course and the configs and builds the sensors, the engine and the planner.
  // Throws ConfigError naming the file and key.
  explicit DriveSession(const DriveOptions& options);
  ~DriveSession();
  DriveSession(const DriveSession&) = delete;
  DriveSession& operator=(const DriveSession&) = delete;

  // One cycle: sense, make the scan, plan, move and check for contact. Returns false, doing
  // nothing, once the drive has ended (goal, wheel drop or the course's time limit).
  bool Step();
  bool finished() const { return result_.finished; }

  // The engine making the scans (null for a laser-only drive): add sinks before the first
  // Step(); change its options between steps.
  engine::Engine* engine() { return engine_.get(); }
  const engine::RobotConfig& config() const { return config_; }
  const hw::Course& course() const { return course_; }
  const DriveConfig& drive_config() const { return drive_; }

  // The run so far, final once finished(). For the thread that steps.
  const DriveResult& result() const { return result_; }
  // A copy of the run as of the last Step(), for a viewer on another thread. Thread-safe.
  DriveResult Progress() const;

 private:
  struct Sensors;
  void Finish();
  void Publish();

  DriveOptions options_;
  hw::Course course_;
  DriveConfig drive_;
  engine::RobotConfig config_;
  std::unique_ptr<Sensors> sensors_;
  std::optional<engine::FloorModels> models_;
  std::unique_ptr<engine::Engine> engine_;  // stops before the sensors and sinks go
  DriveResult result_;
  mutable std::mutex progress_mutex_;
  DriveResult progress_;
};

// Runs a drive to its end.
DriveResult RunDrive(const DriveOptions& options);

// The course seen from above, for the plot and the monitor: every 1 cm of `area`, hazards
// (at least the contact clearance high) dark grey, what the robot drives over (a threshold, a
// drivable ramp) light, drops blue by depth, the floor white; BGR, 8 bit, with a 0.5 m grid.
struct CourseArea {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;  // course frame, metres
  double px_per_m = 100.0;
  int width() const { return static_cast<int>((x1 - x0) * px_per_m); }
  int height() const { return static_cast<int>((y1 - y0) * px_per_m); }
  // Image pixel of a course point: x to the right, y up.
  cv::Point2d At(double x, double y) const { return {(x - x0) * px_per_m, (y1 - y) * px_per_m}; }
};
// The start, the waypoints and `path` with `pad_m` around, at most `max_px` wide (between 80
// and 250 px per metre).
CourseArea CourseAreaOf(const hw::Course& course, const std::vector<DriveSample>& path,
                        double pad_m, double max_px);
cv::Mat DrawCourse(const hw::Scene& scene, const hw::ContactOptions& contact,
                   const CourseArea& area);

}  // namespace tofguard::robot
