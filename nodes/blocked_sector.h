// The "blocked" report for a camera that delivered nothing usable (SPEC §8): per laser beam,
// the range of the near edge of that camera's floor view, so a consumer reading the scan
// naively stops instead of seeing free space. Computed once per camera and mount. Pure.
#pragma once

#include <vector>

#include "core/robot_model.h"
#include "nodes/projection.h"

namespace tofguard::nodes {

// Per beam: the smallest laser-frame range of the camera's floor points (each pixel's ray
// meeting z = 0, with the pixel's footprint as in ProjectToBeams), +inf for beams the camera
// does not see. Resizes *near_edge_m to beams.beams.
void ComputeBlockedSector(const PixelGeometry& geometry, const BeamGeometry& beams,
                          std::vector<float>* near_edge_m);

}  // namespace tofguard::nodes
