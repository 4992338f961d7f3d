// Ground truth for scoring the virtual scan: per laser beam, the range from the laser origin,
// along the beam in the horizontal plane, to the nearest real hazard the robot could hit that
// some sensor could see:
//   (a) a floor point (x, y) where an obstacle at least min_obstacle_height_m high stands or
//       the floor drops at least min_drop_depth_m (Scene::HazardHeightAt; drivable ramps are
//       not hazards), counted only if the point (x, y, 0) falls inside some camera's image
//       (occlusion ignored: the camera's floor view, not what it actually sees), or
//   (b) whatever the laser's own scan plane hits within max_range_m, without noise.
// The smaller of the two; +inf if neither.
// Per camera, also what that camera alone can see, no farther than (b) (behind a wall in the
// scan plane the floor is hidden from it too): a drop whose floor point is in its image, an
// obstacle whose floor point and the point min_obstacle_height_m above it are both in its image
// (at the image's side edges a tilted camera sees a vertical face only partly; a part lower
// than that is no hazard to tell from the floor). The whole truth keeps (a) as above. (a) is found
// by marching along the beam in steps of step_m and bisecting the first crossing down to
// tolerance_m, so obstacles thinner than step_m may be stepped over.
//
// The robot and scene are static, so everything is computed in the constructor; Fill() only
// copies. Not thread-safe (TruthSource), but Fill() does not modify the truth it serves.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/robot_model.h"
#include "hw/scene.h"
#include "hw/sensors.h"

namespace tofguard::hw {

struct TruthOptions {
  // The thesis's smallest hopes: objects under 4 cm (SPEC §6); 3 cm is what counts as a hazard.
  double min_obstacle_height_m = 0.03;
  double min_drop_depth_m = 0.03;
  double step_m = 0.005;       // march step along the beam
  double tolerance_m = 0.001;  // the first crossing is located to within this

  std::string Validate() const;
};

class SceneTruth : public TruthSource {
 public:
  // Throws std::invalid_argument for a null scene or invalid options.
  SceneTruth(std::shared_ptr<const Scene> scene, const std::vector<CameraConfig>& cameras,
             const LaserConfig& laser, const TruthOptions& options = {});

  // valid = true and hazard_range_m = the per-beam ranges (its buffer reused once sized).
  void Fill(uint64_t cycle, GroundTruth* truth) override;

  const std::vector<float>& hazard_range_m() const { return hazard_range_m_; }
  // What camera `camera` alone can see (index as the constructor's cameras).
  const std::vector<float>& camera_hazard_range_m(size_t camera) const {
    return camera_hazard_range_m_.at(camera);
  }
  // Whether the floor point (x, y, 0), base frame, falls inside some camera's image.
  bool InCameraFloorView(double x, double y) const;

 private:
  struct CameraView {
    CameraIntrinsics intrinsics;
    Eigen::Matrix3d body_from_base;
    Eigen::Vector3d origin;
  };

  static bool InViewOf(const CameraView& view, const Eigen::Vector3d& point);
  bool IsHazardAt(double x, double y) const;
  bool CameraSeesHazardAt(const CameraView& view, double x, double y) const;

  std::shared_ptr<const Scene> scene_;
  TruthOptions options_;
  std::vector<CameraView> views_;
  std::vector<float> hazard_range_m_;
  std::vector<std::vector<float>> camera_hazard_range_m_;
};

}  // namespace tofguard::hw
