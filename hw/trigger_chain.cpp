#include "hw/trigger_chain.h"

#include <algorithm>
#include <cmath>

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
  return std::max({camera[0].ready_ns, camera[1].ready_ns, laser_stamp_ns});
}

TriggerChain::TriggerChain(const TriggerOptions& options, double rate_hz,
                           const std::array<double, 2>& integration_s)
    : options_(options), period_s_(1.0 / rate_hz), integration_s_(integration_s) {}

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
  c.camera[0] = Expose(c.start_ns, integration_s_[0]);
  const int64_t trigger_b =
      options_.mode == TriggerMode::kChained ? c.camera[0].ready_ns : c.start_ns;
  c.camera[1] = Expose(trigger_b, integration_s_[1]);
  c.laser_stamp_ns = c.start_ns + ToNs(options_.laser_offset_s);
  return c;
}

CycleTiming TriggerChain::Timing(uint64_t cycle) const {
  CycleTiming c = RawTiming(cycle);
  // Camera i is disturbed by the other camera's exposures of this and the neighbouring cycles.
  const CycleTiming next = RawTiming(cycle + 1);
  const CycleTiming prev = cycle > 0 ? RawTiming(cycle - 1) : c;
  const int64_t readout_ns = ToNs(options_.phase_readout_s);
  for (int i = 0; i < 2; ++i) {
    const int other = 1 - i;
    bool overlap =
        Overlaps(c.camera[i], c.camera[other]) || Overlaps(c.camera[i], next.camera[other]);
    if (cycle > 0) overlap = overlap || Overlaps(c.camera[i], prev.camera[other]);
    c.camera[i].overlap = overlap;
    // Per phase image, the time the other camera's phase images (its LED on) overlap it.
    const int64_t own_ns = ToNs(integration_s_[i]);
    const int64_t other_ns = ToNs(integration_s_[other]);
    for (int k = 0; k < 4; ++k) {
      const int64_t start = PhaseStart(c.camera[i], k, own_ns, readout_ns);
      const int64_t end = start + own_ns;
      int64_t lit_ns = 0;
      const CycleTiming* const neighbours[] = {&prev, &c, &next};
      for (const CycleTiming* n : neighbours) {
        if (n == &prev && cycle == 0) continue;
        for (int m = 0; m < 4; ++m) {
          const int64_t other_start = PhaseStart(n->camera[other], m, other_ns, readout_ns);
          lit_ns += std::max<int64_t>(
              0, std::min(end, other_start + other_ns) - std::max(start, other_start));
        }
      }
      c.camera[i].overlap_fraction[k] =
          own_ns > 0 ? std::min(1.0, static_cast<double>(lit_ns) / own_ns) : 0.0;
    }
  }
  return c;
}

double TriggerChain::MaxInterferenceFreeRate() const {
  if (options_.mode == TriggerMode::kFreeRunning) return 0.0;
  // The next cycle's A exposure must start after this cycle's B exposure ended.
  const ExposureTiming a = Expose(0, integration_s_[0]);
  const ExposureTiming b = Expose(a.ready_ns, integration_s_[1]);
  const double min_period_s = b.exposure_end_ns * 1e-9 - options_.trigger_delay_s;
  return 1.0 / min_period_s;
}

}  // namespace tofguard::hw
