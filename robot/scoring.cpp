#include "robot/scoring.h"

#include <algorithm>
#include <cmath>

namespace tofguard::robot {

double HitTolerance(double hazard_range_m) { return std::max(0.05, 0.10 * hazard_range_m); }

bool DetectedInCycle(const DetectionScore& s) {
  return s.hazard_beams > 0 && s.hit >= 2 && 2 * s.hit >= s.hazard_beams;
}

void DetectionScore::Add(const DetectionScore& o) {
  scans += o.scans;
  scans_seeing += o.scans_seeing;
  scans_detecting += o.scans_detecting;
  hazard_beams += o.hazard_beams;
  hit += o.hit;
  missed += o.missed;
  false_obstacle += o.false_obstacle;
  free_beams += o.free_beams;
  sum_error_m += o.sum_error_m;
}

void ScoreRanges(const std::vector<float>& range_m, const std::vector<float>& truth_m,
                 DetectionScore* total) {
  DetectionScore scan;
  scan.scans = 1;
  const size_t n = std::min(range_m.size(), truth_m.size());
  for (size_t i = 0; i < n; ++i) {
    const double t = truth_m[i];
    // A NaN in the scan would be read as free by a naive consumer: score it as +inf.
    const double r = std::isnan(range_m[i]) ? INFINITY : range_m[i];
    if (std::isinf(t)) {
      ++scan.free_beams;
      if (std::isfinite(r)) ++scan.false_obstacle;
      continue;
    }
    ++scan.hazard_beams;
    const double error = r - t;
    if (std::abs(error) <= HitTolerance(t)) {
      ++scan.hit;
      scan.sum_error_m += std::abs(error);
    } else if (error > 0.0) {
      ++scan.missed;
    } else {
      ++scan.false_obstacle;
    }
  }
  if (scan.hazard_beams >= 2) {
    scan.scans_seeing = 1;
    scan.scans_detecting = DetectedInCycle(scan) ? 1 : 0;
  }
  total->Add(scan);
}

void ScoreScan(const VirtualScan& scan, const GroundTruth& truth, DetectionScore* score) {
  ScoreRanges(scan.range_m, truth.hazard_range_m, score);
}

void ScoreSink::Consume(const engine::CycleSlot& slot) {
  if (!slot.truth.valid) return;
  ScoreScan(slot.scan, slot.truth, &score_);
  if (camera_.size() != slot.results.size()) camera_.resize(slot.results.size());
  const size_t cameras = std::min(slot.truth.camera_hazard_range_m.size(), camera_.size());
  for (size_t c = 0; c < cameras; ++c) {
    ScoreRanges(slot.results[c].beam_range_m, slot.truth.camera_hazard_range_m[c], &camera_[c]);
  }
}

}  // namespace tofguard::robot
