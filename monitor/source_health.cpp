#include "monitor/source_health.h"

#include <algorithm>
#include <cstdio>

namespace tofguard::monitor {

const char* SourceStateName(SourceState state) {
  switch (state) {
    case SourceState::kOk:
      return "ok";
    case SourceState::kRefused:
      return "refused";
    case SourceState::kStale:
      return "stale";
  }
  return "?";
}

namespace {

SourceStatus Status(const robot::SourceHealth& h, double rate_hz, double extra_age_s) {
  SourceStatus s;
  s.ever_delivered = h.delivered > 0;
  s.rate_hz = h.rate_hz;
  s.expected_rate_hz = rate_hz;
  s.drops = h.failed;
  s.age_s = extra_age_s;
  if (s.ever_delivered) {
    s.age_s += std::max<int64_t>(0, h.expected_stamp_ns - h.last_ok_stamp_ns) * 1e-9;
  }
  const std::string why = h.used                              ? ""
                          : h.fault != nodes::InputFault::kOk ? nodes::InputFaultText(h.fault)
                                                              : "processing step failed";
  if (!s.ever_delivered) {
    s.state = SourceState::kStale;
    s.reason = why.empty() ? "never delivered" : "never delivered (" + why + ")";
  } else if (s.age_s > kStalePeriods / rate_hz) {
    s.state = SourceState::kStale;
    s.reason = why.empty() ? "no new cycle" : why;
  } else if (!h.used) {
    s.state = SourceState::kRefused;
    s.reason = why;
  } else {
    s.state = SourceState::kOk;
  }
  return s;
}

}  // namespace

std::vector<SourceStatus> HealthModel::InUse() const {
  std::vector<SourceStatus> in_use(sources.begin(), sources.begin() + cameras);
  in_use.push_back(sources[robot::kLaserSource]);
  return in_use;
}

HealthModel ComputeHealth(const robot::CycleSnapshot& snapshot, double rate_hz,
                          double extra_age_s) {
  HealthModel m;
  m.valid = snapshot.valid;
  if (!snapshot.valid) return m;
  m.cameras = snapshot.camera_count();
  for (int i = 0; i <= robot::kLaserSource; ++i) {
    if (i < robot::kLaserSource && i >= snapshot.camera_count()) continue;
    m.sources[i] = Status(snapshot.sources[i], rate_hz, extra_age_s);
  }
  const VirtualScan& scan = snapshot.scan;
  m.degraded = scan.degraded_any;
  m.degraded_beams = static_cast<int>(std::count(scan.degraded.begin(), scan.degraded.end(), 1));
  m.sources_out = scan.sources_out;
  m.max_speed_mps = scan.max_speed_mps;
  return m;
}

StatusSummary ComputeStatus(const HealthModel& health, const std::vector<std::string>& names,
                            double snapshot_age_s, double rate_hz) {
  StatusSummary out;
  if (!health.valid) {
    out.headline = "NO DATA";
    out.reasons.push_back("waiting for the first cycle");
    return out;
  }
  char text[96];
  std::snprintf(text, sizeof text, "max safe speed %.2f m/s", health.max_speed_mps);
  out.speed = text;
  const std::vector<SourceStatus> in_use = health.InUse();
  for (size_t i = 0; i < in_use.size() && i < names.size(); ++i) {
    if (in_use[i].state == SourceState::kOk) continue;
    out.reasons.push_back(names[i] + " " + SourceStateName(in_use[i].state) + ": " +
                          in_use[i].reason);
  }
  if (snapshot_age_s > kStalePeriods / rate_hz) {
    out.verdict = ScanVerdict::kNoData;
    out.headline = "NO DATA";
    std::snprintf(text, sizeof text, "no new cycle for %.1f s", snapshot_age_s);
    out.reasons.insert(out.reasons.begin(), text);
  } else if (health.max_speed_mps <= 0.0) {
    out.verdict = ScanVerdict::kStop;
    out.headline = "STOP";
  } else if (health.degraded || !out.reasons.empty()) {
    out.verdict = ScanVerdict::kDegraded;
    out.headline = "DEGRADED";
  } else {
    out.verdict = ScanVerdict::kOk;
    out.headline = "OK";
  }
  if (out.verdict != ScanVerdict::kOk && health.degraded_beams > 0) {
    std::snprintf(text, sizeof text, "%d beam(s) blocked", health.degraded_beams);
    out.reasons.push_back(text);
  }
  return out;
}

}  // namespace tofguard::monitor
