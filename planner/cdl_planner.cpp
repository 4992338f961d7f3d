#include "planner/cdl_planner.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tofguard::planner {

namespace {

constexpr Unit kMps{"m/s", unit::Same, unit::Same};
constexpr Unit kPerMetre{"1/m", unit::Same, unit::Same};
constexpr Unit kRadps{"rad/s", unit::Same, unit::Same};

// Whether p (robot frame at the arc's start) lies in the footprint grown by `margin` once the
// robot has driven s along the arc of curvature k.
bool InsideAt(const Eigen::Vector2d& p, const Footprint& f, double margin, double k, double s) {
  double x = s, y = 0.0, theta = 0.0;
  if (std::abs(k) > 1e-9) {
    theta = k * s;
    x = std::sin(theta) / k;
    y = (1.0 - std::cos(theta)) / k;
  }
  const double c = std::cos(theta), sn = std::sin(theta);
  const double dx = p.x() - x, dy = p.y() - y;
  const double u = c * dx + sn * dy;  // p in the moved robot's frame
  const double w = -sn * dx + c * dy;
  return u <= f.front_m + margin && u >= -f.rear_m - margin &&
         std::abs(w) <= f.half_width_m + margin;
}

// Whether turning on the spot by `angle` (signed) keeps every point out of the footprint grown
// by `margin`, checked every 5 degrees of the turn.
bool TurnIsFree(const std::vector<Eigen::Vector2d>& points, const Footprint& f, double margin,
                double angle) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(angle) / (M_PI / 36))));
  for (int i = 1; i <= steps; ++i) {
    const double theta = angle * i / steps;
    const double c = std::cos(theta), s = std::sin(theta);
    for (const Eigen::Vector2d& p : points) {
      const double u = c * p.x() + s * p.y(), w = -s * p.x() + c * p.y();
      if (u <= f.front_m + margin && u >= -f.rear_m - margin &&
          std::abs(w) <= f.half_width_m + margin) {
        return false;
      }
    }
  }
  return true;
}

// The highest speed that stops within `distance`: v t + v^2 / 2a = d.
double SpeedToStopWithin(double distance, double reaction_s, double deceleration) {
  if (distance <= 0.0) return 0.0;
  const double a = deceleration, t = reaction_s;
  return -a * t + std::sqrt(a * a * t * t + 2.0 * a * distance);
}

double WrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

void PlannerOptions::Describe(OptionVisitor& v) {
  v.Number("max_speed_mps", max_speed_mps, 0.01, 3.0, kMps, "the planner's top speed");
  v.Number("acceleration_mps2", acceleration_mps2, 0.01, 10.0, unit::kMps2, "speed up");
  v.Number("deceleration_mps2", deceleration_mps2, 0.01, 10.0, unit::kMps2, "braking");
  v.Number("max_curvature_per_m", max_curvature_per_m, 0.1, 20.0, kPerMetre,
           "the tightest candidate arc (1 / radius)");
  v.Int("curvatures", curvatures, 1, 201, "", "candidate arcs from -max to +max");
  v.Rule(curvatures % 2 == 1, "curvatures", "must be odd, so that straight ahead is a candidate");
  v.Int("speeds", speeds, 1, 50, "", "candidate speeds within the dynamic window");
  v.Number("max_turn_rate_radps", max_turn_rate_radps, 0.01, 10.0, kRadps,
           "turning on the spot when no arc is free");
  v.Number("lookahead_m", lookahead_m, 0.1, 20.0, unit::kMetres, "free path counted up to");
  v.Number("step_m", step_m, 0.001, 0.5, unit::kMetres, "step along each arc");
  v.Number("margin_m", margin_m, 0.0, 1.0, unit::kMetres, "kept around the footprint");
  v.Number("goal_tolerance_m", goal_tolerance_m, 0.01, 5.0, unit::kMetres,
           "a waypoint this near is reached");
  v.Number("heading_weight", heading_weight, 0.0, 1.0, unit::kNone, "score: heading to goal");
  v.Number("clearance_weight", clearance_weight, 0.0, 1.0, unit::kNone, "score: free path");
  v.Number("speed_weight", speed_weight, 0.0, 1.0, unit::kNone, "score: speed");
  v.Number("progress_weight", progress_weight, 0.0, 1.0, unit::kNone,
           "score: how much nearer the goal the arc's free path leads");
  v.Number("stop_short_m", stop_short_m, 0.0, 1.0, unit::kMetres,
           "stop this much short of the free path: room to turn on the spot");
  v.Number("turn_margin_m", turn_margin_m, 0.0, 1.0, unit::kMetres,
           "kept around the footprint while turning on the spot");
  v.Number("heading_horizon_m", heading_horizon_m, 0.01, 10.0, unit::kMetres,
           "the heading to the goal is judged this far along each arc");
  v.Rule(step_m < lookahead_m, "step_m", "must be less than lookahead_m");
}

std::string PlannerOptions::Validate() const { return ValidateOptions(*this, "planner"); }

std::vector<Eigen::Vector2d> ScanPoints(const VirtualScan& scan, const Mount& laser) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.range_m.size());
  const double c = std::cos(laser.yaw_rad), s = std::sin(laser.yaw_rad);
  for (size_t i = 0; i < scan.range_m.size(); ++i) {
    const double r = scan.range_m[i];
    if (!std::isfinite(r)) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    points.emplace_back(laser.x_m + c * lx - s * ly, laser.y_m + s * lx + c * ly);
  }
  return points;
}

double FreePathLength(const std::vector<Eigen::Vector2d>& points, const Footprint& footprint,
                      double curvature, const PlannerOptions& options) {
  double free = options.lookahead_m;
  // A point farther than the lookahead plus the footprint's reach cannot be touched in time.
  const double reach =
      options.lookahead_m +
      std::hypot(std::max(footprint.front_m, footprint.rear_m), footprint.half_width_m) +
      options.margin_m;
  for (const Eigen::Vector2d& p : points) {
    if (p.norm() > reach) continue;
    for (double s = 0.0; s < free; s += options.step_m) {
      if (InsideAt(p, footprint, options.margin_m, curvature, s)) {
        free = s;
        break;
      }
    }
    if (free <= 0.0) return 0.0;
  }
  return free;
}

namespace {

// The point s along the arc of curvature k from the origin, heading +x.
Eigen::Vector2d AlongArc(double k, double s) {
  if (std::abs(k) < 1e-9) return {s, 0.0};
  return {std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k};
}

}  // namespace

CdlPlanner::CdlPlanner(const PlannerOptions& options, const Footprint& footprint,
                       const Mount& laser)
    : options_(options), footprint_(footprint), laser_(laser) {}

Command CdlPlanner::Plan(const VirtualScan& scan, const Motion& motion, const Eigen::Vector2d& goal,
                         double period_s) {
  const PlannerOptions& o = options_;
  Command best;
  if (goal.norm() <= o.goal_tolerance_m) {
    best.goal_reached = true;
    best.note = "goal";
    return best;
  }
  const std::vector<Eigen::Vector2d> points = ScanPoints(scan, laser_);
  const double goal_bearing = std::atan2(goal.y(), goal.x());
  // Turning on the spot toward the goal (by its bearing, at most 90 deg at a time): safe when
  // the robot has (about) stopped and no point enters the footprint, grown by turn_margin_m,
  // anywhere on the way.
  const double turn = std::clamp(goal_bearing, -std::numbers::pi / 2, std::numbers::pi / 2);
  const bool can_turn = motion.v_mps <= o.deceleration_mps2 * period_s &&
                        TurnIsFree(points, footprint_, o.turn_margin_m, turn);
  // A goal more than 90 deg off the heading is turned to on the spot where that is safe.
  if (std::abs(goal_bearing) > std::numbers::pi / 2 && can_turn) {
    best.w_radps = std::copysign(o.max_turn_rate_radps, goal_bearing);
    best.note = "turning on the spot";
    return best;
  }
  const double cap = std::min(o.max_speed_mps, std::max(0.0, scan.max_speed_mps));
  // The dynamic window: the speeds reachable within one period.
  const double v_low = std::max(0.0, motion.v_mps - o.deceleration_mps2 * period_s);
  const double v_high = std::min(cap, motion.v_mps + o.acceleration_mps2 * period_s);
  double best_score = -1.0;
  for (int i = 0; i < o.curvatures; ++i) {
    const double k = o.curvatures == 1 ? 0.0
                                       : -o.max_curvature_per_m +
                                             2.0 * o.max_curvature_per_m * i / (o.curvatures - 1);
    const double free = FreePathLength(points, footprint_, k, o);
    // Every speed commanded must brake to 0 within the free path, a period of reaction counted.
    const double v_safe = SpeedToStopWithin(free - o.stop_short_m, period_s, o.deceleration_mps2);
    for (int j = 0; j < o.speeds; ++j) {
      const double v = o.speeds == 1 ? v_high : v_low + (v_high - v_low) * j / (o.speeds - 1);
      if (v <= 0.0 || v > v_safe || v_high < v_low) continue;
      // The heading left toward the goal after heading_horizon_m along the arc (or its free
      // path), and how much nearer the goal the free path leads (not beyond the goal).
      const double s = std::min(free, o.heading_horizon_m);
      const Eigen::Vector2d at_s = AlongArc(k, s);
      const double heading = k * s;
      const Eigen::Vector2d to_goal = goal - at_s;
      const double error = std::abs(WrapAngle(std::atan2(to_goal.y(), to_goal.x()) - heading));
      const double progress =
          std::max(0.0, goal.norm() - (goal - AlongArc(k, std::min(free, goal.norm()))).norm());
      const double score = o.heading_weight * (1.0 - error / std::numbers::pi) +
                           o.progress_weight * progress / o.lookahead_m +
                           o.clearance_weight * free / o.lookahead_m +
                           o.speed_weight * v / o.max_speed_mps;
      if (score > best_score) {
        best_score = score;
        best.v_mps = v;
        best.w_radps = k * v;
        best.curvature_per_m = k;
        best.free_m = free;
      }
    }
  }
  if (best_score >= 0.0) {
    turning_ = 0.0;
    return best;
  }
  // No arc can be driven: brake, and turn on the spot, toward the goal's side first, where a
  // quarter turn is free.
  best.v_mps = 0.0;
  best.note = "blocked";
  if (motion.v_mps > o.deceleration_mps2 * period_s) return best;
  // A turn once begun goes on until an arc is free (else it would swing back and forth as the
  // goal's side changes).
  const double first = turning_ != 0.0 ? turning_ : (goal_bearing >= 0.0 ? 1.0 : -1.0);
  turning_ = 0.0;
  for (const double side : {first, -first}) {
    if (TurnIsFree(points, footprint_, o.turn_margin_m, side * std::numbers::pi / 2)) {
      best.w_radps = side * o.max_turn_rate_radps;
      best.note = "turning on the spot";
      turning_ = side;
      break;
    }
  }
  return best;
}

}  // namespace tofguard::planner
