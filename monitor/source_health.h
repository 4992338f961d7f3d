// The health panel's state as a pure function of the newest snapshot: per source (each camera,
// the laser) the age of its last usable data and its rate, both on the sensor's own clock, its
// drop count and whether it is in use, refused or stale, with the reason; and whether the scan
// handed to the planner is degraded. No ImGui here: the panel draws this, the tests check it.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "engine/config.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::monitor {

enum class SourceState : uint8_t {
  kOk,       // its input of the newest cycle was used
  kRefused,  // not used in the newest cycle, but its last usable data is at most 2 periods old
  kStale,    // no usable data for more than two periods (or never): red, its points grey
};
const char* SourceStateName(SourceState state);

struct SourceStatus {
  SourceState state = SourceState::kStale;
  bool ever_delivered = false;
  double age_s = 0.0;    // of its last usable data at the newest cycle (sensor clock) + extra age
  double rate_hz = 0.0;  // usable deliveries per second, from the sensor's stamps
  double expected_rate_hz = 0.0;  // the robot's cycle rate
  uint64_t drops = 0;             // cycles in which it delivered nothing usable
  // Why it is not in use ("" when kOk): the boundary check's reason ("missing", "frozen", ...),
  // "processing step failed", or "never delivered".
  std::string reason;
};

struct HealthModel {
  bool valid = false;  // a cycle has arrived
  // As CycleSnapshot::sources: cameras by sensor id, the laser at robot::kLaserSource.
  std::array<SourceStatus, kMaxCameras + 1> sources;
  int cameras = 0;  // the robot's: sources[0 .. cameras - 1] are in use
  // The sources in use, cameras first, the laser last.
  std::vector<SourceStatus> InUse() const;
  bool degraded = false;  // VirtualScan::degraded_any of the newest scan
  int degraded_beams = 0;
  int sources_out = 0;
  double max_speed_mps = 0.0;  // the speed governor's, lowered while degraded
};

// A source is stale when its last usable data is older than this many periods.
inline constexpr double kStalePeriods = 2.0;

// The health of `snapshot`'s sources for a robot cycling at `rate_hz`. `extra_age_s` is added to
// every age: the wall time since the snapshot's cycle left the graph while the engine runs (a
// stalled engine makes every source stale), 0 for a paused engine or a still picture.
HealthModel ComputeHealth(const robot::CycleSnapshot& snapshot, double rate_hz, double extra_age_s);

// The status bar over the dashboard: what the planner gets, read first. STOP when the governed
// speed is 0, DEGRADED while a source is out, NO DATA when no new cycle came for more than
// kStalePeriods (a stalled engine, a lost connection), else OK; with the reason per source out.
enum class ScanVerdict : uint8_t { kOk, kDegraded, kStop, kNoData };
struct StatusSummary {
  ScanVerdict verdict = ScanVerdict::kNoData;
  std::string headline;              // "OK", "DEGRADED", "STOP", "NO DATA"
  std::vector<std::string> reasons;  // "left camera refused: exposure overlapped another camera's"
  std::string speed;                 // "max safe speed 0.37 m/s"
};
// `names` as HealthModel::InUse() (the cameras', then the laser's); `snapshot_age_s` the wall
// time since the newest cycle left the graph while it should be running, else 0.
StatusSummary ComputeStatus(const HealthModel& health, const std::vector<std::string>& names,
                            double snapshot_age_s, double rate_hz);

}  // namespace tofguard::monitor
