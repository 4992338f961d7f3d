// A local planner in the spirit of the thesis's CDL (docs/drive.md): each cycle it scores
// candidate arcs (a curvature and a speed) on the virtual scan alone — the free path length
// the robot's footprint has along each arc, the heading it leaves toward the next waypoint,
// and its speed — and commands the best one it can stop on within its free path. It reads
// only the virtual scan and the robot's own motion (odometry), never a simulator's truth.
// Keeps one bit of state, the side of a turn on the spot in progress. Not thread-safe.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/options.h"
#include "core/robot_model.h"
#include "core/types.h"

namespace tofguard::planner {

struct PlannerOptions {
  double max_speed_mps = 0.4;        // the thesis's test drive
  double acceleration_mps2 = 0.5;    // speed change per second, up
  double deceleration_mps2 = 0.5;    // and down (braking; as nodes/speed_governor.h)
  double max_curvature_per_m = 2.5;  // tightest arc: a 0.4 m radius
  int curvatures = 21;               // candidate arcs, evenly from -max to +max; odd: straight
  int speeds = 5;                    // candidate speeds within the dynamic window
  double max_turn_rate_radps = 1.0;  // turning on the spot, when no arc is free
  double lookahead_m = 2.0;          // free path lengths are counted up to this
  double step_m = 0.02;              // along each arc
  double margin_m = 0.05;            // kept between the footprint and any scan point
  double goal_tolerance_m = 0.10;    // a waypoint this near is reached
  // Weights of the score's terms, each in [0, 1].
  double heading_weight = 0.4;
  double progress_weight = 0.2;
  double clearance_weight = 0.3;
  double speed_weight = 0.1;
  double heading_horizon_m = 0.5;  // the heading is judged this far along each arc
  double turn_margin_m = 0.02;     // kept around the footprint while turning on the spot
  // Every arc stops this much short of its free path, so that a robot that had to stop can
  // still turn on the spot (the footprint's corners sweep 6 cm beyond its front).
  double stop_short_m = 0.10;

  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;  // the first problem, naming the option (planner.*), or ""
};

// The robot's own motion, from odometry.
struct Motion {
  double v_mps = 0.0;    // forward speed
  double w_radps = 0.0;  // yaw rate
};

struct Command {
  double v_mps = 0.0;
  double w_radps = 0.0;
  bool goal_reached = false;
  // The arc chosen (curvature, its free path length) and why no arc was taken, if none was.
  double curvature_per_m = 0.0;
  double free_m = 0.0;
  std::string note;  // "", "goal", "turning on the spot", "blocked"
};

// Scan points in the robot frame (base_link, REP 103): every finite beam of scan.range_m (a
// blocked placeholder is an obstacle like any other) from the laser at `laser`.
std::vector<Eigen::Vector2d> ScanPoints(const VirtualScan& scan, const Mount& laser);

// How far the footprint, kept `margin_m` larger on every side, can drive along the arc of
// curvature `curvature` (1/m, positive to the left) before it touches one of `points`; at most
// lookahead_m, in steps of step_m. 0 when a point is inside it already.
double FreePathLength(const std::vector<Eigen::Vector2d>& points, const Footprint& footprint,
                      double curvature, const PlannerOptions& options);

class CdlPlanner {
 public:
  CdlPlanner(const PlannerOptions& options, const Footprint& footprint, const Mount& laser);

  // The command for the next `period_s` toward `goal` (robot frame, metres), on `scan` whose
  // governed speed (scan.max_speed_mps, 0 on a stop) caps the speed, from `motion`. Every
  // speed commanded can be braked to 0 within its arc's free path less the margin, counting
  // one period of reaction.
  Command Plan(const VirtualScan& scan, const Motion& motion, const Eigen::Vector2d& goal,
               double period_s);

  const PlannerOptions& options() const { return options_; }

 private:
  PlannerOptions options_;
  Footprint footprint_;
  Mount laser_;
  double turning_ = 0.0;  // the side (+1 left, -1 right) of a turn on the spot in progress
};

}  // namespace tofguard::planner
