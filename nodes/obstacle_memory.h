// Obstacle memory (docs/drive.md): the cameras see the floor from ~11 cm ahead of the bumper
// on, and nothing beside the robot, so an obstacle the robot brakes next to leaves the view
// and a turn sweeps the robot into it (the thesis's side collisions, 5.4). The memory keeps
// the virtual scan's camera obstacle points (obstacles and drop edges) in a robot-centred
// local map moved by odometry, and merges those no camera sees any more back into the scan
// while they are within reach of the footprint. A point is forgotten after max_age_s, after
// the robot has driven max_travel_m since it was seen, beyond reach, when a healthy camera
// sees its place again (its own, current, reading then stands: obstacle or free floor), when
// it was reported in fewer than min_sightings cycles, or with the whole map when odometry is
// missing or jumps. Not thread-safe: one per engine, called in cycle order. No allocation
// after construction.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/options.h"
#include "core/robot_model.h"
#include "core/types.h"

namespace tofguard::nodes {

struct ObstacleMemoryOptions {
  bool enabled = false;  // off: the thesis's memoryless scan
  double max_age_s = 30.0;
  double max_travel_m = 2.0;
  // Points farther than this from the footprint's outline are forgotten.
  double reach_m = 0.5;
  // A point this close (pixels) to a camera's image border is not in its view: the border
  // pixels are lost to the smoothing window and the flying-pixel test.
  double view_margin_px = 3.0;
  // Odometry moving more than this between two cycles is a jump (a reset, a relocalisation):
  // the map is cleared rather than moved.
  double max_step_m = 0.5;
  // A point is kept out of view only if the cameras reported it, within match_m of where it was
  // first seen, in this many cycles: an object stands still on the floor, while what the
  // robot's own pitching makes of the floor at the view's near edge (a ramp's foot) moves with
  // the robot, and a burst of noise is seen once.
  int min_sightings = 3;
  double match_m = 0.05;

  static constexpr int kCapacity = 8192;  // points; beyond, the oldest go
  void Describe(OptionVisitor& v);
  std::string Validate() const;  // the first problem, naming the option (memory.*), or ""
};

// One remembered obstacle point, in the robot frame (base_link) of the last update.
struct RememberedPoint {
  float x_m = 0.0f;
  float y_m = 0.0f;
  int64_t seen_ns = 0;     // stamp of the last cycle a camera reported it
  float travel_m = 0.0f;   // driven since then
  int8_t sensor = -1;      // the camera that reported it
  uint8_t sightings = 1;   // cycles it was reported in (within match_m), up to 255
  float first_x_m = 0.0f;  // where those sightings began, moved with the point
  float first_y_m = 0.0f;
};

struct MemoryReport {
  int points = 0;        // in the map after this update
  int merged_beams = 0;  // beams of the scan whose range a remembered point set
  bool cleared = false;  // the map was emptied this cycle (odometry missing or a jump)
};

class ObstacleMemory {
 public:
  ObstacleMemory() = default;
  ObstacleMemory(const LaserConfig& laser, std::span<const CameraConfig> cameras,
                 const Footprint& footprint);

  // One cycle: moves the map by the odometry since the last update, forgets what options
  // say, merges what remains into *scan (range_m, tof_range_m, tof_sensor, source, and
  // remembered set to 1), then adds this cycle's camera points of *scan (beams that are not
  // a blocked placeholder, of cameras with camera_ok). `odometry` invalid clears the map.
  MemoryReport Update(const ObstacleMemoryOptions& options, const OdometryPose& odometry,
                      std::span<const bool> camera_ok, VirtualScan* scan);
  void Clear();

  // Whether camera `camera` sees the floor point (x, y) of the robot frame, margin_px inside
  // its image.
  bool InView(int camera, double x_m, double y_m, double margin_px) const;
  std::span<const RememberedPoint> points() const { return points_; }

 private:
  LaserConfig laser_;
  std::vector<CameraConfig> cameras_;
  std::vector<Eigen::Matrix3d> body_from_base_;  // per camera, its mount's rotation inverted
  Footprint footprint_;
  std::vector<RememberedPoint> points_;  // capacity kCapacity, reserved once
  std::vector<RememberedPoint> scratch_;
  OdometryPose last_;
};

}  // namespace tofguard::nodes
