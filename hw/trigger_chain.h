// Timing model of the cameras' trigger chain on the simulated sensor clock (SPEC §2).
//
// A cycle starts every 1 / rate. Camera A is triggered at the cycle start; in chained mode
// camera B's trigger is A's ready signal, in free-running mode both are triggered at the cycle
// start. A camera exposes four phase images of the integration time each, separated by a phase
// readout, then reads the frame out and raises ready. The defaults make the chained pair at
// 1500 us integration interference-free up to 12 Hz, the thesis's linear-model limit.
// Pure and thread-safe: the timing of a cycle is a function of its number.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/options.h"
#include "hw/sensors.h"

namespace tofguard::hw {

struct TriggerOptions {
  TriggerMode mode = TriggerMode::kChained;
  double trigger_delay_s = 200e-6;  // trigger edge to the first phase image
  double phase_readout_s = 8e-3;    // gap between phase images
  double readout_s = 23.3e-3;       // last phase image to ready
  double laser_offset_s = 0.0;      // laser scan stamp relative to the cycle start

  // Every field once: key, range, unit, help (core/options.h).
  void Describe(OptionVisitor& v);
  std::string Validate() const;
};

struct CycleTiming {
  int64_t start_ns = 0;
  int cameras = 0;  // entries of `camera` in use, in trigger order
  std::array<ExposureTiming, kMaxCameras> camera{};
  int64_t laser_stamp_ns = 0;
  // When every sensor of the cycle has delivered: the latest ready or laser stamp.
  int64_t complete_ns() const;
};

class TriggerChain {
 public:
  // One camera per entry of `integration_s` (1 to kMaxCameras), in trigger order: chained, each
  // camera is triggered by the previous one's ready signal.
  TriggerChain(const TriggerOptions& options, double rate_hz,
               const std::vector<double>& integration_s);

  CycleTiming Timing(uint64_t cycle) const;
  double period_s() const { return period_s_; }
  // Highest cycle rate at which no two cameras' exposures overlap, for the current settings.
  double MaxInterferenceFreeRate() const;

 private:
  CycleTiming RawTiming(uint64_t cycle) const;
  ExposureTiming Expose(int64_t trigger_ns, double integration_s) const;

  TriggerOptions options_;
  double period_s_;
  std::vector<double> integration_s_;
};

}  // namespace tofguard::hw
