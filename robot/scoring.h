// Detection score of virtual scans against the simulator's ground truth, per beam:
//   hazard beam (finite truth t):  hit if |scan - t| <= max(5 cm, 10 % of t); missed if the scan
//                                  reports farther (unsafe); false obstacle if it reports nearer;
//   free beam (truth +inf):        false obstacle if the scan reports any finite range.
// The mean location error is over hits. Pure accumulation, not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "engine/engine.h"

namespace tofguard::robot {

struct DetectionScore {
  uint64_t scans = 0;
  // Scans with at least 2 hazard beams (the sensor sees something), and of those the ones
  // that found it (DetectedInCycle).
  uint64_t scans_seeing = 0;
  uint64_t scans_detecting = 0;
  uint64_t hazard_beams = 0;
  uint64_t hit = 0;
  uint64_t missed = 0;
  uint64_t false_obstacle = 0;
  uint64_t free_beams = 0;
  double sum_error_m = 0.0;

  double mean_error_m() const { return hit > 0 ? sum_error_m / static_cast<double>(hit) : 0.0; }
  void Add(const DetectionScore& other);
};

// Tolerance of a hit at hazard range t.
double HitTolerance(double hazard_range_m);

// Adds one scan's beams to *score (and the scan to scans_seeing / scans_detecting). Beams
// beyond the truth's size are ignored.
void ScoreScan(const VirtualScan& scan, const GroundTruth& truth, DetectionScore* score);
// The same for any per-beam ranges against any per-beam truth (one scan).
void ScoreRanges(const std::vector<float>& range_m, const std::vector<float>& truth_m,
                 DetectionScore* score);

// Whether one scan found what its hazard beams cover: at least half of them, and at least two,
// are hits.
bool DetectedInCycle(const DetectionScore& cycle_score);

// A sink that scores every cycle that carries valid ground truth: the virtual scan against the
// whole truth, and, where the truth has a part per camera, each camera's own beams (its
// CameraResult::beam_range_m, after temporal confirmation) against the hazards it can see
// (GroundTruth::camera_hazard_range_m). A camera's false obstacles include what it sees of a hazard
// whose floor point lies outside its view (a tall object's top), as the truth ignores occlusion.
class ScoreSink : public engine::ScanSink {
 public:
  void Consume(const engine::CycleSlot& slot) override;
  const DetectionScore& score() const { return score_; }
  // Per camera, in config order (sized by the first cycle).
  const std::vector<DetectionScore>& camera_scores() const { return camera_; }

 private:
  DetectionScore score_;
  std::vector<DetectionScore> camera_;
};

}  // namespace tofguard::robot
