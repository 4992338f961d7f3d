// `tofguard drive`: the command line, the summary and the top-down plot of app/drive.h.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/command_line.h"
#include "app/drive.h"
#include "app/progress.h"
#include "core/yaml_reader.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

// Course metres to image pixels: x to the right, y up.
struct View {
  double x0, y1, px_per_m;
  cv::Point At(double x, double y) const {
    return cv::Point(static_cast<int>(std::lround((x - x0) * px_per_m)),
                     static_cast<int>(std::lround((y1 - y) * px_per_m)));
  }
};

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          cv::Scalar colour = {30, 30, 30}, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

void Outline(cv::Mat& img, const View& v, const Footprint& f, const hw::Pose2& pose,
             cv::Scalar colour, int thickness) {
  const hw::Pose2 corners_local[] = {{f.front_m, f.half_width_m, 0},
                                     {f.front_m, -f.half_width_m, 0},
                                     {-f.rear_m, -f.half_width_m, 0},
                                     {-f.rear_m, f.half_width_m, 0}};
  std::vector<cv::Point> corners;
  for (const hw::Pose2& c : corners_local) {
    const hw::Pose2 w = hw::Compose(pose, c);
    corners.push_back(v.At(w.x_m, w.y_m));
  }
  cv::polylines(img, corners, true, colour, thickness, cv::LINE_AA);
  // The heading: a tick from the centre to the front.
  const hw::Pose2 nose = hw::Compose(pose, {f.front_m, 0, 0});
  cv::line(img, v.At(pose.x_m, pose.y_m), v.At(nose.x_m, nose.y_m), colour, thickness, cv::LINE_AA);
}

}  // namespace

void WriteDrivePlot(const std::string& path, const hw::Course& course, const Footprint& footprint,
                    const hw::ContactOptions& contact, const DriveResult& r) {
  // The area: the start, the waypoints and the path, with room around.
  const robot::CourseArea area = robot::CourseAreaOf(course, r.samples, 0.8, 1400.0);
  const double x0 = area.x0, y0 = area.y0, x1 = area.x1, y1 = area.y1;
  const View v{x0, y1, area.px_per_m};
  const int map_w = area.width(), map_h = area.height();
  const int title_h = 56, legend_w = 250;
  cv::Mat img(map_h + title_h, map_w + legend_w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map = img(cv::Rect(0, title_h, map_w, map_h));
  robot::DrawCourse(*course.scene, contact, area).copyTo(map);
  // Labels every metre on the course's 0.5 m grid.
  for (double x = std::ceil(x0); x < x1; x += 1.0) {
    Text(map, std::to_string(static_cast<int>(std::round(x))) + " m",
         v.At(x, y0) + cv::Point(3, -5), 0.4, cv::Scalar(130, 130, 130));
  }

  // Detections under the path, the path over them.
  for (const auto& p : r.detections)
    cv::circle(map, v.At(p[0], p[1]), 2, {40, 40, 220}, cv::FILLED);
  for (const auto& p : r.remembered) {
    cv::circle(map, v.At(p[0], p[1]), 2, cv::Scalar(0, 150, 255), cv::FILLED);
  }
  std::vector<cv::Point> truth, odometry;
  for (const DriveSample& s : r.samples) {
    truth.push_back(v.At(s.pose.x_m, s.pose.y_m));
    odometry.push_back(v.At(s.odometry.x_m, s.odometry.y_m));
  }
  if (!odometry.empty()) cv::polylines(map, odometry, false, {180, 180, 180}, 1, cv::LINE_AA);
  if (!truth.empty()) cv::polylines(map, truth, false, {20, 20, 20}, 2, cv::LINE_AA);
  const int per_second = 10;
  for (size_t k = 0; k < r.samples.size(); k += per_second) {
    Outline(map, v, footprint, r.samples[k].pose, {60, 160, 60}, 1);
  }
  if (!r.samples.empty()) Outline(map, v, footprint, r.samples.back().pose, {20, 110, 20}, 2);
  for (size_t i = 0; i < course.waypoints.size(); ++i) {
    const cv::Point p = v.At(course.waypoints[i].x_m, course.waypoints[i].y_m);
    cv::circle(map, p, 7, {200, 120, 0}, 2, cv::LINE_AA);
    if (i + 1 == course.waypoints.size())
      Text(map, "goal", p + cv::Point(10, 5), 0.5, {200, 120, 0});
  }
  for (const DriveContact& c : r.contacts) {
    const cv::Point p = v.At(c.x_m, c.y_m);
    cv::line(map, p + cv::Point(-9, -9), p + cv::Point(9, 9), {0, 0, 230}, 3, cv::LINE_AA);
    cv::line(map, p + cv::Point(-9, 9), p + cv::Point(9, -9), {0, 0, 230}, 3, cv::LINE_AA);
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << c.object << ", " << c.where << ", " << c.speed_mps
      << " m/s";
    Text(map, s.str(), p + cv::Point(12, -10), 0.5, {0, 0, 200}, 1);
  }

  // The title: what ran and how it ended.
  {
    std::ostringstream s;
    s << r.course << "  |  " << r.mode << (r.fault.empty() ? "" : "  |  fault " + r.fault)
      << "  |  " << std::fixed << std::setprecision(2) << r.speed_mps << " m/s";
    Text(img, s.str(), {10, 22}, 0.6, {20, 20, 20}, 1);
    std::ostringstream t;
    t << (r.passed ? "PASSED: " : "FAILED: ") << r.verdict << "  |  " << std::fixed
      << std::setprecision(1) << r.time_s << " s, " << std::setprecision(2) << r.path_m << " m, "
      << r.contacts.size() << " contact(s)";
    Text(img, t.str(), {10, 46}, 0.55, r.passed ? cv::Scalar(20, 120, 20) : cv::Scalar(0, 0, 200),
         1);
  }
  // The legend, beside the map.
  {
    const int x = map_w + 12;
    int y = title_h + 24;
    auto row = [&](const std::string& label, auto draw) {
      draw(cv::Point(x + 12, y - 5));
      Text(img, label, {x + 32, y}, 0.45);
      y += 24;
    };
    row("hazard (>= clearance)", [&](cv::Point p) {
      cv::rectangle(img, p - cv::Point(8, 6), p + cv::Point(8, 6), {90, 90, 90}, cv::FILLED);
    });
    row("driven over", [&](cv::Point p) {
      cv::rectangle(img, p - cv::Point(8, 6), p + cv::Point(8, 6), {170, 215, 235}, cv::FILLED);
    });
    row("drop", [&](cv::Point p) {
      cv::rectangle(img, p - cv::Point(8, 6), p + cv::Point(8, 6), {230, 130, 70}, cv::FILLED);
    });
    row("path (truth)", [&](cv::Point p) {
      cv::line(img, p - cv::Point(10, 0), p + cv::Point(10, 0), {20, 20, 20}, 2);
    });
    row("path (odometry)", [&](cv::Point p) {
      cv::line(img, p - cv::Point(10, 0), p + cv::Point(10, 0), {180, 180, 180}, 1);
    });
    row("robot, every 1 s", [&](cv::Point p) {
      cv::rectangle(img, p - cv::Point(9, 6), p + cv::Point(9, 6), {60, 160, 60}, 1);
    });
    row("camera detection", [&](cv::Point p) { cv::circle(img, p, 3, {40, 40, 220}, cv::FILLED); });
    row("remembered point", [&](cv::Point p) { cv::circle(img, p, 3, {0, 150, 255}, cv::FILLED); });
    row("waypoint", [&](cv::Point p) { cv::circle(img, p, 7, {200, 120, 0}, 2, cv::LINE_AA); });
    row("contact", [&](cv::Point p) {
      cv::line(img, p + cv::Point(-7, -7), p + cv::Point(7, 7), {0, 0, 230}, 3);
      cv::line(img, p + cv::Point(-7, 7), p + cv::Point(7, -7), {0, 0, 230}, 3);
    });
  }
  bool written = false;
  try {
    written = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw ConfigError(path + ": cannot write the plot: " + e.what());
  }
  if (!written) throw ConfigError(path + ": cannot write the plot");
}

CLI::App* AddDriveCommand(CLI::App* cli, DriveCommandOptions* o) {
  CLI::App* c = cli->add_subcommand(
      "drive",
      "Closed loop on the simulated robot: the planner drives a course on the virtual scan; "
      "collisions, clearances, time (docs/drive.md)");
  c->add_option("--course", o->drive.course_path, "Course YAML (config/courses/)")
      ->check(CLI::ExistingFile);
  c->add_flag("--matrix", o->matrix,
              "Every course under laser only, A and the default preset, memory off and on");
  c->add_option("--courses", o->courses, "With --matrix: course names or files (default: all)")
      ->type_name("NAME");
  c->add_option("--course-dir", o->course_dir,
                "Where course names are looked up (default: config/courses of the working "
                "directory, else of the source tree or install the executable is in)")
      ->type_name("DIR");
  c->add_option("--preset", o->drive.preset, "Processing preset (default: the robot config's)")
      ->type_name("NAME");
  c->add_flag("--laser-only", o->drive.laser_only, "The planner on the laser's scan alone");
  c->add_option("--memory", o->memory, "Obstacle memory on or off (default: the preset's)")
      ->check(CLI::IsMember({"on", "off"}));
  c->add_option("--speed", o->drive.speed_mps, "Top speed, m/s (default: the course's)")
      ->check(CLI::Range(0.01, 2.0));
  c->add_option("--config", o->drive.config_path, "Robot config YAML (default: embedded)")
      ->check(CLI::ExistingFile);
  c->add_option("--drive-config", o->drive.drive_config_path,
                "Planner, motion, odometry and contact settings (default: config/drive.yaml)")
      ->check(CLI::ExistingFile);
  app::AddSetOption(c, &o->drive.overrides);
  app::AddJsonOption(c, &o->json_path, "the run (or the matrix)");
  c->add_option("--plot", o->plot_path, "Draw the course, path and contacts top-down into FILE.png")
      ->type_name("FILE")
      ->check(OutputFile());
  c->add_option("--record", o->drive.record_dir, "Record the run's sensor data into DIR")
      ->type_name("DIR");
  c->add_option("--threads", o->drive.threads, "Engine worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  c->add_option("--jobs", o->jobs, "With --matrix: runs in parallel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  return c;
}

int DriveCommand(DriveCommandOptions o) {
  if (!o.memory.empty()) o.drive.memory = o.memory == "on";
  if (o.drive.laser_only && (!o.drive.preset.empty() || o.drive.memory)) {
    throw ConfigError("drive: --laser-only runs no camera processing: drop --preset and --memory");
  }
  auto write_json = [&](const nlohmann::json& j) {
    if (o.json_path.empty()) return;
    std::ofstream out(o.json_path);
    out << j.dump(1) << "\n";
    if (!out) throw ConfigError(o.json_path + ": cannot write the JSON");
  };
  if (o.matrix) {
    if (!o.drive.course_path.empty() || o.drive.laser_only || !o.drive.preset.empty() ||
        o.drive.memory || !o.plot_path.empty() || !o.drive.record_dir.empty()) {
      throw ConfigError(
          "drive --matrix runs every mode itself: drop --course, --laser-only, --preset, "
          "--memory, --plot and --record (use --courses)");
    }
    DriveMatrixOptions m;
    m.course_dir = o.course_dir;
    m.courses = o.courses;
    m.base = o.drive;
    m.jobs = o.jobs;
    const std::vector<DriveResult> results = RunDriveMatrix(m);
    PrintDriveMatrix(std::cout, results);
    nlohmann::json j = nlohmann::json::array();
    for (const DriveResult& r : results) {
      nlohmann::json e = DriveJson(r);
      e.erase("samples");
      j.push_back(e);
    }
    write_json(j);
    return 0;
  }
  if (o.drive.course_path.empty())
    throw ConfigError("drive: --course FILE (or --matrix) is needed");
  // The drive, with its simulated time against the course's limit as the progress: the ETA is
  // the most it can take (a drive ends sooner at its goal).
  DriveResult r;
  {
    robot::DriveSession session(o.drive);
    Progress progress("drive", "s of the course's time limit");
    const auto limit_s = static_cast<uint64_t>(std::ceil(session.course().time_limit_s));
    while (session.Step()) {
      const std::vector<DriveSample>& samples = session.result().samples;
      const double t_s = samples.empty() ? 0.0 : samples.back().t_s;
      progress.Update(std::min(limit_s, static_cast<uint64_t>(t_s)), limit_s);
    }
    progress.Finish();
    r = session.result();
  }
  PrintDrive(std::cout, r);
  write_json(DriveJson(r));
  if (!o.plot_path.empty()) {
    const hw::Course course = hw::LoadCourseFile(o.drive.course_path);
    const engine::RobotConfig config =
        robot::LoadCommandConfig(o.drive.config_path, o.drive.preset, o.drive.overrides);
    const robot::DriveConfig drive = robot::LoadDriveConfig(o.drive.drive_config_path);
    WriteDrivePlot(o.plot_path, course, config.footprint, drive.contact, r);
  }
  return r.passed ? 0 : 3;
}

}  // namespace tofguard::app
