#include "nodes/blocked_sector.h"

#include <algorithm>
#include <cmath>

#include "engine/types.h"

namespace tofguard::nodes {

void ComputeBlockedSector(const PixelGeometry& geometry, const BeamGeometry& beams,
                          std::vector<float>* near_edge_m) {
  near_edge_m->assign(beams.beams, kInf);
  const double c = std::cos(-beams.yaw_rad);
  const double s = std::sin(-beams.yaw_rad);
  for (int v = 0; v < geometry.height; ++v) {
    for (int u = 0; u < geometry.width; ++u) {
      const float d = geometry.floor_range_m(v, u);
      if (!std::isfinite(d)) continue;
      const cv::Vec3f& ray = geometry.ray(v, u);
      const double dx = geometry.origin_m.x() + ray[0] * d - beams.origin_x_m;
      const double dy = geometry.origin_m.y() + ray[1] * d - beams.origin_y_m;
      const double lx = c * dx - s * dy;
      const double ly = s * dx + c * dy;
      const int beam = beams.BeamIndex(std::atan2(ly, lx));
      if (beam < 0) continue;
      const float r = static_cast<float>(std::hypot(lx, ly));
      if (r < (*near_edge_m)[beam]) (*near_edge_m)[beam] = r;
    }
  }
  // Where the view is wider than the pixel spacing, beams between two covered beams are
  // covered too: give them the nearer neighbour so the sector has no free gaps.
  std::vector<float>& e = *near_edge_m;
  int last = -1;
  for (int i = 0; i < static_cast<int>(e.size()); ++i) {
    if (!std::isfinite(e[i])) continue;
    if (last >= 0 && i - last > 1) {
      const float fill = std::min(e[last], e[i]);
      for (int k = last + 1; k < i; ++k) e[k] = fill;
    }
    last = i;
  }
}

}  // namespace tofguard::nodes
