// What the rolling plots show: per finished cycle its cycle rate, end-to-end latency, the speed
// governor's max speed and each step's time, over the last kHistorySeconds at the robot's rate
// (fixed memory: the rings are sized once, on the first cycle). Fed from the snapshots the GUI
// sees (a cycle the GUI skipped, or the sink did not copy, is not recorded: seq has gaps and is
// only compared for equality). Not thread-safe (the GUI thread's).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "engine/engine.h"
#include "monitor/rolling_series.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::monitor {

inline constexpr double kHistorySeconds = 60.0;

struct HistorySeries {
  HistorySeries(size_t capacity, size_t steps);
  RollingSeries cycle_rate_hz;
  RollingSeries latency_ms;
  RollingSeries max_speed_mps;
  std::vector<RollingSeries> step_us;  // per step of CycleSnapshot::step_ns
};

class MonitorHistory {
 public:
  // Samples kept per series for a robot cycling at `rate_hz`: kHistorySeconds of cycles.
  static size_t CapacityFor(double rate_hz);
  // Records `snapshot` unless it is invalid or already recorded (same seq).
  void Record(const robot::CycleSnapshot& snapshot, double rate_hz);
  // Nothing recorded yet: no series.
  const HistorySeries* series() const { return series_ ? &*series_ : nullptr; }

 private:
  std::optional<HistorySeries> series_;
  uint64_t last_seq_ = 0;
};

}  // namespace tofguard::monitor
