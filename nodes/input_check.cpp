#include "nodes/input_check.h"

#include <cmath>
#include <cstring>
#include <sstream>

namespace tofguard::nodes {

namespace {

int64_t SecondsToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

// Stamps against the previous plausible input and the expected timing.
InputFault CheckStamps(uint64_t cycle, int64_t stamp_ns, const ExpectedInput& expected,
                       const InputHistory& history, const InputCheckOptions& options) {
  if (expected.live) {
    // Earlier than the last input used, while that one is still fresh: out of order. Once it is
    // stale, an earlier stamp is a restarted driver or a stepped clock, judged on its age alone.
    const int64_t max_age_ns =
        SecondsToNs(expected.max_age_s > 0.0 ? expected.max_age_s : options.max_age_s);
    if (history.has_previous && stamp_ns < history.stamp_ns &&
        history.stamp_ns >= expected.exposure_start_ns - max_age_ns) {
      return InputFault::kClockBack;
    }
    if (stamp_ns > expected.exposure_start_ns + SecondsToNs(options.stamp_tolerance_s)) {
      return InputFault::kFuture;
    }
    if (stamp_ns < expected.exposure_start_ns - max_age_ns) {
      return InputFault::kStale;
    }
    return InputFault::kOk;
  }
  if (history.has_previous && (cycle == history.cycle || stamp_ns == history.stamp_ns)) {
    return InputFault::kFrozen;
  }
  if (history.has_previous && stamp_ns < history.stamp_ns) return InputFault::kClockBack;
  const int64_t tolerance_ns = SecondsToNs(options.stamp_tolerance_s);
  if (stamp_ns > expected.exposure_start_ns + tolerance_ns) return InputFault::kFuture;
  if (stamp_ns < expected.exposure_start_ns - tolerance_ns || cycle != expected.cycle) {
    return InputFault::kStale;
  }
  return InputFault::kOk;
}

}  // namespace

const char* InputFaultName(InputFault fault) {
  switch (fault) {
    case InputFault::kOk:
      return "ok";
    case InputFault::kMissing:
      return "missing";
    case InputFault::kWrongSize:
      return "wrong_size";
    case InputFault::kInvalidFlood:
      return "invalid_flood";
    case InputFault::kNoAmplitude:
      return "no_amplitude";
    case InputFault::kSaturated:
      return "saturated";
    case InputFault::kOverlap:
      return "overlap";
    case InputFault::kFuture:
      return "future";
    case InputFault::kStale:
      return "stale";
    case InputFault::kClockBack:
      return "clock_back";
    case InputFault::kFrozen:
      return "frozen";
    case InputFault::kLate:
      return "late";
    case InputFault::kBadTiming:
      return "bad_timing";
    case InputFault::kRecovering:
      return "recovering";
  }
  return "?";
}

const char* InputFaultText(InputFault fault) {
  switch (fault) {
    case InputFault::kOk:
      return "ok";
    case InputFault::kMissing:
      return "delivered nothing";
    case InputFault::kWrongSize:
      return "size differs from the config";
    case InputFault::kInvalidFlood:
      return "too many invalid readings";
    case InputFault::kNoAmplitude:
      return "no amplitude";
    case InputFault::kSaturated:
      return "saturated";
    case InputFault::kOverlap:
      return "exposure overlapped another camera's";
    case InputFault::kFuture:
      return "stamped in the future";
    case InputFault::kStale:
      return "stamp too old";
    case InputFault::kClockBack:
      return "clock went back";
    case InputFault::kFrozen:
      return "frozen: the same frame again";
    case InputFault::kLate:
      return "read out after its deadline";
    case InputFault::kBadTiming:
      return "inconsistent time stamps";
    case InputFault::kRecovering:
      return "recovering: too few good frames yet";
  }
  return "unknown fault";
}

void InputCheckOptions::Describe(OptionVisitor& v) {
  v.Number("max_invalid_share", max_invalid_share, 0.0, 1.0, unit::kNone,
           "a frame with more invalid pixels is refused");
  v.Number("max_saturated_share", max_saturated_share, 0.0, 1.0, unit::kNone,
           "a saturated frame with more invalid pixels is refused");
  v.Flag("reject_overlap", reject_overlap, "refuse frames lit by another camera");
  v.Number("stamp_tolerance_s", stamp_tolerance_s, 1e-6, 10.0, unit::kSeconds,
           "allowed offset of a stamp from the expected one");
  v.Number("deadline_periods", deadline_periods, 0.01, 100.0, unit::kNone,
           "an input later than its exposure end plus this many periods is missing");
  v.Int("recovery_frames", recovery_frames, 1, 1000, "frames",
        "good inputs in a row before a refused source is used again");
  v.Int("laser_frozen_min_beams", laser_frozen_min_beams, 0, 100000, "beams",
        "a scan repeating the last one with this many finite beams is frozen; 0 = off");
  v.Number("max_age_s", max_age_s, 0.001, 10.0, unit::kSeconds,
           "real sensors: an input older than this at the cycle is stale");
}

std::string InputCheckOptions::Validate() const { return ValidateOptions(*this, "engine"); }

uint64_t ImageHash(const cv::Mat_<float>& image) {
  // FNV-1a over 32-bit words in four interleaved lanes (no long multiply chain), then mixed.
  constexpr uint64_t kPrime = 0x100000001b3ull;
  uint64_t lane[4] = {0xcbf29ce484222325ull, 0x84222325cbf29ce4ull, 0x9e3779b97f4a7c15ull,
                      0x7f4a7c159e3779b9ull};
  for (int r = 0; r < image.rows; ++r) {
    const float* row = image[r];
    int c = 0;
    for (; c + 4 <= image.cols; c += 4) {
      for (int k = 0; k < 4; ++k) {
        uint32_t w;
        std::memcpy(&w, row + c + k, sizeof w);
        lane[k] = (lane[k] ^ w) * kPrime;
      }
    }
    for (; c < image.cols; ++c) {
      uint32_t w;
      std::memcpy(&w, row + c, sizeof w);
      lane[0] = (lane[0] ^ w) * kPrime;
    }
  }
  uint64_t h = static_cast<uint64_t>(image.rows) * 0x9e3779b97f4a7c15ull ^ image.cols;
  for (uint64_t l : lane) h = (h ^ l) * kPrime;
  return h;
}

InputFault CheckFrame(const TofFrame& frame, const ExpectedInput& expected,
                      const InputHistory& history, const InputCheckOptions& options,
                      uint64_t* hash) {
  *hash = 0;
  if (frame.distance_m.rows != expected.height || frame.distance_m.cols != expected.width ||
      frame.amplitude.size() != frame.distance_m.size() ||
      frame.intensity.size() != frame.distance_m.size()) {
    return InputFault::kWrongSize;
  }
  if (const InputFault f =
          CheckStamps(frame.cycle, frame.exposure_start_ns, expected, history, options);
      f != InputFault::kOk) {
    return f;
  }
  // A camera exposes its four phase images between exposure start and end and is read out
  // after: stamps that say otherwise come from a broken driver or clock.
  const int64_t exposure_ns = frame.exposure_end_ns - frame.exposure_start_ns;
  if (!expected.live && (exposure_ns <= 0 || frame.ready_ns < frame.exposure_end_ns ||
                         (frame.integration_s > 0.0 &&
                          exposure_ns < SecondsToNs(4.0 * frame.integration_s) - 1000))) {
    return InputFault::kBadTiming;
  }
  const int64_t deadline_ns =
      expected.exposure_end_ns + SecondsToNs(options.deadline_periods * expected.period_s);
  if (!expected.live && frame.ready_ns > deadline_ns) return InputFault::kLate;

  int64_t invalid = 0;
  int64_t lit = 0;
  int64_t negative_amplitude = 0;
  for (int r = 0; r < frame.distance_m.rows; ++r) {
    const float* d = frame.distance_m[r];
    const float* a = frame.amplitude[r];
    for (int c = 0; c < frame.distance_m.cols; ++c) {
      invalid += !(std::isfinite(d[c]) && d[c] >= 0.0f);  // NaN, +/-inf or negative
      lit += a[c] > 0.0f;
      negative_amplitude += a[c] < 0.0f;
    }
  }
  const double pixels = static_cast<double>(frame.distance_m.total());
  const double invalid_share = pixels > 0.0 ? invalid / pixels : 1.0;
  if ((frame.flags & kFrameSaturated) && invalid_share > options.max_saturated_share) {
    return InputFault::kSaturated;
  }
  if (invalid_share > options.max_invalid_share) return InputFault::kInvalidFlood;
  if (lit == 0 || negative_amplitude > 0) return InputFault::kNoAmplitude;
  if (options.reject_overlap && (frame.flags & kFrameExposureOverlap)) return InputFault::kOverlap;
  *hash = ImageHash(frame.distance_m);
  // A live repeat is the same frame again; new stamps on the same image are a stuck driver.
  const bool repeat = expected.live && frame.exposure_start_ns == history.stamp_ns;
  if (history.has_previous && *hash == history.hash && !repeat) return InputFault::kFrozen;
  return InputFault::kOk;
}

uint64_t ScanHash(const std::vector<float>& ranges_m) {
  const cv::Mat_<float> row(1, static_cast<int>(ranges_m.size()),
                            const_cast<float*>(ranges_m.data()));
  return ImageHash(row) | 1;  // odd: never the "not hashed" 0
}

InputFault CheckScan(const LaserScan& scan, const ExpectedInput& expected,
                     const InputHistory& history, const InputCheckOptions& options,
                     uint64_t* hash) {
  *hash = 0;
  if (static_cast<int>(scan.ranges_m.size()) != expected.width) return InputFault::kWrongSize;
  if (const InputFault f = CheckStamps(scan.cycle, scan.stamp_ns, expected, history, options);
      f != InputFault::kOk) {
    return f;
  }
  int finite = 0;
  int invalid = 0;
  for (float r : scan.ranges_m) {
    finite += std::isfinite(r);
    invalid += IsInvalidLaserRange(r, scan.range_max_m);
  }
  const double beams = static_cast<double>(scan.ranges_m.size());
  if (beams == 0.0 || invalid / beams > options.max_invalid_share) return InputFault::kInvalidFlood;
  if (options.laser_frozen_min_beams <= 0) return InputFault::kOk;
  if (finite < options.laser_frozen_min_beams) return InputFault::kOk;
  *hash = ScanHash(scan.ranges_m);
  const bool repeat = expected.live && scan.stamp_ns == history.stamp_ns;
  if (history.has_previous && *hash == history.hash && !repeat) return InputFault::kFrozen;
  return InputFault::kOk;
}

InputFault UpdateHistory(InputFault fault, uint64_t cycle, int64_t stamp_ns, uint64_t hash,
                         const InputCheckOptions& options, InputHistory* history) {
  if (fault != InputFault::kOk) {
    history->healthy = false;
    history->good_in_a_row = 0;
    return fault;
  }
  const bool repeat = history->has_previous && stamp_ns == history->stamp_ns;
  history->has_previous = true;
  history->cycle = cycle;
  history->stamp_ns = stamp_ns;
  history->hash = hash;
  if (!repeat) ++history->good_in_a_row;
  if (!history->healthy && history->good_in_a_row >= options.recovery_frames) {
    history->healthy = true;
  }
  return history->healthy ? InputFault::kOk : InputFault::kRecovering;
}

}  // namespace tofguard::nodes
