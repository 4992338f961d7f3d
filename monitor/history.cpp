#include "monitor/history.h"

#include <cmath>
#include <utility>

namespace tofguard::monitor {

namespace {}  // namespace

HistorySeries::HistorySeries(size_t capacity, size_t steps)
    : cycle_rate_hz(capacity),
      latency_ms(capacity),
      max_speed_mps(capacity),
      step_us(steps, RollingSeries(capacity)) {}

size_t MonitorHistory::CapacityFor(double rate_hz) {
  return static_cast<size_t>(std::ceil(kHistorySeconds * rate_hz)) + 1;
}

void MonitorHistory::Record(const robot::CycleSnapshot& s, double rate_hz) {
  if (!s.valid || s.seq == last_seq_) return;
  last_seq_ = s.seq;
  // The sensor clock: evenly spaced at the robot's rate, whatever the GUI's frame rate.
  const double t_s = s.timing.start_ns * 1e-9;
  // A new run (another scene, a seek, a robot restarted): its clock starts again, and the
  // plots with it.
  if (series_ && ((series_->latency_ms.size() > 0 &&
                   t_s < series_->latency_ms.time(series_->latency_ms.size() - 1)) ||
                  s.step_ns.size() != series_->step_us.size())) {
    series_.reset();
  }
  if (!series_) series_.emplace(CapacityFor(rate_hz), s.step_ns.size());
  series_->cycle_rate_hz.Add(t_s, static_cast<float>(s.cycle_rate_hz));
  series_->latency_ms.Add(t_s, static_cast<float>(s.latency_s * 1e3));
  series_->max_speed_mps.Add(t_s, static_cast<float>(s.scan.max_speed_mps));
  for (size_t k = 0; k < std::min(s.step_ns.size(), series_->step_us.size()); ++k) {
    series_->step_us[k].Add(t_s, static_cast<float>(s.step_ns[k] * 1e-3));
  }
}

}  // namespace tofguard::monitor
