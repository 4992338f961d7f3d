// The simulated world: a floor with drops (stairs, landings) and simple solids standing on it,
// with exact analytic ray casting for the simulated sensors and a height map for ground truth.
//
// Frame: the robot's base frame (REP-103, x forward, y left, z up, metres). The robot is static
// at the origin, base_link on the floor between the wheels, its front at x = 0.25 m. The floor
// is the plane z = 0 except inside drops, where it is lower. Every object stands on z = 0, except
// that an upright cylinder may start higher (a bottle's cap above its transparent body).
//
// A Scene is immutable once built, so Cast() and the height queries are thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace tofguard {
class YamlMap;  // core/yaml_reader.h
}  // namespace tofguard

namespace tofguard::hw {

// ---- What a scene file describes (plain data, SI units, angles in radians) ----

// How a surface returns the cameras' near-infrared light. Every return the simulator adds to a
// pixel is one phasor in the pixel's sum (hw/sim_camera.h), so a surface that sends light on
// makes the pixel mix the ranges of everything the light reaches.
enum class Material : uint8_t {
  kLambertian,       // diffuse: `reflectivity` returned as a Lambertian reflector, rest absorbed
  kBlack,            // Lambertian that returns little at 870 nm: reflectivity at most 0.2
  kSemiTransparent,  // a thin wall (a milky plastic cup): `reflectivity` scattered back,
                     // `transmittance` passes on through each crossing of the surface
  kTransparent,      // as semi-transparent, but most light passes (transmittance >= 0.5, clear
                     // plastic or glass)
  kSpecular,         // a mirror (polished tin): `specular_reflectance` reflected about the
                     // normal, `reflectivity` diffuse
};

// The optical properties of one object's surface.
struct Surface {
  Material material = Material::kLambertian;
  double reflectivity = 0.5;          // diffuse (Lambertian) albedo in [0, 1]
  double transmittance = 0.0;         // share of the light passing one crossing of the surface
  double specular_reflectance = 0.0;  // share reflected as by a mirror

  bool transmissive() const { return transmittance > 0.0; }
  bool specular() const { return specular_reflectance > 0.0; }
};

inline constexpr double kMaxBlackReflectivity = 0.2;
inline constexpr double kMinTransparentTransmittance = 0.5;

struct SceneFloor {
  double reflectivity = 0.5;  // Lambertian albedo in [0, 1] of the floor and of every drop
  // The covering the floor model is calibrated on before a run when the run does not load one
  // (thesis Table 4.7: calibrated on one covering, operated on another): its reflectivity, or
  // negative for this floor itself. Not physics: only robot::PrepareFloorModels reads it.
  double calibration_reflectivity = -1.0;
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
  Surface surface;
};

// A solid upright cylinder (a can, a cup) from z_m up to z_m + height_m; z_m > 0 only for a
// part resting on another object (a bottle's cap), which the scene does not check.
struct Cylinder {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;  // bottom
  double radius_m = 0.0;
  double height_m = 0.0;
  Surface surface;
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
  Surface surface;
};

// An upright hollow cylinder open at both ends (a roll of tape): the floor shows through it.
struct Tube {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double outer_radius_m = 0.0;
  double inner_radius_m = 0.0;  // < outer_radius_m
  double height_m = 0.0;
  Surface surface;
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
  Surface surface;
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
  Surface surface;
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
  Surface surface;                                   // of the object hit (the floor: Lambertian)
  int object_id = kNoObjectId;
  // Where the ray leaves the material it entered at range_m: the next crossing of the same
  // object's surface along the ray (its back wall, or a tube's hole), with that surface's
  // outward normal. Equal to range_m with a zero normal for the ground, which has no far side.
  double exit_range_m = 0.0;
  Eigen::Vector3d exit_normal = Eigen::Vector3d::Zero();
};

// A plane face of a specular convex solid (a glossy wall, a box side): the points p with
// normal . p = offset inside every bound (bound normal . p <= bound offset). A mirror makes an
// image of the camera's LED, which lights the floor as a second source (hw/sim_camera.h).
struct MirrorFace {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward, unit
  double offset = 0.0;
  std::vector<std::pair<Eigen::Vector3d, double>> bounds;
  double reflectance = 0.0;
  int object_id = kNoObjectId;

  // Whether p, a point on the face's plane, lies within the face (to within 1 um).
  bool Contains(const Eigen::Vector3d& p) const;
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

  // The plane faces of the specular boxes, wedges and walls (curved mirrors are not listed).
  const std::vector<MirrorFace>& mirror_faces() const { return mirrors_; }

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
    Surface surface;
  };
  // An upright (hollow) cylinder: cylinders have inner radius 0.
  struct RoundSolid {
    Eigen::Vector2d centre;
    double outer_r, inner_r, bottom, top;
    int id;
    Surface surface;
  };
  struct LyingSolid {
    Eigen::Vector3d centre;  // on the axis, at z = radius
    Eigen::Vector3d axis;    // unit, horizontal
    double radius, half_length;
    int id;
    Surface surface;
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
  std::vector<MirrorFace> mirrors_;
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
//   boxes: [{name?, x_m, y_m, size_x_m, size_y_m, height_m, yaw_deg?, SURFACE}]
//   cylinders: [{name?, x_m, y_m, z_m?, radius_m, height_m, SURFACE}]
//   lying_cylinders: [{name?, x_m, y_m, radius_m, length_m, yaw_deg?, SURFACE}]
//   tubes: [{name?, x_m, y_m, outer_radius_m, inner_radius_m, height_m, SURFACE}]
//   wedges: [{name?, x_m, y_m, yaw_deg?, length_m, width_m, height_m, drivable, SURFACE}]
//   walls: [{name?, x1_m, y1_m, x2_m, y2_m, height_m, thickness_m?, SURFACE}]
// where SURFACE is reflectivity, material?, transmittance?, specular_reflectance?:
//   material: lambertian (default) | black | semi_transparent | transparent | specular
//   transmittance: required for semi_transparent (0, 1) and transparent [0.5, 1), else absent
//   specular_reflectance: required for specular (0, 1], else absent
//   reflectivity + transmittance <= 1, reflectivity + specular_reflectance <= 1, black:
//   reflectivity <= 0.2; tubes cannot be transmissive (their walls are not modelled as thin).
// (? = optional: yaw 0, z 0, thickness 0.1 m, name "<kind>[<index>]").
Scene ParseScene(const std::string& yaml_text, const std::string& source);
// The scene keys of `root` (a course file holds them beside its own, hw/course.h); the caller
// finishes `root`. Throws ConfigError naming file, line and key. The spec is checked when a
// Scene is made of it.
SceneSpec ReadSceneSpec(YamlMap& root);
Scene LoadSceneFile(const std::string& path);

}  // namespace tofguard::hw
