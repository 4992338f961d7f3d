// Temporal consistency of a camera's obstacle beams: an obstacle that a camera reports in one
// cycle only (a burst of noise on the far floor, a frame disturbed by the other camera) is
// not passed on until it has been seen again. Cycles run concurrently in the engine's flow
// graph, so the one BeamConfirmer of a camera must be called in cycle order (the engine puts a
// sequencer in front of it): then its output is a function of the cycles alone, not of the
// threads or their scheduling.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/options.h"

namespace tofguard::nodes {

struct TemporalOptions {
  // Cycles in a row that must report an obstacle on a beam before it is passed on; 1 = off
  // (every cycle's beams as they are, the thesis's memoryless chain).
  int confirm_cycles = 1;
  // How far the earlier cycles' obstacle may lie from this one's, in range and in beams, and
  // still confirm it: the robot moves (0.4 m/s: 4 cm per cycle at 10 Hz) and the nearest point
  // per beam jumps between an object's pixels.
  double range_tolerance_m = 0.10;
  int beam_tolerance = 2;
  // An obstacle seen on this many of the beams within beam_tolerance in the same cycle (within
  // range_tolerance_m of it) needs no earlier cycle: an object spans neighbouring beams from
  // the first cycle it is seen, a burst of noise rarely does. 0 = every beam waits.
  int spatial_support = 0;
  // An obstacle whose nearest point per beam is backed by an obstacle (or drop) pixel with at
  // least this many of its 8 neighbours also obstacles or drops needs no earlier cycle: an
  // object is a blob of pixels from the first cycle it is seen, the empty floor's noise is
  // mostly lone pixels. At the image border an object is cut off, so the neighbours beyond it
  // are the border pixels next to them (KeepSupportedPixels). 0 = off. The engine projects
  // the supported pixels separately and passes their beams to Process.
  int pixel_support = 0;

  // Whether Process uses the supported pixels' beams: pixel support on, and something to
  // confirm (with confirm_cycles = 1 every beam passes anyway).
  bool UsesPixelSupport() const { return confirm_cycles > 1 && pixel_support > 0; }

  static constexpr int kMaxConfirmCycles = 4;
  static constexpr int kMaxPixelSupport = 8;
  static constexpr int kMaxBeamTolerance = 10;
  // The first problem, naming the option (temporal.*), or "".
  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// Keeps the last confirm_cycles - 1 cycles' beams of one camera. Not thread-safe; one per
// camera, called once per cycle in cycle order.
class BeamConfirmer {
 public:
  // Sizes the history for `beams` beams (the only allocation); empties it.
  explicit BeamConfirmer(int beams = 0);

  // Filters *beam_range_m in place: a finite beam stays when each of the last
  // confirm_cycles - 1 cycles had a finite range within range_tolerance_m of it on one of the
  // beams within beam_tolerance, or when spatial_support > 0 and at least that many other
  // beams within beam_tolerance have a range within range_tolerance_m of it in this cycle
  // (unfiltered), or when `supported` (the beams of the pixel-supported obstacles, see
  // TemporalOptions::pixel_support; may be null) has a range within range_tolerance_m of it on
  // the same beam, and becomes +inf otherwise; then remembers this cycle's
  // unfiltered beams. `source_failed`: the beams are a blocked placeholder, passed on as they
  // are and remembered as nothing seen (a missing frame confirms nothing). With
  // confirm_cycles = 1 nothing changes, but the cycle is still remembered, so that the option
  // can be switched on between cycles. Size must be the constructor's (throws otherwise).
  void Process(const TemporalOptions& options, bool source_failed, std::vector<float>* beam_range_m,
               const std::vector<float>* supported = nullptr);

 private:
  // Ring of earlier cycles' beams, newest at head_.
  std::array<std::vector<float>, TemporalOptions::kMaxConfirmCycles - 1> history_;
  std::vector<float> current_;
  int head_ = 0;
  int filled_ = 0;  // how many history entries are real cycles
};

// Copies `classes` into *supported (created only if its size differs) with every kObstacle and
// kNegative pixel that has fewer than `min_neighbours` kObstacle or kNegative pixels among its
// 8 neighbours made kFloor. A neighbour beyond the image border is the border pixel next to it
// (the object continues as the border cuts it: an object at the far edge of the view is first
// seen in one column, the image's last), but never the pixel itself: a lone pixel at the border
// has no support, as inside the image.
void KeepSupportedPixels(const cv::Mat_<uint8_t>& classes, int min_neighbours,
                         cv::Mat_<uint8_t>* supported);

}  // namespace tofguard::nodes
