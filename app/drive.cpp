#include "app/drive.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

#include "app/evaluate.h"
#include "app/progress.h"
#include "core/yaml_reader.h"

namespace tofguard::app {

nlohmann::json DriveJson(const DriveResult& r) {
  nlohmann::json j;
  j["course"] = r.course;
  j["mode"] = r.mode;
  j["memory"] = r.memory;
  j["fault"] = r.fault;
  j["speed_mps"] = r.speed_mps;
  j["passed"] = r.passed;
  j["verdict"] = r.verdict;
  j["goal_reached"] = r.goal_reached;
  j["fell"] = r.fell;
  j["time_s"] = r.time_s;
  j["path_m"] = r.path_m;
  j["cycles"] = r.cycles;
  j["needless_stop_cycles"] = r.needless_stop_cycles;
  j["stop_scans"] = r.stop_scans;
  j["odometry_error_m"] = r.odometry_error_m;
  j["wall_s"] = r.wall_s;
  j["contacts"] = nlohmann::json::array();
  for (const DriveContact& c : r.contacts) {
    j["contacts"].push_back({{"t_s", c.t_s},
                             {"object", c.object},
                             {"where", c.where},
                             {"speed_mps", c.speed_mps},
                             {"x_m", c.x_m},
                             {"y_m", c.y_m}});
  }
  j["hazards"] = nlohmann::json::array();
  for (const HazardPass& h : r.hazards) {
    j["hazards"].push_back(
        {{"object", h.object}, {"min_clearance_m", h.min_clearance_m}, {"touched", h.touched}});
  }
  j["samples"] = nlohmann::json::array();
  for (const DriveSample& s : r.samples) {
    j["samples"].push_back({{"t_s", s.t_s},
                            {"x_m", s.pose.x_m},
                            {"y_m", s.pose.y_m},
                            {"yaw_rad", s.pose.yaw_rad},
                            {"odom_x_m", s.odometry.x_m},
                            {"odom_y_m", s.odometry.y_m},
                            {"odom_yaw_rad", s.odometry.yaw_rad},
                            {"v_mps", s.v_mps},
                            {"w_radps", s.w_radps},
                            {"governed_mps", s.governed_mps},
                            {"remembered_beams", s.remembered_beams},
                            {"note", s.note}});
  }
  return j;
}

void PrintDrive(std::ostream& out, const DriveResult& r) {
  out << std::fixed << std::setprecision(2);
  out << "drive " << r.course << " (" << r.mode << (r.fault.empty() ? "" : ", fault " + r.fault)
      << ") at " << r.speed_mps << " m/s: " << (r.passed ? "PASSED" : "FAILED") << ", " << r.verdict
      << "\n";
  out << "  time " << std::setprecision(1) << r.time_s << " s, path " << std::setprecision(2)
      << r.path_m << " m, " << r.cycles << " cycles, " << r.needless_stop_cycles
      << " needless stop cycles, " << r.stop_scans << " stop scans, odometry off by "
      << std::setprecision(3) << r.odometry_error_m << " m\n";
  for (const DriveContact& c : r.contacts) {
    out << "  contact at " << std::setprecision(1) << c.t_s << " s: " << c.object << ", " << c.where
        << ", " << std::setprecision(2) << c.speed_mps << " m/s, at (" << c.x_m << ", " << c.y_m
        << ")\n";
  }
  out << "  nearest approach:";
  for (const HazardPass& h : r.hazards) {
    out << " " << h.object << " " << std::setprecision(2)
        << (std::isfinite(h.min_clearance_m) ? h.min_clearance_m : -1.0) << " m"
        << (h.touched ? " (hit)" : "") << ";";
  }
  out << "\n";
}

std::vector<DriveResult> RunDriveMatrix(const DriveMatrixOptions& options) {
  struct Mode {
    bool laser_only;
    std::string preset;
    bool memory;
  };
  const std::vector<Mode> modes = {{true, "", false},
                                   {false, "A", false},
                                   {false, "A", true},
                                   {false, "", false},
                                   {false, "", true}};
  std::vector<DriveOptions> runs;
  for (const std::string& path : YamlPaths(options.courses, options.course_dir, "course")) {
    for (const Mode& m : modes) {
      DriveOptions d = options.base;
      d.course_path = path;
      d.laser_only = m.laser_only;
      if (!m.preset.empty()) d.preset = m.preset;
      d.memory = m.memory;
      runs.push_back(d);
    }
  }
  std::vector<DriveResult> results(runs.size());
  std::vector<std::string> errors(runs.size());
  std::atomic<size_t> next{0};
  std::atomic<uint64_t> done{0};
  Progress progress("drive --matrix", "runs");
  progress.Update(0, runs.size());
  auto worker = [&] {
    for (size_t i = next++; i < runs.size(); i = next++) {
      try {
        results[i] = RunDrive(runs[i]);
      } catch (const std::exception& e) {
        errors[i] = runs[i].course_path + ": " + e.what();
      }
      progress.Update(++done, runs.size());
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < std::max(1, options.jobs); ++k) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  progress.Finish();
  for (const std::string& e : errors) {
    if (!e.empty()) throw ConfigError(e);
  }
  return results;
}

void PrintDriveMatrix(std::ostream& out, const std::vector<DriveResult>& results) {
  // Courses down, modes across, in the order run; a cell: the verdict, the contacts (object,
  // where, speed) or how it ended, and the time.
  std::vector<std::string> courses, modes;
  auto add = [](std::vector<std::string>* list, const std::string& s) {
    if (std::find(list->begin(), list->end(), s) == list->end()) list->push_back(s);
  };
  for (const DriveResult& r : results) {
    add(&courses, r.course + (r.fault.empty() ? "" : " (" + r.fault + ")"));
    add(&modes, r.mode);
  }
  out << "| course |";
  for (const std::string& m : modes) out << " " << m << " |";
  out << "\n|---|";
  for (size_t i = 0; i < modes.size(); ++i) out << "---|";
  out << "\n";
  for (const std::string& course : courses) {
    out << "| " << course << " |";
    for (const std::string& mode : modes) {
      std::ostringstream cell;
      cell << std::fixed;
      for (const DriveResult& r : results) {
        if (r.mode != mode || r.course + (r.fault.empty() ? "" : " (" + r.fault + ")") != course) {
          continue;
        }
        cell << (r.passed ? "pass" : "**FAIL**") << ": ";
        if (!r.contacts.empty()) {
          for (size_t k = 0; k < r.contacts.size(); ++k) {
            const DriveContact& c = r.contacts[k];
            cell << (k ? ", " : "") << c.object << " " << c.where << " " << std::setprecision(2)
                 << c.speed_mps << " m/s";
          }
        } else {
          cell << (r.goal_reached ? "goal" : (r.fell ? "fell" : "stopped"));
        }
        cell << ", " << std::setprecision(1) << r.time_s << " s";
        if (r.needless_stop_cycles > 0) cell << ", " << r.needless_stop_cycles << " needless";
      }
      out << " " << cell.str() << " |";
    }
    out << "\n";
  }
}

}  // namespace tofguard::app
