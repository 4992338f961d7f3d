#include "nodes/obstacle_memory.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace tofguard::nodes {

void ObstacleMemoryOptions::Describe(OptionVisitor& v) {
  v.Flag("enabled", enabled,
         "keep camera obstacles that left the view, moved by odometry; off: the thesis's scan");
  v.Number("max_age_s", max_age_s, 0.1, 3600.0, unit::kSeconds,
           "a point not seen again for this long is forgotten");
  v.Number("max_travel_m", max_travel_m, 0.05, 100.0, unit::kMetres,
           "a point is forgotten after the robot drove this far since it was seen");
  v.Number("reach_m", reach_m, 0.05, 5.0, unit::kMetres,
           "points farther than this from the footprint are forgotten");
  v.Number("view_margin_px", view_margin_px, 0.0, 20.0, unit::kNone,
           "pixels inside the image border a point must be to count as in view");
  v.Number("max_step_m", max_step_m, 0.01, 10.0, unit::kMetres,
           "odometry moving farther in one cycle is a jump: the map is cleared");
  v.Int("min_sightings", min_sightings, 1, 255, "cycles",
        "a point is kept out of view only if reported in this many cycles");
  v.Number("match_m", match_m, 0.0, 0.5, unit::kMetres,
           "how near an earlier point a report must lie to count as the same");
}

std::string ObstacleMemoryOptions::Validate() const { return ValidateOptions(*this, "memory"); }

ObstacleMemory::ObstacleMemory(const LaserConfig& laser, std::span<const CameraConfig> cameras,
                               const Footprint& footprint)
    : laser_(laser), cameras_(cameras.begin(), cameras.end()), footprint_(footprint) {
  for (const CameraConfig& c : cameras_) body_from_base_.push_back(c.mount.Rotation().transpose());
  points_.reserve(ObstacleMemoryOptions::kCapacity);
  scratch_.reserve(ObstacleMemoryOptions::kCapacity);
}

void ObstacleMemory::Clear() {
  points_.clear();
  last_ = OdometryPose{};
}

bool ObstacleMemory::InView(int camera, double x_m, double y_m, double margin_px) const {
  const CameraConfig& c = cameras_[camera];
  // A point just above the floor: the obstacle's foot, where the camera would see it again.
  const Eigen::Vector3d p(x_m, y_m, 0.02);
  const Eigen::Vector3d dir = body_from_base_[camera] * (p - c.mount.Translation());
  double u = 0.0, v = 0.0;
  if (!BodyDirectionToPixel(c.intrinsics, dir, &u, &v)) return false;
  return u >= margin_px && v >= margin_px && u <= c.intrinsics.width - 1 - margin_px &&
         v <= c.intrinsics.height - 1 - margin_px;
}

namespace {

// Distance from (x, y) to the footprint rectangle, 0 inside it.
double OutsideFootprint(const Footprint& f, double x, double y) {
  const double dx = std::max({-f.rear_m - x, x - f.front_m, 0.0});
  const double dy = std::max(std::abs(y) - f.half_width_m, 0.0);
  return std::hypot(dx, dy);
}

}  // namespace

MemoryReport ObstacleMemory::Update(const ObstacleMemoryOptions& options,
                                    const OdometryPose& odometry, std::span<const bool> camera_ok,
                                    VirtualScan* scan) {
  MemoryReport report;
  const int n = static_cast<int>(scan->range_m.size());
  // MergeScan sizes and clears `remembered`; a scan from elsewhere gets it here.
  if (scan->remembered.size() != static_cast<size_t>(n)) scan->remembered.assign(n, uint8_t{0});
  if (!options.enabled || !odometry.valid) {
    report.cleared = !points_.empty() || last_.valid;
    Clear();
    return report;
  }

  // Move the map into the robot frame of this cycle: p_now = R(-dyaw) (p_last - t), with the
  // motion (t, dyaw) expressed in the last robot frame.
  if (last_.valid) {
    const double c0 = std::cos(last_.yaw_rad), s0 = std::sin(last_.yaw_rad);
    const double wx = odometry.x_m - last_.x_m, wy = odometry.y_m - last_.y_m;
    const double tx = c0 * wx + s0 * wy, ty = -s0 * wx + c0 * wy;
    const double dyaw = odometry.yaw_rad - last_.yaw_rad;
    const double step = std::hypot(tx, ty);
    if (step > options.max_step_m || odometry.stamp_ns < last_.stamp_ns) {
      report.cleared = true;
      points_.clear();
    } else {
      const double c = std::cos(dyaw), s = std::sin(dyaw);
      for (RememberedPoint& p : points_) {
        const double x = p.x_m - tx, y = p.y_m - ty;
        p.x_m = static_cast<float>(c * x + s * y);
        p.y_m = static_cast<float>(-s * x + c * y);
        const double fx = p.first_x_m - tx, fy = p.first_y_m - ty;
        p.first_x_m = static_cast<float>(c * fx + s * fy);
        p.first_y_m = static_cast<float>(-s * fx + c * fy);
        p.travel_m += static_cast<float>(step);
      }
    }
  }
  last_ = odometry;

  // This cycle's camera points (not blocked placeholders), each counting the sightings of the
  // nearest earlier point within match_m.
  const int cameras = std::min<int>(static_cast<int>(cameras_.size()), camera_ok.size());
  const Eigen::Vector2d laser_origin(laser_.mount.x_m, laser_.mount.y_m);
  const double yaw = laser_.mount.yaw_rad;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const float match2 = static_cast<float>(options.match_m * options.match_m);
  scratch_.clear();
  for (int b = 0; b < n && static_cast<int>(scratch_.size()) < ObstacleMemoryOptions::kCapacity;
       ++b) {
    const int sensor = scan->tof_sensor[b];
    const float r = scan->tof_range_m[b];
    if (sensor < 0 || sensor >= cameras || !camera_ok[sensor] || !std::isfinite(r)) continue;
    if (scan->degraded[b] != 0) continue;
    const double a = scan->angle_min_rad + b * static_cast<double>(scan->angle_increment_rad);
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    RememberedPoint p;
    p.x_m = static_cast<float>(laser_origin.x() + cy * lx - sy * ly);
    p.y_m = static_cast<float>(laser_origin.y() + sy * lx + cy * ly);
    p.seen_ns = odometry.stamp_ns;
    p.sensor = static_cast<int8_t>(sensor);
    // The same place as an earlier point whose sightings began within match_m of here: one
    // more sighting of it; else the first.
    p.first_x_m = p.x_m;
    p.first_y_m = p.y_m;
    int seen = 0;
    for (const RememberedPoint& q : points_) {
      const float dx = q.x_m - p.x_m, dy = q.y_m - p.y_m;
      const float fx = q.first_x_m - p.x_m, fy = q.first_y_m - p.y_m;
      if (dx * dx + dy * dy > match2 || fx * fx + fy * fy > match2 || q.sightings <= seen) {
        continue;
      }
      seen = q.sightings;
      p.first_x_m = q.first_x_m;
      p.first_y_m = q.first_y_m;
    }
    p.sightings = static_cast<uint8_t>(std::min(255, seen + 1));
    scratch_.push_back(p);
  }

  // Forget: too old, driven too far, out of reach, back in a healthy camera's view, or out of
  // it without enough sightings.
  const int64_t max_age_ns = static_cast<int64_t>(options.max_age_s * 1e9);
  std::erase_if(points_, [&](const RememberedPoint& p) {
    if (odometry.stamp_ns - p.seen_ns > max_age_ns || p.travel_m > options.max_travel_m) {
      return true;
    }
    if (OutsideFootprint(footprint_, p.x_m, p.y_m) > options.reach_m) return true;
    for (int c = 0; c < cameras; ++c) {
      if (camera_ok[c] && InView(c, p.x_m, p.y_m, options.view_margin_px)) return true;
    }
    return p.sightings < options.min_sightings;
  });

  // Merge what is left into the scan: the nearest point per beam, if nearer than the scan.
  for (const RememberedPoint& p : points_) {
    const Eigen::Vector2d d = Eigen::Vector2d(p.x_m, p.y_m) - laser_origin;
    const double angle = std::remainder(std::atan2(d.y(), d.x()) - yaw, 2.0 * M_PI);
    const int b =
        static_cast<int>(std::lround((angle - scan->angle_min_rad) / scan->angle_increment_rad));
    if (b < 0 || b >= n) continue;  // behind the scan's field of view
    const float r = static_cast<float>(d.norm());
    if (!(r < scan->range_m[b])) continue;
    scan->range_m[b] = r;
    scan->tof_range_m[b] = std::min(scan->tof_range_m[b], r);
    scan->tof_sensor[b] = p.sensor;
    scan->source[b] = p.sensor >= 0 ? CameraSource(p.sensor) : BeamSource::kNone;
    if (scan->remembered[b] == 0) ++report.merged_beams;
    scan->remembered[b] = 1;
  }

  // Remember this cycle's points; full, the oldest go (points are appended in time order).
  const int room = ObstacleMemoryOptions::kCapacity - static_cast<int>(scratch_.size());
  if (static_cast<int>(points_.size()) > room) {
    points_.erase(points_.begin(), points_.begin() + (static_cast<int>(points_.size()) - room));
  }
  points_.insert(points_.end(), scratch_.begin(), scratch_.end());
  report.points = static_cast<int>(points_.size());
  return report;
}

}  // namespace tofguard::nodes
