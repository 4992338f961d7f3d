#include "hw/trigger_chain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tofguard::hw {

namespace {

int64_t ToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

bool Overlaps(const ExposureTiming& a, const ExposureTiming& b) {
  return a.exposure_start_ns < b.exposure_end_ns && b.exposure_start_ns < a.exposure_end_ns;
}

// Start of phase image k (0..3) of an exposure: the images are integration_ns long with a
// phase readout between them.
int64_t PhaseStart(const ExposureTiming& t, int k, int64_t integration_ns, int64_t readout_ns) {
  return t.exposure_start_ns + k * (integration_ns + readout_ns);
}

}  // namespace

void TriggerOptions::Describe(OptionVisitor& v) {
  static const char* const kModes[] = {"chained", "free_running"};
  v.Enum("mode", mode, kModes, "each camera triggers the next, or all at the cycle start");
  v.Number("trigger_delay_us", trigger_delay_s, 0.0, 1e5, unit::kSecAsUs,
           "trigger edge to the first phase image");
  v.Number("phase_readout_ms", phase_readout_s, 0.0, 100.0, unit::kSecAsMs,
           "gap between phase images");
  v.Number("readout_ms", readout_s, 0.0, 1000.0, unit::kSecAsMs, "last phase image to ready");
  v.Number("laser_offset_ms", laser_offset_s, 0.0, 1000.0, unit::kSecAsMs,
           "laser scan stamp after the cycle start");
}

std::string TriggerOptions::Validate() const { return ValidateOptions(*this, "trigger"); }

int64_t CycleTiming::complete_ns() const {
  int64_t complete = laser_stamp_ns;
  for (int i = 0; i < cameras; ++i) complete = std::max(complete, camera[i].ready_ns);
  return complete;
}

TriggerChain::TriggerChain(const TriggerOptions& options, double rate_hz,
                           const std::vector<double>& integration_s)
    : options_(options), period_s_(1.0 / rate_hz), integration_s_(integration_s) {
  if (integration_s_.empty() || integration_s_.size() > static_cast<size_t>(kMaxCameras)) {
    throw std::invalid_argument("trigger chain: 1 to " + std::to_string(kMaxCameras) +
                                " cameras, got " + std::to_string(integration_s_.size()));
  }
}

ExposureTiming TriggerChain::Expose(int64_t trigger_ns, double integration_s) const {
  ExposureTiming t;
  t.trigger_ns = trigger_ns;
  t.exposure_start_ns = trigger_ns + ToNs(options_.trigger_delay_s);
  t.exposure_end_ns =
      t.exposure_start_ns + ToNs(4.0 * integration_s + 3.0 * options_.phase_readout_s);
  t.ready_ns = t.exposure_end_ns + ToNs(options_.readout_s);
  return t;
}

CycleTiming TriggerChain::RawTiming(uint64_t cycle) const {
  CycleTiming c;
  c.start_ns = ToNs(static_cast<double>(cycle) * period_s_);
  c.cameras = static_cast<int>(integration_s_.size());
  for (int i = 0; i < c.cameras; ++i) {
    const int64_t trigger_ns =
        options_.mode == TriggerMode::kChained && i > 0 ? c.camera[i - 1].ready_ns : c.start_ns;
    c.camera[i] = Expose(trigger_ns, integration_s_[i]);
  }
  c.laser_stamp_ns = c.start_ns + ToNs(options_.laser_offset_s);
  return c;
}

CycleTiming TriggerChain::Timing(uint64_t cycle) const {
  CycleTiming c = RawTiming(cycle);
  // Camera i is disturbed by the other cameras' exposures of this and the neighbouring cycles.
  const CycleTiming next = RawTiming(cycle + 1);
  const CycleTiming prev = cycle > 0 ? RawTiming(cycle - 1) : c;
  const int64_t readout_ns = ToNs(options_.phase_readout_s);
  const CycleTiming* const neighbours[] = {&prev, &c, &next};
  for (int i = 0; i < c.cameras; ++i) {
    bool overlap = false;
    const int64_t own_ns = ToNs(integration_s_[i]);
    std::array<int64_t, 4> lit_ns{};  // per phase image, the time another camera's LED is on
    for (int other = 0; other < c.cameras; ++other) {
      if (other == i) continue;
      overlap = overlap || Overlaps(c.camera[i], c.camera[other]) ||
                Overlaps(c.camera[i], next.camera[other]) ||
                (cycle > 0 && Overlaps(c.camera[i], prev.camera[other]));
      const int64_t other_ns = ToNs(integration_s_[other]);
      for (int k = 0; k < 4; ++k) {
        const int64_t start = PhaseStart(c.camera[i], k, own_ns, readout_ns);
        const int64_t end = start + own_ns;
        for (const CycleTiming* n : neighbours) {
          if (n == &prev && cycle == 0) continue;
          for (int m = 0; m < 4; ++m) {
            const int64_t other_start = PhaseStart(n->camera[other], m, other_ns, readout_ns);
            lit_ns[k] += std::max<int64_t>(
                0, std::min(end, other_start + other_ns) - std::max(start, other_start));
          }
        }
      }
    }
    c.camera[i].overlap = overlap;
    for (int k = 0; k < 4; ++k) {
      c.camera[i].overlap_fraction[k] =
          own_ns > 0 ? std::min(1.0, static_cast<double>(lit_ns[k]) / own_ns) : 0.0;
    }
  }
  return c;
}

double TriggerChain::MaxInterferenceFreeRate() const {
  if (options_.mode == TriggerMode::kFreeRunning) return 0.0;
  // The next cycle's first exposure must start after this cycle's last exposure ended.
  ExposureTiming last = Expose(0, integration_s_[0]);
  for (size_t i = 1; i < integration_s_.size(); ++i) {
    last = Expose(last.ready_ns, integration_s_[i]);
  }
  const double min_period_s = last.exposure_end_ns * 1e-9 - options_.trigger_delay_s;
  return 1.0 / min_period_s;
}

}  // namespace tofguard::hw
