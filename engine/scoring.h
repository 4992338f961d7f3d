// Detection score of virtual scans against the simulator's ground truth, per beam:
//   hazard beam (finite truth t):  hit if |scan - t| <= max(5 cm, 10 % of t); missed if the scan
//                                  reports farther (unsafe); false obstacle if it reports nearer;
//   free beam (truth +inf):        false obstacle if the scan reports any finite range.
// The mean location error is over hits. Pure accumulation, not thread-safe.
#pragma once

#include <cstdint>

#include "engine/engine.h"
#include "engine/types.h"

namespace tofguard::engine {

struct DetectionScore {
  uint64_t scans = 0;
  uint64_t hazard_beams = 0;
  uint64_t hit = 0;
  uint64_t missed = 0;
  uint64_t false_obstacle = 0;
  uint64_t free_beams = 0;
  double sum_error_m = 0.0;

  double mean_error_m() const { return hit > 0 ? sum_error_m / static_cast<double>(hit) : 0.0; }
};

// Tolerance of a hit at hazard range t.
double HitTolerance(double hazard_range_m);

// Adds one scan's beams to *score. Beams beyond the truth's size are ignored.
void ScoreScan(const VirtualScan& scan, const GroundTruth& truth, DetectionScore* score);

// A sink that scores every cycle that carries valid ground truth.
class ScoreSink : public ScanSink {
 public:
  void Consume(const CycleSlot& slot) override;
  const DetectionScore& score() const { return score_; }

 private:
  DetectionScore score_;
};

}  // namespace tofguard::engine
