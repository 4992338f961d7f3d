// The simulated world: a floor with drops (stairs, landings) and simple solids standing on it,
// with exact analytic ray casting for the simulated sensors and a height map for ground truth.
//
// Frame: the robot's base frame (REP-103, x forward, y left, z up, metres). The robot is static
// at the origin, base_link on the floor between the wheels, its front at x = 0.25 m. The floor
// is the plane z = 0 except inside drops, where it is lower. Every object stands on z = 0.
//
// A Scene is immutable once built, so Cast() and the height queries are thread-safe.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tofguard::hw {

// ---- What a scene file describes (plain data, SI units, angles in radians) ----

struct SceneFloor {
  double reflectivity = 0.5;  // Lambertian albedo in [0, 1] of the floor and of every drop
};

// An axis-aligned rectangle where the floor lies at z = -depth_m, with vertical faces at its
// edges down to the lower level. Where drops overlap, the deepest one wins, so a stairway is a
// row of rectangles of increasing depth and a landing may be one large rectangle.
struct Drop {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double depth_m = 0.0;  // > 0
};

// A solid block: centre of its footprint (x, y), size along its own axes, yaw about z.
struct Box {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double size_x_m = 0.0;
  double size_y_m = 0.0;
  double height_m = 0.0;
  double yaw_rad = 0.0;
  double reflectivity = 0.5;
};

// A solid upright cylinder (a can, a cup).
struct Cylinder {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  double height_m = 0.0;
  double reflectivity = 0.5;
};

// A solid cylinder lying on the floor (a pencil case): axis horizontal at z = radius, through
// (x, y), along yaw; length_m is its extent along the axis.
struct LyingCylinder {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  double length_m = 0.0;
  double yaw_rad = 0.0;
  double reflectivity = 0.5;
};

// An upright hollow cylinder open at both ends (a roll of tape): the floor shows through it.
struct Tube {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double outer_radius_m = 0.0;
  double inner_radius_m = 0.0;  // < outer_radius_m
  double height_m = 0.0;
  double reflectivity = 0.5;
};

// A ramp: a solid wedge whose top rises linearly from 0 at its low edge to height_m at its
// high end. (x, y) is the centre of the low edge; yaw is the direction of ascent.
struct Wedge {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double length_m = 0.0;  // horizontal run, along yaw
  double width_m = 0.0;   // across yaw
  double height_m = 0.0;  // rise at the high end
  bool drivable = true;   // a drivable ramp is not a hazard in the ground truth
  double reflectivity = 0.5;
};

// A straight wall: a box whose centre line runs from (x1, y1) to (x2, y2) on the floor,
// thickness_m across it (half on each side).
struct Wall {
  std::string name;
  double x1_m = 0.0;
  double y1_m = 0.0;
  double x2_m = 0.0;
  double y2_m = 0.0;
  double height_m = 0.0;
  double thickness_m = 0.1;
  double reflectivity = 0.5;
};

struct SceneSpec {
  std::string name;
  SceneFloor floor;
  std::vector<Drop> drops;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<LyingCylinder> lying_cylinders;
  std::vector<Tube> tubes;
  std::vector<Wedge> wedges;
  std::vector<Wall> walls;
};

// ---- Ray casting ----

// Object ids in RayHit: the ground (floor, drops and their faces) is kGroundId; objects are
// numbered from 1 in the order boxes, cylinders, lying_cylinders, tubes, wedges, walls.
inline constexpr int kNoObjectId = -1;
inline constexpr int kGroundId = 0;

struct RayHit {
  bool hit = false;
  double range_m = 0.0;                              // along the unit ray, metres
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // base frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal of the surface hit
  double reflectivity = 0.0;
  int object_id = kNoObjectId;
};

class Scene {
 public:
  // Throws std::invalid_argument if the spec is impossible (the checks ParseScene reports with
  // file and line); a default-constructed scene is an empty floor.
  explicit Scene(SceneSpec spec = {});

  const SceneSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }

  // Nearest surface along origin + t * unit_dir for 0 < t <= max_range_m: exact analytic
  // intersections with every object, the floor, the lower levels of drops and their vertical
  // faces. A ray starting inside a solid does not see that solid.
  RayHit Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
              double max_range_m) const;

  // Height of the walkable ground at (x, y): 0 on the floor, -depth inside a drop.
  double GroundHeightAt(double x, double y) const;
  // Signed height, relative to the robot's floor (z = 0), of what stands at (x, y): the top of
  // the highest non-drivable object covering the point (> 0), else the ground height (< 0 in a
  // drop, 0 on free floor). Drivable ramps count as free floor; the hole of a tube is floor.
  double HazardHeightAt(double x, double y) const;

  // "box[0]", or the object's name if it has one; "ground" for kGroundId.
  std::string ObjectName(int object_id) const;
  int object_count() const { return static_cast<int>(names_.size()); }

 private:
  // A convex polyhedron as half-spaces n . p <= d (boxes, wedges, walls).
  struct Plane {
    Eigen::Vector3d n;
    double d;
  };
  struct ConvexSolid {
    std::vector<Plane> planes;
    int id;
    double reflectivity;
  };
  // An upright (hollow) cylinder: cylinders have inner radius 0.
  struct RoundSolid {
    Eigen::Vector2d centre;
    double outer_r, inner_r, height;
    int id;
    double reflectivity;
  };
  struct LyingSolid {
    Eigen::Vector3d centre;  // on the axis, at z = radius
    Eigen::Vector3d axis;    // unit, horizontal
    double radius, half_length;
    int id;
    double reflectivity;
  };

  void CastGround(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_t,
                  RayHit* best) const;
  int CellX(double x) const;
  int CellY(double y) const;
  double CellHeight(int i, int j) const { return cell_height_[i * (grid_y_.size() + 1) + j]; }

  SceneSpec spec_;
  std::vector<ConvexSolid> solids_;
  std::vector<RoundSolid> rounds_;
  std::vector<LyingSolid> lying_;
  std::vector<std::string> names_;  // by object id - 1
  // The ground as a piecewise-constant height field on the grid of all drop edges: cell (i, j)
  // lies between grid_x_[i - 1] and grid_x_[i] (unbounded at both ends), likewise in y.
  std::vector<double> grid_x_;
  std::vector<double> grid_y_;
  std::vector<double> cell_height_;
};

// Parses a scene document; `source` names it in errors. Every mapping is strict: unknown keys,
// wrong types and impossible values are ConfigErrors naming source:line: key.
// File keys (lengths in metres, angles in degrees):
//   name: string
//   floor: {reflectivity}
//   drops: [{x_min_m, x_max_m, y_min_m, y_max_m, depth_m}]
//   boxes: [{name?, x_m, y_m, size_x_m, size_y_m, height_m, yaw_deg?, reflectivity}]
//   cylinders: [{name?, x_m, y_m, radius_m, height_m, reflectivity}]
//   lying_cylinders: [{name?, x_m, y_m, radius_m, length_m, yaw_deg?, reflectivity}]
//   tubes: [{name?, x_m, y_m, outer_radius_m, inner_radius_m, height_m, reflectivity}]
//   wedges: [{name?, x_m, y_m, yaw_deg?, length_m, width_m, height_m, drivable, reflectivity}]
//   walls: [{name?, x1_m, y1_m, x2_m, y2_m, height_m, thickness_m?, reflectivity}]
// (? = optional: yaw 0, thickness 0.1 m, name "<kind>[<index>]").
Scene ParseScene(const std::string& yaml_text, const std::string& source);
Scene LoadSceneFile(const std::string& path);

}  // namespace tofguard::hw
