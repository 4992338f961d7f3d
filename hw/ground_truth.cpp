#include "hw/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "hw/sim_laser.h"

namespace tofguard::hw {

std::string TruthOptions::Validate() const {
  if (!(min_obstacle_height_m > 0.0 && min_obstacle_height_m < 10.0)) {
    return "min_obstacle_height_m must be in (0, 10)";
  }
  if (!(min_drop_depth_m > 0.0 && min_drop_depth_m < 10.0)) {
    return "min_drop_depth_m must be in (0, 10)";
  }
  if (!(step_m > 0.0 && step_m <= 0.1)) return "step_m must be in (0, 0.1]";
  if (!(tolerance_m > 0.0 && tolerance_m <= step_m)) return "tolerance_m must be in (0, step_m]";
  return "";
}

SceneTruth::SceneTruth(std::shared_ptr<const Scene> scene, const std::vector<CameraConfig>& cameras,
                       const LaserConfig& laser, const TruthOptions& options)
    : scene_(std::move(scene)), options_(options) {
  if (!scene_) throw std::invalid_argument("SceneTruth: no scene");
  const std::string problem = options_.Validate();
  if (!problem.empty()) throw std::invalid_argument("SceneTruth: " + problem);
  for (const CameraConfig& c : cameras) {
    views_.push_back({c.intrinsics, c.mount.Rotation().transpose(), c.mount.Translation()});
  }

  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d origin = LaserOrigin(laser);
  const size_t beams = static_cast<size_t>(std::max(laser.beams, 0));
  hazard_range_m_.resize(beams);
  camera_hazard_range_m_.assign(views_.size(), std::vector<float>(beams));
  for (size_t i = 0; i < beams; ++i) {
    const Eigen::Vector3d dir = LaserBeamDirection(laser, static_cast<int>(i));
    // (b) the scan plane itself.
    const RayHit hit = scene_->Cast(origin, dir, laser.max_range_m);
    const double plane_range = hit.hit ? hit.range_m : kInfinity;
    // (a) the first hazardous floor point in a camera's view, no farther than (b).
    const double limit = std::min(plane_range, laser.max_range_m);
    const auto first = [&](auto&& hazard_at) {
      auto hazard = [&](double r) {
        return hazard_at(origin.x() + r * dir.x(), origin.y() + r * dir.y());
      };
      if (hazard(0.0)) return 0.0;
      const int steps = static_cast<int>(std::ceil(limit / options_.step_m));
      for (int k = 1; k <= steps; ++k) {
        double hi = std::min(k * options_.step_m, limit);
        if (!hazard(hi)) continue;
        double lo = (k - 1) * options_.step_m;
        while (hi - lo > options_.tolerance_m) {
          const double mid = 0.5 * (lo + hi);
          (hazard(mid) ? hi : lo) = mid;
        }
        return hi;
      }
      return kInfinity;
    };
    const double floor_range = first([&](double x, double y) { return IsHazardAt(x, y); });
    hazard_range_m_[i] = static_cast<float>(std::min(plane_range, floor_range));
    for (size_t c = 0; c < views_.size(); ++c) {
      camera_hazard_range_m_[c][i] = static_cast<float>(
          first([&](double x, double y) { return CameraSeesHazardAt(views_[c], x, y); }));
    }
  }
}

bool SceneTruth::InViewOf(const CameraView& view, const Eigen::Vector3d& point) {
  double u = 0.0;
  double v = 0.0;
  if (!BodyDirectionToPixel(view.intrinsics, view.body_from_base * (point - view.origin), &u, &v)) {
    return false;
  }
  // Pixel centres are at integers, so the image spans [-0.5, size - 0.5].
  return u >= -0.5 && u <= view.intrinsics.width - 0.5 && v >= -0.5 &&
         v <= view.intrinsics.height - 0.5;
}

bool SceneTruth::CameraSeesHazardAt(const CameraView& view, double x, double y) const {
  if (!InViewOf(view, Eigen::Vector3d(x, y, 0.0))) return false;
  const double h = scene_->HazardHeightAt(x, y);
  if (h <= -options_.min_drop_depth_m) return true;
  return h >= options_.min_obstacle_height_m &&
         InViewOf(view, Eigen::Vector3d(x, y, options_.min_obstacle_height_m));
}

bool SceneTruth::InCameraFloorView(double x, double y) const {
  const Eigen::Vector3d point(x, y, 0.0);
  for (const CameraView& view : views_) {
    if (InViewOf(view, point)) return true;
  }
  return false;
}

bool SceneTruth::IsHazardAt(double x, double y) const {
  if (!InCameraFloorView(x, y)) return false;
  const double h = scene_->HazardHeightAt(x, y);
  return h >= options_.min_obstacle_height_m || h <= -options_.min_drop_depth_m;
}

void SceneTruth::Fill(uint64_t /*cycle*/, GroundTruth* truth) {
  truth->valid = true;
  truth->hazard_range_m.assign(hazard_range_m_.begin(), hazard_range_m_.end());
  truth->camera_hazard_range_m.resize(camera_hazard_range_m_.size());
  for (size_t c = 0; c < camera_hazard_range_m_.size(); ++c) {
    truth->camera_hazard_range_m[c].assign(camera_hazard_range_m_[c].begin(),
                                           camera_hazard_range_m_[c].end());
  }
}

}  // namespace tofguard::hw
