#include "nodes/blocked_sector.h"

#include "core/types.h"

namespace tofguard::nodes {

void ComputeBlockedSector(const PixelGeometry& geometry, const BeamGeometry& beams,
                          std::vector<float>* near_edge_m) {
  // The floor point of every pixel is exactly what the projection makes of a negative pixel:
  // the point at the expected floor range on its ray, spread over the beams its footprint
  // covers (so the sector has no free gaps); rays that never meet the floor are dropped.
  const cv::Mat_<uint8_t> all_floor_points(geometry.height, geometry.width,
                                           static_cast<uint8_t>(PixelClass::kNegative));
  ProjectionOptions options;
  options.max_height_m = ProjectionOptions::kMaxMaxHeight;  // floor points are at z = 0
  ProjectToBeams(geometry.floor_range_m, all_floor_points, geometry, beams, options, near_edge_m);
}

}  // namespace tofguard::nodes
