// The chaos soak (`tofguard soak`, issue 18): the real-time engine on the simulated robot while
// a seeded fault injector, sitting between the simulated sensors and the engine's own deadline
// wrappers, breaks one source at a time for a random number of cycles. Recovery is measured, per
// fault: time to safe (the scan of the first faulty cycle degraded and slowed), time to full
// speed after the fault ended (at most recovery_frames + 2 cycles), cycles the engine dropped,
// and the process's memory against its warm-up. Bounded in time: seconds x rate_hz cycles.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/engine.h"
#include "hw/sensors.h"
#include "nodes/input_check.h"

namespace tofguard::app {

enum class FaultKind : uint8_t {
  kCameraDead,      // Acquire returns false
  kCameraFrozen,    // the last good frame again, same stamps
  kCameraStale,     // stamps 1 s in the past
  kCameraFuture,    // stamps 1 s ahead
  kCameraNanFlood,  // every distance NaN
  kCameraHang,      // Acquire sleeps 3 periods: past the engine's deadline (1.5 periods)
  kCameraStarved,   // the camera's driver thread SCHED_IDLE while every core is busy: calls
                    // wait, some untaken past the deadline, until the load ends (a load fault,
                    // judged as the overload: each scan safe, full speed after)
  kLaserDead,       // Acquire returns false
  kLaserFrozen,     // the last scan again, same ranges and stamp
  kClockJump,       // camera stamps 60 s back
  kOverload,        // every camera Acquire busy-spins 1.2 periods: the cycle cannot keep up
};
inline constexpr int kFaultKindCount = 11;
// "camera_dead", ... (snake case, for the table and JSON).
const char* FaultKindName(FaultKind kind);

struct ScheduledFault {
  FaultKind kind = FaultKind::kCameraDead;
  int camera = -1;  // the camera of a camera fault; -1 for the laser's and overload (both)
  uint64_t start_cycle = 0;
  int duration_cycles = 0;
  uint64_t end_cycle() const { return start_cycle + duration_cycles; }  // first clean cycle
  bool Affects(int source) const;  // source: camera index, or kMaxCameras for the laser
  bool operator==(const ScheduledFault&) const = default;
};

struct ScheduleOptions {
  uint64_t cycles = 1200;  // the whole run, warm-up included
  int warmup_cycles = 20;  // no fault before this cycle
  int min_duration = 3;    // cycles
  int max_duration = 20;
  int min_gap = 8;  // quiet cycles after a fault: recovery_frames + 5
  int max_gap = 18;
  int cameras = 2;               // the robot's, drawn from for camera faults
  std::vector<FaultKind> kinds;  // round-robin in this order; empty = every kind
};

// Deterministic for a seed: std::mt19937_64 drawn in a fixed order, faults one after another
// (kinds round-robin, camera, duration and gap random), the last one ending at least min_gap
// cycles before the run does.
std::vector<ScheduledFault> MakeFaultSchedule(uint64_t seed, const ScheduleOptions& options);

// What the injector saw of one fault, on the steady clock (SteadyNowNs).
struct FaultRecord {
  int64_t begin_wall_ns = 0;  // entry of its first faulty Acquire, 0 = never applied
  int64_t end_wall_ns = 0;    // return of its last faulty Acquire
  uint64_t faulty_calls = 0;
};

// The decorators of the simulated sensors and their shared schedule. Thread-safe: each sensor's
// Acquire runs on its own deadline thread, and the records are read when the run is over.
class FaultInjector {
 public:
  FaultInjector(std::vector<ScheduledFault> schedule, double period_s,
                const std::vector<hw::TofCamera*>& cameras, hw::LaserScanner* laser);
  ~FaultInjector();
  FaultInjector(const FaultInjector&) = delete;
  FaultInjector& operator=(const FaultInjector&) = delete;

  engine::Sensors sensors() const;  // the decorated sensors, to hand to the engine
  const std::vector<ScheduledFault>& schedule() const { return schedule_; }
  std::vector<FaultRecord> records() const;

 private:
  class Camera;
  class Laser;
  // The fault scheduled for `source` at `cycle`, or -1.
  int ActiveFault(int source, uint64_t cycle) const;
  // Busy threads, four per core, until `until_ns` (steady clock): the load a starved thread
  // waits behind.
  void LoadEveryCore(int64_t until_ns);
  void Note(int fault, int64_t begin_ns, int64_t end_ns);

  std::vector<ScheduledFault> schedule_;
  double period_s_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  std::unique_ptr<Laser> laser_;
  mutable std::mutex mutex_;  // guards records_ and hogs_
  std::vector<FaultRecord> records_;
  std::vector<std::thread> hogs_;
};

// One delivered cycle as the soak's sink saw it.
struct SoakCycle {
  uint64_t cycle = 0;
  int cameras = engine::kDefaultCameraCount;
  std::array<bool, kMaxCameras> frame_ok{};
  std::array<nodes::InputFault, kMaxCameras> frame_fault{};
  bool laser_ok = false;
  nodes::InputFault laser_fault = nodes::InputFault::kOk;
  bool degraded_any = false;
  bool range_nan = false;  // any beam NaN (never allowed)
  double max_speed_mps = 0.0;
  double full_speed_mps = 0.0;     // eq. 4.1 at this scan's reaction time: the ungoverned speed
  double latency_speed_mps = 0.0;  // eq. 4.1 at one period + this scan's own latency
  double latency_s = 0.0;
  int64_t post_wall_ns = 0;  // entered the graph
  int64_t out_wall_ns = 0;   // scan out
};

struct FaultResult {
  ScheduledFault fault;
  FaultRecord record;
  std::string reason;             // the engine's reason in the first faulty scan, "" = none
  double time_to_safe_ms = -1.0;  // first faulty scan out - first faulty Acquire; -1 = none
  uint64_t ended_cycle = 0;       // last cycle that entered the graph before the fault ended
  double full_speed_ms = -1.0;    // first full-speed scan out - fault end; -1 = never
  int full_speed_cycles = -1;     // its cycle - ended_cycle
  uint64_t cycles_lost = 0;       // cycles dropped from the fault's start to the next fault
  // The lowest eq. 4.1 speed (before the fail-safe's factor) from the fault's start to the next
  // fault: latency the fault caused lowers it for engine.reaction_window_cycles.
  double slowest_full_speed_mps = 0.0;
};

struct SoakFailure {
  int fault = -1;  // index in the schedule, -1 = none (warm-up, memory, totals)
  uint64_t cycle = 0;
  std::string what;
};

struct KindSummary {
  int faults = 0;
  double time_to_safe_max_ms = 0.0;
  double full_speed_max_ms = 0.0;
  int full_speed_max_cycles = 0;
  uint64_t cycles_lost = 0;
  double slowest_full_speed_mps = 0.0;  // 0 = no fault of the kind
  std::vector<std::string> reasons;     // the engine's reasons seen, in order of first sight
};

struct SoakReport {
  uint64_t seed = 0;
  double seconds = 0.0;
  int recovery_frames = 3;
  std::vector<FaultResult> faults;
  std::array<KindSummary, kFaultKindCount> kinds;
  engine::RunStats stats;
  uint64_t delivered = 0;
  uint64_t lost_in_warmup = 0;
  double warmup_full_speed_mps = 0.0;  // eq. 4.1 in the last cycle before the first fault
  double rss_warmup_mib = 0.0;         // the largest RSS sampled in the warm-up
  double rss_peak_mib = 0.0;           // the largest RSS sampled in the whole run
  double hwm_mib = 0.0;                // VmHWM at the end (the process's peak, start-up included)
  double rss_bound_mib = 0.0;
  // With a recording (SoakOptions::record_dir): what the writer counted, and the whole cycles
  // a replay reads back. Every delivered cycle is written or counted (dropped, lost after an
  // error), and the replay reads every one written.
  bool recorded = false;
  uint64_t recorded_written = 0;
  uint64_t recorded_dropped = 0;
  uint64_t recorded_lost_after_error = 0;
  uint64_t replayable_cycles = 0;
  std::string recording_error;
  std::vector<SoakFailure> failures;
  bool passed() const { return failures.empty(); }
};

struct SoakOptions {
  std::string config_path;             // "" = the embedded default robot
  std::string preset;                  // "" = the config's own
  std::vector<std::string> overrides;  // KEY=VALUE
  double seconds = 120.0;
  uint64_t seed = 1;
  int threads = 0;  // engine workers, 0 = all cores
  std::string json_path;
  std::vector<FaultKind> kinds;  // empty = every kind
  int warmup_cycles = 20;
  double memory_margin_mib = 64.0;  // peak RSS allowed above the warm-up's
  std::string record_dir;           // "" = no recording; else recorded there (drop when full)
};

// Judges a soak's delivered cycles (in cycle order) against its schedule and the injector's
// records; pure. `stats` are the engine's; the memory figures are left to the caller.
SoakReport EvaluateSoak(const std::vector<ScheduledFault>& schedule,
                        const std::vector<FaultRecord>& records,
                        const std::vector<SoakCycle>& cycles, const engine::RunStats& stats,
                        int recovery_frames, double degraded_speed_factor);

// Runs the soak (seconds of wall clock) and judges it. Throws ConfigError on bad input.
SoakReport RunSoak(const SoakOptions& options);

void PrintSoakReport(const SoakReport& report, std::ostream& out);
nlohmann::json SoakJson(const SoakReport& report);

// `tofguard soak`: 0 when every check passed, 1 otherwise.
int SoakCommand(const SoakOptions& options);

}  // namespace tofguard::app
