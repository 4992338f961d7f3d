// Boundary checks of the sensor inputs (SPEC §8, STYLE "errors at the edge"): whether a camera
// frame or a laser scan as delivered may be used, against the frame's own content, the timing
// the trigger chain expected for its cycle and the previous plausible input of the same source.
// A refused input is treated as missing: the engine blocks its source's view and flags it.
// Pure functions over plain data; the history is the caller's (one per source, not shared).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/options.h"
#include "core/types.h"

namespace tofguard::nodes {

// Why an input was not used. kOk first; the names are InputFaultName's.
enum class InputFault : uint8_t {
  kOk = 0,
  kMissing,       // the sensor delivered nothing (Acquire false or threw)
  kWrongSize,     // image size or laser beam count differs from the configuration
  kInvalidFlood,  // more than max_invalid_share of the pixels NaN, +/-inf or negative (laser:
                  // of the beams NaN, negative or beyond range_max_m)
  kNoAmplitude,   // no pixel with amplitude > 0, or a negative amplitude
  kSaturated,     // saturation flag set and more than max_saturated_share of the pixels invalid
  kOverlap,       // exposure overlapped another camera's (interference), if refused
  kFuture,        // exposure (or scan) stamped later than expected + stamp_tolerance_s
  kStale,         // stamped earlier than expected - stamp_tolerance_s, or another cycle's
  kClockBack,     // stamped earlier than the previous plausible input
  kFrozen,        // same cycle, stamp or image content as the previous plausible input
  kLate,          // read out after the deadline (deadline_periods after the expected exposure)
  kBadTiming,     // own stamps inconsistent: exposure end not after its start, read out before
                  // its end, or shorter than its four integrations
  kRecovering,    // plausible, but fewer than recovery_frames good inputs in a row yet
};
inline constexpr int kInputFaultCount = 14;
// "ok", "missing", "wrong_size", ... (snake case, for logs and JSON).
const char* InputFaultName(InputFault fault);
// What it means for an operator, in a few words: "exposure overlapped another camera's".
const char* InputFaultText(InputFault fault);

struct InputCheckOptions {
  double max_invalid_share = 0.5;    // refused above this share of invalid pixels
  double max_saturated_share = 0.2;  // with kFrameSaturated: refused above this invalid share
  bool reject_overlap = true;        // refuse frames flagged kFrameExposureOverlap
  double stamp_tolerance_s = 0.05;   // allowed offset of a stamp from the expected one
  double deadline_periods = 1.5;     // ready later than expected exposure end + this * period
  int recovery_frames = 3;           // good inputs in a row before a source is used again
  // A laser scan with at least this many finite beams and exactly the ranges of the previous
  // one is frozen (real ranges are noisy: identical scans mean a stuck driver). Fewer finite
  // beams (open space reads +inf every time) are not compared; 0 compares none.
  int laser_frozen_min_beams = 20;
  // Real devices (ExpectedInput::live): the newest input of a source is used while it is at
  // most this old at the cycle; older is stale.
  double max_age_s = 0.25;

  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

// What the trigger chain expected of one input.
struct ExpectedInput {
  uint64_t cycle = 0;
  int width = 0;  // cameras: image size; laser: beams in `width`
  int height = 0;
  int64_t exposure_start_ns = 0;  // laser: the scan stamp
  int64_t exposure_end_ns = 0;
  double period_s = 0.1;
  // A real device (hw/ros2): the input is the newest the source has, stamped by the sensor, and
  // exposure_start_ns is the cycle's time on the sensor clock. Future and stale are judged
  // against that time and max_age_s; the same input again (same stamp) is a repeat, not frozen;
  // there is no trigger timing to check (bad timing, late).
  bool live = false;
  // Live: this source's own timeout (its newest input may be this old); 0 = options.max_age_s.
  double max_age_s = 0.0;
};

// The last plausible input of one source and how many good ones came in a row.
struct InputHistory {
  bool has_previous = false;
  uint64_t cycle = 0;
  int64_t stamp_ns = 0;  // cameras: exposure start; laser: scan stamp
  uint64_t hash = 0;
  int good_in_a_row = 0;
  bool healthy = true;  // a source starts trusted; after a fault, recovery_frames good ones
};

// A cheap 64-bit hash of the image's bytes (identical images hash equal).
uint64_t ImageHash(const cv::Mat_<float>& image);

// The first fault of a frame the camera delivered, kOk if usable; *hash gets its distance
// image's ImageHash. Checked in this order: size, same cycle or stamp as the previous (frozen),
// earlier than the previous (clock back), stamps against `expected` (future, stale), its own
// stamps against each other and its integration time (bad timing), the deadline (late), the
// content (invalid flood, saturated, no amplitude), the overlap flag, and last the content hash
// against the previous (frozen). Does not touch the history.
InputFault CheckFrame(const TofFrame& frame, const ExpectedInput& expected,
                      const InputHistory& history, const InputCheckOptions& options,
                      uint64_t* hash);
// The same for a laser scan: beam count (expected.width), frozen by cycle or stamp, clock back,
// future and stale against expected.exposure_start_ns, an invalid flood (more than
// max_invalid_share of the beams IsInvalidLaserRange), and last frozen by content: with at
// least options.laser_frozen_min_beams finite beams *hash gets ScanHash, and the same hash as
// the previous is frozen; otherwise *hash is 0 and the content is not compared.
InputFault CheckScan(const LaserScan& scan, const ExpectedInput& expected,
                     const InputHistory& history, const InputCheckOptions& options, uint64_t* hash);
// A 64-bit hash of a scan's ranges (identical ranges hash equal; never 0).
uint64_t ScanHash(const std::vector<float>& ranges_m);

// Folds one input's check result into its source's history and returns the final verdict:
// (a live repeat, the same stamp as the previous input, does not count towards recovery)
// `fault` itself, or kRecovering for a good input of a source that has not yet delivered
// recovery_frames good inputs in a row since its last fault (the recovery_frames-th good input
// in a row is the first used again). Only a good input (kOk) becomes the previous one that the
// next input is compared with.
InputFault UpdateHistory(InputFault fault, uint64_t cycle, int64_t stamp_ns, uint64_t hash,
                         const InputCheckOptions& options, InputHistory* history);

}  // namespace tofguard::nodes
