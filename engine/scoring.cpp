#include "engine/scoring.h"

#include <algorithm>
#include <cmath>

namespace tofguard::engine {

double HitTolerance(double hazard_range_m) { return std::max(0.05, 0.10 * hazard_range_m); }

void ScoreScan(const VirtualScan& scan, const GroundTruth& truth, DetectionScore* score) {
  ++score->scans;
  const size_t n = std::min(scan.range_m.size(), truth.hazard_range_m.size());
  for (size_t i = 0; i < n; ++i) {
    const double t = truth.hazard_range_m[i];
    // A NaN in the scan would be read as free by a naive consumer: score it as +inf.
    const double r = std::isnan(scan.range_m[i]) ? INFINITY : scan.range_m[i];
    if (std::isinf(t)) {
      ++score->free_beams;
      if (std::isfinite(r)) ++score->false_obstacle;
      continue;
    }
    ++score->hazard_beams;
    const double error = r - t;
    if (std::abs(error) <= HitTolerance(t)) {
      ++score->hit;
      score->sum_error_m += std::abs(error);
    } else if (error > 0.0) {
      ++score->missed;
    } else {
      ++score->false_obstacle;
    }
  }
}

void ScoreSink::Consume(const CycleSlot& slot) {
  if (slot.truth.valid) ScoreScan(slot.scan, slot.truth, &score_);
}

}  // namespace tofguard::engine
