#include "hw/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/yaml_reader.h"

namespace tofguard::hw {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Hits closer than this to the ray origin are ignored: a ray leaving a surface must not hit
// that surface again through rounding. 1 nm is far below any length the sensors resolve.
constexpr double kMinRange_m = 1e-9;
// Limits for scene values: sizes must be positive (0.1 mm is below anything the sensors see),
// and nothing is farther than 1 km from the robot.
constexpr double kMinSize_m = 1e-4;
constexpr double kMaxSize_m = 1000.0;
constexpr double kMaxCoordinate_m = 1000.0;

// Keeps the nearest candidate hit in *best; best->range_m starts at the ray's maximum range.
// exit_t and exit_normal describe where the ray leaves the object's material again.
void Consider(double t, const Eigen::Vector3d& normal, int id, const Surface& surface,
              double exit_t, const Eigen::Vector3d& exit_normal, RayHit* best) {
  if (t > kMinRange_m && t <= best->range_m) {
    best->hit = true;
    best->range_m = t;
    best->normal = normal;
    best->object_id = id;
    best->surface = surface;
    best->exit_range_m = exit_t;
    best->exit_normal = exit_normal;
  }
}

// The ground is opaque: it has no far side.
void ConsiderGround(double t, const Eigen::Vector3d& normal, const Surface& surface, RayHit* best) {
  Consider(t, normal, kGroundId, surface, t, Eigen::Vector3d::Zero(), best);
}

// The boundary crossings of one object along a ray, for objects whose crossings are found one
// surface at a time (cylinders, tubes): the hit is the first crossing ahead of the origin, its
// exit the next one.
struct Crossings {
  struct Crossing {
    double t;
    Eigen::Vector3d normal;
  };
  std::array<Crossing, 6> items;
  int count = 0;

  // Keeps the crossings sorted by t (insertion: there are at most six).
  void Add(double t, const Eigen::Vector3d& normal) {
    if (count == static_cast<int>(items.size())) return;
    int k = count++;
    for (; k > 0 && items[k - 1].t > t; --k) items[k] = items[k - 1];
    items[k] = {t, normal};
  }
  void ConsiderFirst(int id, const Surface& surface, RayHit* best) const {
    for (int k = 0; k < count; ++k) {
      if (items[k].t <= kMinRange_m) continue;
      const Crossing& exit = k + 1 < count ? items[k + 1] : items[k];
      Consider(items[k].t, items[k].normal, id, surface, exit.t, exit.normal, best);
      return;
    }
  }
};

// Both roots of |p + t q|^2 = r^2 (p, q any dimension), t1 <= t2; false if none or q = 0.
template <typename V>
bool CircleRoots(const V& p, const V& q, double r, double* t1, double* t2) {
  const double a = q.squaredNorm();
  if (a < 1e-18) return false;
  const double b = p.dot(q);
  const double c = p.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  *t1 = (-b - s) / a;
  *t2 = (-b + s) / a;
  return true;
}

Eigen::Vector3d Horizontal(double yaw_rad) { return {std::cos(yaw_rad), std::sin(yaw_rad), 0.0}; }

// Coordinates of (x, y) in a frame at (cx, cy) turned by yaw: along and across.
Eigen::Vector2d Local(double x, double y, double cx, double cy, double yaw_rad) {
  const double dx = x - cx;
  const double dy = y - cy;
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  return {c * dx + s * dy, -s * dx + c * dy};
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scene: " + what);
}

// The first problem with a surface, or "". Tubes cannot be transmissive: the simulator treats
// a transmissive object as thin walls around air, and a tube's wall is a thick annulus.
std::string SurfaceProblem(const Surface& f, bool allow_transmissive) {
  auto unit = [](double r) { return r >= 0.0 && r <= 1.0; };
  if (!unit(f.reflectivity)) return "reflectivity outside [0, 1]";
  if (!unit(f.transmittance) || !unit(f.specular_reflectance)) {
    return "transmittance and specular_reflectance must be in [0, 1]";
  }
  const bool transmissive_kind =
      f.material == Material::kSemiTransparent || f.material == Material::kTransparent;
  if (transmissive_kind != f.transmissive()) {
    return "transmittance must be > 0 exactly for semi_transparent and transparent materials";
  }
  if ((f.material == Material::kSpecular) != f.specular()) {
    return "specular_reflectance must be > 0 exactly for the specular material";
  }
  if (f.transmissive() && !allow_transmissive) return "tubes cannot be transmissive";
  if (f.transmittance >= 1.0) return "transmittance must be below 1";
  if (f.material == Material::kTransparent && f.transmittance < kMinTransparentTransmittance) {
    return "a transparent material passes at least 0.5 (use semi_transparent)";
  }
  if (f.material == Material::kBlack && f.reflectivity > kMaxBlackReflectivity) {
    return "a black material has reflectivity at most 0.2";
  }
  if (f.reflectivity + f.transmittance > 1.0 + 1e-12 ||
      f.reflectivity + f.specular_reflectance > 1.0 + 1e-12) {
    return "reflectivity plus transmittance or specular_reflectance exceeds 1";
  }
  return "";
}

void CheckSurface(const Surface& f, const std::string& what, bool allow_transmissive = true) {
  const std::string problem = SurfaceProblem(f, allow_transmissive);
  Require(problem.empty(), what + ": " + problem);
}

void CheckSpec(const SceneSpec& s) {
  Require(s.floor.reflectivity >= 0.0 && s.floor.reflectivity <= 1.0,
          "floor reflectivity outside [0, 1]");
  for (const Drop& d : s.drops) {
    Require(d.x_max_m > d.x_min_m && d.y_max_m > d.y_min_m && d.depth_m > 0.0,
            "a drop needs x_max > x_min, y_max > y_min and depth > 0");
  }
  for (const Box& b : s.boxes) {
    Require(b.size_x_m > 0 && b.size_y_m > 0 && b.height_m > 0,
            "box '" + b.name + "' needs positive sizes");
    CheckSurface(b.surface, "box '" + b.name + "'");
  }
  for (const Cylinder& c : s.cylinders) {
    Require(c.radius_m > 0 && c.height_m > 0 && c.z_m >= 0,
            "cylinder '" + c.name + "' needs positive sizes and z >= 0");
    CheckSurface(c.surface, "cylinder '" + c.name + "'");
  }
  for (const LyingCylinder& c : s.lying_cylinders) {
    Require(c.radius_m > 0 && c.length_m > 0,
            "lying cylinder '" + c.name + "' needs positive sizes");
    CheckSurface(c.surface, "lying cylinder '" + c.name + "'");
  }
  for (const Tube& t : s.tubes) {
    Require(t.inner_radius_m > 0 && t.outer_radius_m > t.inner_radius_m && t.height_m > 0,
            "tube '" + t.name + "' needs 0 < inner radius < outer radius and positive height");
    CheckSurface(t.surface, "tube '" + t.name + "'", false);
  }
  for (const Wedge& w : s.wedges) {
    Require(w.length_m > 0 && w.width_m > 0 && w.height_m > 0,
            "wedge '" + w.name + "' needs positive sizes");
    CheckSurface(w.surface, "wedge '" + w.name + "'");
  }
  for (const Wall& w : s.walls) {
    Require(std::hypot(w.x2_m - w.x1_m, w.y2_m - w.y1_m) > 0 && w.height_m > 0 && w.thickness_m > 0,
            "wall '" + w.name + "' needs distinct end points and positive sizes");
    CheckSurface(w.surface, "wall '" + w.name + "'");
  }
}

std::string NameOr(const std::string& name, const char* kind, size_t index) {
  return name.empty() ? std::string(kind) + "[" + std::to_string(index) + "]" : name;
}

}  // namespace

Scene::Scene(SceneSpec spec) : spec_(std::move(spec)) {
  CheckSpec(spec_);
  int id = kGroundId;

  // Half-spaces of an oriented block with footprint centre c, along-axis a (unit, horizontal).
  auto add_block = [&](double cx, double cy, double yaw, double sx, double sy, double h,
                       const Surface& surface) {
    const Eigen::Vector3d a = Horizontal(yaw);
    const Eigen::Vector3d b = Horizontal(yaw + M_PI / 2.0);
    const Eigen::Vector3d c(cx, cy, 0.0);
    ConvexSolid s;
    s.planes = {{a, a.dot(c) + sx / 2},        {-a, -a.dot(c) + sx / 2},
                {b, b.dot(c) + sy / 2},        {-b, -b.dot(c) + sy / 2},
                {Eigen::Vector3d::UnitZ(), h}, {-Eigen::Vector3d::UnitZ(), 0.0}};
    s.id = ++id;
    s.surface = surface;
    solids_.push_back(std::move(s));
  };

  for (size_t i = 0; i < spec_.boxes.size(); ++i) {
    const Box& b = spec_.boxes[i];
    add_block(b.x_m, b.y_m, b.yaw_rad, b.size_x_m, b.size_y_m, b.height_m, b.surface);
    names_.push_back(NameOr(b.name, "box", i));
  }
  for (size_t i = 0; i < spec_.cylinders.size(); ++i) {
    const Cylinder& c = spec_.cylinders[i];
    rounds_.push_back(
        {{c.x_m, c.y_m}, c.radius_m, 0.0, c.z_m, c.z_m + c.height_m, ++id, c.surface});
    names_.push_back(NameOr(c.name, "cylinder", i));
  }
  for (size_t i = 0; i < spec_.lying_cylinders.size(); ++i) {
    const LyingCylinder& c = spec_.lying_cylinders[i];
    lying_.push_back({Eigen::Vector3d(c.x_m, c.y_m, c.radius_m), Horizontal(c.yaw_rad), c.radius_m,
                      c.length_m / 2.0, ++id, c.surface});
    names_.push_back(NameOr(c.name, "lying_cylinder", i));
  }
  for (size_t i = 0; i < spec_.tubes.size(); ++i) {
    const Tube& t = spec_.tubes[i];
    rounds_.push_back(
        {{t.x_m, t.y_m}, t.outer_radius_m, t.inner_radius_m, 0.0, t.height_m, ++id, t.surface});
    names_.push_back(NameOr(t.name, "tube", i));
  }
  for (size_t i = 0; i < spec_.wedges.size(); ++i) {
    // Local u along the ascent from the low edge, v across: 0 <= u <= length, |v| <= width / 2,
    // 0 <= z <= height * u / length (u >= 0 follows from the last two).
    const Wedge& w = spec_.wedges[i];
    const Eigen::Vector3d a = Horizontal(w.yaw_rad);
    const Eigen::Vector3d b = Horizontal(w.yaw_rad + M_PI / 2.0);
    const Eigen::Vector3d c(w.x_m, w.y_m, 0.0);
    const Eigen::Vector3d slope_n = w.length_m * Eigen::Vector3d::UnitZ() - w.height_m * a;
    const double slope_norm = slope_n.norm();
    ConvexSolid s;
    s.planes = {{a, a.dot(c) + w.length_m},
                {b, b.dot(c) + w.width_m / 2},
                {-b, -b.dot(c) + w.width_m / 2},
                {-Eigen::Vector3d::UnitZ(), 0.0},
                {slope_n / slope_norm, -w.height_m * a.dot(c) / slope_norm}};
    s.id = ++id;
    s.surface = w.surface;
    solids_.push_back(std::move(s));
    names_.push_back(NameOr(w.name, "wedge", i));
  }
  for (size_t i = 0; i < spec_.walls.size(); ++i) {
    const Wall& w = spec_.walls[i];
    const double dx = w.x2_m - w.x1_m;
    const double dy = w.y2_m - w.y1_m;
    add_block((w.x1_m + w.x2_m) / 2, (w.y1_m + w.y2_m) / 2, std::atan2(dy, dx), std::hypot(dx, dy),
              w.thickness_m, w.height_m, w.surface);
    names_.push_back(NameOr(w.name, "wall", i));
  }

  for (const ConvexSolid& solid : solids_) {
    if (!solid.surface.specular()) continue;
    for (size_t i = 0; i < solid.planes.size(); ++i) {
      MirrorFace face;
      face.normal = solid.planes[i].n;
      face.offset = solid.planes[i].d;
      for (size_t j = 0; j < solid.planes.size(); ++j) {
        if (j != i) face.bounds.emplace_back(solid.planes[j].n, solid.planes[j].d);
      }
      face.reflectance = solid.surface.specular_reflectance;
      face.object_id = solid.id;
      mirrors_.push_back(std::move(face));
    }
  }

  // The ground's height field: constant on every cell of the grid of drop edges.
  for (const Drop& d : spec_.drops) {
    grid_x_.push_back(d.x_min_m);
    grid_x_.push_back(d.x_max_m);
    grid_y_.push_back(d.y_min_m);
    grid_y_.push_back(d.y_max_m);
  }
  for (std::vector<double>* g : {&grid_x_, &grid_y_}) {
    std::sort(g->begin(), g->end());
    g->erase(std::unique(g->begin(), g->end()), g->end());
  }
  const size_t nx = grid_x_.size();
  const size_t ny = grid_y_.size();
  cell_height_.assign((nx + 1) * (ny + 1), 0.0);
  for (size_t i = 1; i < nx; ++i) {
    for (size_t j = 1; j < ny; ++j) {
      const double cx = 0.5 * (grid_x_[i - 1] + grid_x_[i]);
      const double cy = 0.5 * (grid_y_[j - 1] + grid_y_[j]);
      double h = 0.0;
      for (const Drop& d : spec_.drops) {
        if (cx > d.x_min_m && cx < d.x_max_m && cy > d.y_min_m && cy < d.y_max_m) {
          h = std::min(h, -d.depth_m);
        }
      }
      cell_height_[i * (ny + 1) + j] = h;
    }
  }
}

bool MirrorFace::Contains(const Eigen::Vector3d& p) const {
  constexpr double kTolerance_m = 1e-6;
  for (const auto& [n, d] : bounds) {
    if (n.dot(p) > d + kTolerance_m) return false;
  }
  return true;
}

int Scene::CellX(double x) const {
  return static_cast<int>(std::upper_bound(grid_x_.begin(), grid_x_.end(), x) - grid_x_.begin());
}

int Scene::CellY(double y) const {
  return static_cast<int>(std::upper_bound(grid_y_.begin(), grid_y_.end(), y) - grid_y_.begin());
}

double Scene::GroundHeightAt(double x, double y) const {
  if (spec_.drops.empty()) return 0.0;
  return CellHeight(CellX(x), CellY(y));
}

// Walks the ray through the cells of the ground's height field. In a cell of height h the ray
// can meet the horizontal surface z = h; entering a cell whose surface lies above the ray, it
// meets the vertical face between the two cells.
void Scene::CastGround(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_t,
                       RayHit* best) const {
  Surface ground;
  ground.reflectivity = spec_.floor.reflectivity;
  // The ground lies at z <= 0 everywhere: a ray that stays above z = 0 cannot meet it.
  if (o.z() > 0.0 && o.z() + max_t * d.z() > 0.0) return;
  if (spec_.drops.empty()) {
    if (d.z() < 0.0) ConsiderGround(-o.z() / d.z(), Eigen::Vector3d::UnitZ(), ground, best);
    return;
  }
  const int nx = static_cast<int>(grid_x_.size());
  const int ny = static_cast<int>(grid_y_.size());
  int i = CellX(o.x());
  int j = CellY(o.y());
  double h = CellHeight(i, j);
  if (o.z() < h) return;  // starts under the ground
  const int step_i = d.x() > 0.0 ? 1 : -1;
  const int step_j = d.y() > 0.0 ? 1 : -1;
  while (true) {
    double tx = kInfinity;
    if (d.x() > 0.0 && i < nx) tx = (grid_x_[i] - o.x()) / d.x();
    if (d.x() < 0.0 && i > 0) tx = (grid_x_[i - 1] - o.x()) / d.x();
    double ty = kInfinity;
    if (d.y() > 0.0 && j < ny) ty = (grid_y_[j] - o.y()) / d.y();
    if (d.y() < 0.0 && j > 0) ty = (grid_y_[j - 1] - o.y()) / d.y();
    const double t_next = std::min({tx, ty, max_t});
    if (d.z() < 0.0) {
      const double t = (h - o.z()) / d.z();
      if (t <= t_next) {
        ConsiderGround(t, Eigen::Vector3d::UnitZ(), ground, best);
        return;
      }
    }
    if (t_next >= max_t) return;
    const bool cross_x = tx <= ty;
    if (cross_x) i += step_i;
    if (ty <= tx) j += step_j;
    const double h_next = CellHeight(i, j);
    if (o.z() + t_next * d.z() < h_next) {
      const Eigen::Vector3d n =
          cross_x ? Eigen::Vector3d(-step_i, 0.0, 0.0) : Eigen::Vector3d(0.0, -step_j, 0.0);
      ConsiderGround(t_next, n, ground, best);
      return;
    }
    h = h_next;
  }
}

RayHit Scene::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m) const {
  RayHit best;
  best.range_m = max_range_m;

  for (const ConvexSolid& s : solids_) {
    double t_enter = -kInfinity;
    double t_exit = kInfinity;
    const Plane* entry = nullptr;
    const Plane* exit = nullptr;
    bool miss = false;
    for (const Plane& p : s.planes) {
      const double denom = p.n.dot(d);
      const double inside = p.d - p.n.dot(o);  // >= 0 when the origin is on the inner side
      if (std::abs(denom) < 1e-15) {
        if (inside < 0.0) miss = true;
        continue;
      }
      const double t = inside / denom;
      if (denom < 0.0) {
        if (t > t_enter) {
          t_enter = t;
          entry = &p;
        }
      } else if (t < t_exit) {
        t_exit = t;
        exit = &p;
      }
    }
    if (miss || entry == nullptr || exit == nullptr || t_enter > t_exit) continue;
    Consider(t_enter, entry->n, s.id, s.surface, t_exit, exit->n, &best);
  }

  for (const RoundSolid& r : rounds_) {
    const Eigen::Vector2d p = o.head<2>() - r.centre;
    const Eigen::Vector2d q = d.head<2>();
    Crossings crossings;
    auto side = [&](double radius, double sign) {
      double t1 = 0.0;
      double t2 = 0.0;
      if (!CircleRoots(p, q, radius, &t1, &t2)) return;
      for (double t : {t1, t2}) {
        const double z = o.z() + t * d.z();
        if (z < r.bottom || z > r.top) continue;
        const Eigen::Vector2d radial = (p + t * q) / radius;
        crossings.Add(t, Eigen::Vector3d(sign * radial.x(), sign * radial.y(), 0.0));
      }
    };
    side(r.outer_r, 1.0);
    if (r.inner_r > 0.0) side(r.inner_r, -1.0);  // the hole's wall faces the axis
    if (std::abs(d.z()) > 1e-15) {
      for (double cap_z : {r.top, r.bottom}) {
        const double t = (cap_z - o.z()) / d.z();
        const double rho2 = (p + t * q).squaredNorm();
        if (rho2 <= r.outer_r * r.outer_r && rho2 >= r.inner_r * r.inner_r) {
          crossings.Add(t, Eigen::Vector3d(0, 0, cap_z == r.top ? 1.0 : -1.0));
        }
      }
    }
    crossings.ConsiderFirst(r.id, r.surface, &best);
  }

  for (const LyingSolid& c : lying_) {
    const Eigen::Vector3d p = o - c.centre;
    const double s0 = c.axis.dot(p);
    const double sd = c.axis.dot(d);
    const Eigen::Vector3d q = p - s0 * c.axis;  // offset from the axis, perpendicular to it
    const Eigen::Vector3d qd = d - sd * c.axis;
    Crossings crossings;
    double t1 = 0.0;
    double t2 = 0.0;
    if (CircleRoots(q, qd, c.radius, &t1, &t2)) {
      for (double t : {t1, t2}) {
        if (std::abs(s0 + t * sd) <= c.half_length) crossings.Add(t, (q + t * qd) / c.radius);
      }
    }
    if (std::abs(sd) > 1e-15) {
      for (double end : {c.half_length, -c.half_length}) {
        const double t = (end - s0) / sd;
        if ((q + t * qd).squaredNorm() <= c.radius * c.radius) {
          crossings.Add(t, end > 0.0 ? c.axis : Eigen::Vector3d(-c.axis));
        }
      }
    }
    crossings.ConsiderFirst(c.id, c.surface, &best);
  }

  CastGround(o, d, best.range_m, &best);
  if (best.hit) {
    best.point = o + best.range_m * d;
  } else {
    best.range_m = 0.0;
  }
  return best;
}

double Scene::HazardHeightAt(double x, double y) const {
  double top = -kInfinity;  // highest object top covering (x, y)
  for (const Box& b : spec_.boxes) {
    const Eigen::Vector2d l = Local(x, y, b.x_m, b.y_m, b.yaw_rad);
    if (std::abs(l.x()) <= b.size_x_m / 2 && std::abs(l.y()) <= b.size_y_m / 2) {
      top = std::max(top, b.height_m);
    }
  }
  for (const Cylinder& c : spec_.cylinders) {
    if (std::hypot(x - c.x_m, y - c.y_m) <= c.radius_m) top = std::max(top, c.z_m + c.height_m);
  }
  for (const LyingCylinder& c : spec_.lying_cylinders) {
    const Eigen::Vector2d l = Local(x, y, c.x_m, c.y_m, c.yaw_rad);
    if (std::abs(l.x()) <= c.length_m / 2 && std::abs(l.y()) <= c.radius_m) {
      top = std::max(top, c.radius_m + std::sqrt(c.radius_m * c.radius_m - l.y() * l.y()));
    }
  }
  for (const Tube& t : spec_.tubes) {
    const double r = std::hypot(x - t.x_m, y - t.y_m);
    if (r <= t.outer_radius_m && r >= t.inner_radius_m) top = std::max(top, t.height_m);
  }
  for (const Wedge& w : spec_.wedges) {
    if (w.drivable) continue;
    const Eigen::Vector2d l = Local(x, y, w.x_m, w.y_m, w.yaw_rad);
    if (l.x() >= 0.0 && l.x() <= w.length_m && std::abs(l.y()) <= w.width_m / 2) {
      top = std::max(top, w.height_m * l.x() / w.length_m);
    }
  }
  for (const Wall& w : spec_.walls) {
    const double dx = w.x2_m - w.x1_m;
    const double dy = w.y2_m - w.y1_m;
    const Eigen::Vector2d l =
        Local(x, y, (w.x1_m + w.x2_m) / 2, (w.y1_m + w.y2_m) / 2, std::atan2(dy, dx));
    if (std::abs(l.x()) <= std::hypot(dx, dy) / 2 && std::abs(l.y()) <= w.thickness_m / 2) {
      top = std::max(top, w.height_m);
    }
  }
  return top > -kInfinity ? top : GroundHeightAt(x, y);
}

std::string Scene::ObjectName(int object_id) const {
  if (object_id == kGroundId) return "ground";
  if (object_id < 1 || object_id > static_cast<int>(names_.size())) return "none";
  return names_[object_id - 1];
}

// ---- Parsing ----

namespace {

double Coordinate(YamlMap& m, const std::string& key) {
  return m.RequiredDouble(key, -kMaxCoordinate_m, kMaxCoordinate_m);
}
double Size(YamlMap& m, const std::string& key) {
  return m.RequiredDouble(key, kMinSize_m, kMaxSize_m);
}
// reflectivity, material?, transmittance?, specular_reflectance? (scene.h).
Surface ReadSurface(YamlMap& m, bool allow_transmissive = true) {
  Surface f;
  f.reflectivity = m.RequiredDouble("reflectivity", 0.0, 1.0);
  const std::string kind =
      m.Choice("material", "lambertian",
               {"lambertian", "black", "semi_transparent", "transparent", "specular"});
  if (kind == "black") f.material = Material::kBlack;
  if (kind == "semi_transparent") f.material = Material::kSemiTransparent;
  if (kind == "transparent") f.material = Material::kTransparent;
  if (kind == "specular") f.material = Material::kSpecular;
  const bool transmissive_kind =
      f.material == Material::kSemiTransparent || f.material == Material::kTransparent;
  if (transmissive_kind) {
    if (!m.Has("transmittance")) m.Fail("transmittance", "missing required key for " + kind);
    f.transmittance = m.Double("transmittance", 0.0, 1e-6, 0.999);
  } else if (m.Has("transmittance")) {
    m.Fail("transmittance", "only semi_transparent and transparent materials transmit");
  }
  if (f.material == Material::kSpecular) {
    if (!m.Has("specular_reflectance")) {
      m.Fail("specular_reflectance", "missing required key for specular");
    }
    f.specular_reflectance = m.Double("specular_reflectance", 0.0, 1e-6, 1.0);
  } else if (m.Has("specular_reflectance")) {
    m.Fail("specular_reflectance", "only the specular material mirrors");
  }
  const std::string problem = SurfaceProblem(f, allow_transmissive);
  if (!problem.empty()) m.Fail(m.Has("material") ? "material" : "reflectivity", problem);
  return f;
}
double Yaw(YamlMap& m) { return m.AngleDeg("yaw_deg", 0.0, -360.0, 360.0); }

}  // namespace

Scene ParseScene(const std::string& yaml_text, const std::string& source) {
  const YAML::Node document = ParseYaml(yaml_text, source);
  // Nothing but comments (or a truncated copy) is no scene, not a scene of bare floor.
  if (document.size() == 0) throw ConfigError("scene file " + source + " is empty");
  YamlMap root(document, source, "");
  SceneSpec spec = ReadSceneSpec(root);
  root.Finish();
  return Scene(std::move(spec));
}

SceneSpec ReadSceneSpec(YamlMap& root) {
  SceneSpec s;
  s.name = root.String("name", "");
  {
    YamlMap f = root.Map("floor");
    s.floor.reflectivity = f.Double("reflectivity", s.floor.reflectivity, 0.0, 1.0);
    if (f.Has("calibration_reflectivity")) {
      s.floor.calibration_reflectivity = f.Double("calibration_reflectivity", 0.5, 0.0, 1.0);
    }
    f.Finish();
  }
  for (YamlMap& m : root.MapList("drops")) {
    Drop d;
    d.x_min_m = Coordinate(m, "x_min_m");
    d.x_max_m = Coordinate(m, "x_max_m");
    d.y_min_m = Coordinate(m, "y_min_m");
    d.y_max_m = Coordinate(m, "y_max_m");
    d.depth_m = Size(m, "depth_m");
    if (!(d.x_max_m > d.x_min_m)) m.Fail("x_max_m", "must be greater than x_min_m");
    if (!(d.y_max_m > d.y_min_m)) m.Fail("y_max_m", "must be greater than y_min_m");
    m.Finish();
    s.drops.push_back(d);
  }
  for (YamlMap& m : root.MapList("boxes")) {
    Box b;
    b.name = m.String("name", "");
    b.x_m = Coordinate(m, "x_m");
    b.y_m = Coordinate(m, "y_m");
    b.size_x_m = Size(m, "size_x_m");
    b.size_y_m = Size(m, "size_y_m");
    b.height_m = Size(m, "height_m");
    b.yaw_rad = Yaw(m);
    b.surface = ReadSurface(m);
    m.Finish();
    s.boxes.push_back(b);
  }
  for (YamlMap& m : root.MapList("cylinders")) {
    Cylinder c;
    c.name = m.String("name", "");
    c.x_m = Coordinate(m, "x_m");
    c.y_m = Coordinate(m, "y_m");
    c.z_m = m.Double("z_m", 0.0, 0.0, kMaxCoordinate_m);
    c.radius_m = Size(m, "radius_m");
    c.height_m = Size(m, "height_m");
    c.surface = ReadSurface(m);
    m.Finish();
    s.cylinders.push_back(c);
  }
  for (YamlMap& m : root.MapList("lying_cylinders")) {
    LyingCylinder c;
    c.name = m.String("name", "");
    c.x_m = Coordinate(m, "x_m");
    c.y_m = Coordinate(m, "y_m");
    c.radius_m = Size(m, "radius_m");
    c.length_m = Size(m, "length_m");
    c.yaw_rad = Yaw(m);
    c.surface = ReadSurface(m);
    m.Finish();
    s.lying_cylinders.push_back(c);
  }
  for (YamlMap& m : root.MapList("tubes")) {
    Tube t;
    t.name = m.String("name", "");
    t.x_m = Coordinate(m, "x_m");
    t.y_m = Coordinate(m, "y_m");
    t.outer_radius_m = Size(m, "outer_radius_m");
    t.inner_radius_m = Size(m, "inner_radius_m");
    t.height_m = Size(m, "height_m");
    t.surface = ReadSurface(m, false);
    if (!(t.inner_radius_m < t.outer_radius_m)) {
      m.Fail("inner_radius_m", "must be smaller than outer_radius_m");
    }
    m.Finish();
    s.tubes.push_back(t);
  }
  for (YamlMap& m : root.MapList("wedges")) {
    Wedge w;
    w.name = m.String("name", "");
    w.x_m = Coordinate(m, "x_m");
    w.y_m = Coordinate(m, "y_m");
    w.yaw_rad = Yaw(m);
    w.length_m = Size(m, "length_m");
    w.width_m = Size(m, "width_m");
    w.height_m = Size(m, "height_m");
    if (!m.Has("drivable")) m.Fail("drivable", "missing required key (true or false)");
    w.drivable = m.Bool("drivable", true);
    w.surface = ReadSurface(m);
    m.Finish();
    s.wedges.push_back(w);
  }
  for (YamlMap& m : root.MapList("walls")) {
    Wall w;
    w.name = m.String("name", "");
    w.x1_m = Coordinate(m, "x1_m");
    w.y1_m = Coordinate(m, "y1_m");
    w.x2_m = Coordinate(m, "x2_m");
    w.y2_m = Coordinate(m, "y2_m");
    w.height_m = Size(m, "height_m");
    w.thickness_m = m.Double("thickness_m", w.thickness_m, kMinSize_m, kMaxSize_m);
    w.surface = ReadSurface(m);
    if (!(std::hypot(w.x2_m - w.x1_m, w.y2_m - w.y1_m) >= kMinSize_m)) {
      m.Fail("x2_m", "the wall's end points coincide");
    }
    m.Finish();
    s.walls.push_back(w);
  }
  return s;
}

Scene LoadSceneFile(const std::string& path) { return ParseScene(ReadTextFile(path), path); }

}  // namespace tofguard::hw
