#include "app/soak.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "app/stop_signal.h"
#include "core/periodic.h"
#include "core/stats.h"
#include "core/yaml_reader.h"
#include "nodes/speed_governor.h"
#include "robot/recording_reader.h"
#include "robot/recording_writer.h"
#include "robot/simulated_robot.h"

namespace tofguard::app {

namespace {

constexpr int kLaserSource = kMaxCameras;
constexpr int64_t kSecondNs = 1'000'000'000;
constexpr double kTimeToSafeBoundMs = 200.0;
constexpr double kSpeedTolerance = 1e-6;  // relative

bool IsCameraKind(FaultKind kind) {
  return kind != FaultKind::kLaserDead && kind != FaultKind::kLaserFrozen &&
         kind != FaultKind::kOverload;
}

bool IsLaserKind(FaultKind kind) {
  return kind == FaultKind::kLaserDead || kind == FaultKind::kLaserFrozen;
}

// Into *to's buffers (no allocation once sized): the frozen driver's "last frame again".
void CopyFrame(const TofFrame& from, TofFrame* to) {
  const cv::Mat_<float> distance = to->distance_m;
  const cv::Mat_<float> amplitude = to->amplitude;
  const cv::Mat_<float> intensity = to->intensity;
  *to = from;
  to->distance_m = distance;
  to->amplitude = amplitude;
  to->intensity = intensity;
  from.distance_m.copyTo(to->distance_m);
  from.amplitude.copyTo(to->amplitude);
  from.intensity.copyTo(to->intensity);
}

void ShiftStamps(int64_t ns, TofFrame* frame) {
  frame->trigger_ns += ns;
  frame->exposure_start_ns += ns;
  frame->exposure_end_ns += ns;
  frame->ready_ns += ns;
}

// A CPU hog: the calling thread busy until `ns` of wall clock have passed.
void Spin(int64_t ns) {
  const int64_t until = SteadyNowNs() + ns;
  while (SteadyNowNs() < until) {
  }
}

uint64_t Draw(std::mt19937_64& rng, int lo, int hi) {
  return static_cast<uint64_t>(lo) + rng() % static_cast<uint64_t>(hi - lo + 1);
}

}  // namespace

const char* FaultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kCameraDead:
      return "camera_dead";
    case FaultKind::kCameraFrozen:
      return "camera_frozen";
    case FaultKind::kCameraStale:
      return "camera_stale";
    case FaultKind::kCameraFuture:
      return "camera_future";
    case FaultKind::kCameraNanFlood:
      return "camera_nan_flood";
    case FaultKind::kCameraHang:
      return "camera_hang";
    case FaultKind::kCameraStarved:
      return "camera_starved";
    case FaultKind::kLaserDead:
      return "laser_dead";
    case FaultKind::kLaserFrozen:
      return "laser_frozen";
    case FaultKind::kClockJump:
      return "clock_jump";
    case FaultKind::kOverload:
      return "overload";
  }
  return "?";
}

bool ScheduledFault::Affects(int source) const {
  if (kind == FaultKind::kOverload) return source < kLaserSource;
  if (IsLaserKind(kind)) return source == kLaserSource;
  return source == camera;
}

std::vector<ScheduledFault> MakeFaultSchedule(uint64_t seed, const ScheduleOptions& options) {
  std::vector<FaultKind> kinds = options.kinds;
  if (kinds.empty()) {
    for (int k = 0; k < kFaultKindCount; ++k) kinds.push_back(static_cast<FaultKind>(k));
  }
  std::mt19937_64 rng(seed);
  std::vector<ScheduledFault> schedule;
  uint64_t cursor = options.warmup_cycles;
  for (size_t i = 0;; ++i) {
    ScheduledFault f;
    f.kind = kinds[i % kinds.size()];
    // Drawn for every fault, in this order, so that the schedule is the same list for a seed
    // whichever kinds it holds.
    const int camera = static_cast<int>(rng() % static_cast<uint64_t>(options.cameras));
    f.camera = IsCameraKind(f.kind) ? camera : -1;
    f.duration_cycles = static_cast<int>(Draw(rng, options.min_duration, options.max_duration));
    const uint64_t gap = Draw(rng, options.min_gap, options.max_gap);
    f.start_cycle = cursor;
    if (f.end_cycle() + options.min_gap > options.cycles) break;
    schedule.push_back(f);
    cursor = f.end_cycle() + gap;
  }
  return schedule;
}

// A simulated camera behind the injector.
class FaultInjector::Camera final : public hw::TofCamera {
 public:
  Camera(FaultInjector* owner, int index, hw::TofCamera* device)
      : owner_(owner), index_(index), device_(device) {}
  const CameraConfig& config() const override { return device_->config(); }
  void SetIntegrationTime(double seconds) override { device_->SetIntegrationTime(seconds); }
  void SetFrameRate(double hz) override { device_->SetFrameRate(hz); }
  void SetTriggerMode(hw::TriggerMode mode) override { device_->SetTriggerMode(mode); }

  bool Acquire(uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) override {
    const int f = owner_->ActiveFault(index_, cycle);
    if (idle_ && (f < 0 || owner_->schedule_[f].kind != FaultKind::kCameraStarved)) {
      SetIdle(false);  // this is the driver's thread: back to the normal policy
    }
    if (f < 0) {
      const bool ok = device_->Acquire(cycle, timing, frame);
      if (ok) CopyFrame(*frame, &last_good_);
      has_last_good_ = has_last_good_ || ok;
      return ok;
    }
    const int64_t begin_ns = SteadyNowNs();
    const bool ok = Faulty(owner_->schedule_[f].kind, cycle, timing, frame);
    owner_->Note(f, begin_ns, SteadyNowNs());
    return ok;
  }

 private:
  bool Faulty(FaultKind kind, uint64_t cycle, const hw::ExposureTiming& timing, TofFrame* frame) {
    const auto period_ns = static_cast<int64_t>(std::llround(owner_->period_s_ * 1e9));
    switch (kind) {
      case FaultKind::kCameraDead:
        return false;
      case FaultKind::kCameraFrozen:
        if (!has_last_good_) return false;
        CopyFrame(last_good_, frame);
        return true;
      case FaultKind::kCameraHang:
        // A driver thread starved or stopped: back long after the engine's deadline; the
        // deadline wrapper discards what it then delivers.
        std::this_thread::sleep_for(std::chrono::nanoseconds(3 * period_ns));
        return device_->Acquire(cycle, timing, frame);
      case FaultKind::kCameraStarved:
        // The first call of the fault loads every core for the fault's length and gives the
        // driver's thread (this one) the idle policy: it gets no CPU until the load ends, so the
        // engine's later calls wait untaken past their deadline (issue 18's defect 1).
        if (starved_fault_ != owner_->ActiveFault(index_, cycle)) {
          starved_fault_ = owner_->ActiveFault(index_, cycle);
          const ScheduledFault& sf = owner_->schedule_[starved_fault_];
          const int64_t left = static_cast<int64_t>(sf.end_cycle() - cycle) * period_ns;
          owner_->LoadEveryCore(SteadyNowNs() + left);
          SetIdle(true);
        }
        return device_->Acquire(cycle, timing, frame);
      case FaultKind::kOverload: {
        Spin(period_ns * 6 / 5);
        const bool ok = device_->Acquire(cycle, timing, frame);
        if (ok) CopyFrame(*frame, &last_good_);  // a good frame, only late
        return ok;
      }
      default:
        break;
    }
    if (!device_->Acquire(cycle, timing, frame)) return false;
    switch (kind) {
      case FaultKind::kCameraStale:
        ShiftStamps(-kSecondNs, frame);
        break;
      case FaultKind::kCameraFuture:
        ShiftStamps(kSecondNs, frame);
        break;
      case FaultKind::kClockJump:
        ShiftStamps(-60 * kSecondNs, frame);
        break;
      case FaultKind::kCameraNanFlood:
        frame->distance_m.setTo(kNaN);
        break;
      default:
        break;
    }
    return true;
  }

  void SetIdle(bool idle) {
    sched_param param{};
    idle_ = idle && ::sched_setscheduler(0, SCHED_IDLE, &param) == 0;
    if (!idle) ::sched_setscheduler(0, SCHED_OTHER, &param);
  }

  FaultInjector* owner_;
  int index_;
  hw::TofCamera* device_;
  TofFrame last_good_;
  bool has_last_good_ = false;
  bool idle_ = false;       // this (the driver's) thread runs with SCHED_IDLE
  int starved_fault_ = -1;  // the starvation fault begun last
};

// The simulated laser behind the injector.
class FaultInjector::Laser final : public hw::LaserScanner {
 public:
  Laser(FaultInjector* owner, hw::LaserScanner* device) : owner_(owner), device_(device) {}
  const LaserConfig& config() const override { return device_->config(); }

  bool Acquire(uint64_t cycle, int64_t stamp_ns, LaserScan* scan) override {
    const int f = owner_->ActiveFault(kLaserSource, cycle);
    if (f < 0) {
      const bool ok = device_->Acquire(cycle, stamp_ns, scan);
      if (ok) {
        last_ = *scan;  // the vector's capacity is kept after the first
        has_last_ = true;
      }
      return ok;
    }
    const int64_t begin_ns = SteadyNowNs();
    bool ok = false;
    if (owner_->schedule_[f].kind == FaultKind::kLaserFrozen && has_last_) {
      *scan = last_;  // same ranges, same cycle and stamp
      ok = true;
    }
    owner_->Note(f, begin_ns, SteadyNowNs());
    return ok;
  }

 private:
  FaultInjector* owner_;
  hw::LaserScanner* device_;
  LaserScan last_;
  bool has_last_ = false;
};

FaultInjector::FaultInjector(std::vector<ScheduledFault> schedule, double period_s,
                             const std::vector<hw::TofCamera*>& cameras, hw::LaserScanner* laser)
    : schedule_(std::move(schedule)), period_s_(period_s), records_(schedule_.size()) {
  for (size_t i = 1; i < schedule_.size(); ++i) {
    if (schedule_[i].start_cycle < schedule_[i - 1].end_cycle()) {
      throw std::invalid_argument("fault schedule: faults overlap or are out of order");
    }
  }
  for (size_t i = 0; i < cameras.size(); ++i) {
    cameras_.push_back(std::make_unique<Camera>(this, static_cast<int>(i), cameras[i]));
  }
  laser_ = std::make_unique<Laser>(this, laser);
}

FaultInjector::~FaultInjector() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::thread& hog : hogs_) hog.join();
}

void FaultInjector::LoadEveryCore(int64_t until_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::thread& hog : hogs_) hog.join();  // the last load ended long ago
  hogs_.clear();
  // Four per core: a SCHED_IDLE thread still gets its weight's share (3 of 1024 per busy
  // thread), so that behind one hog a core gives it about half a millisecond in a deadline.
  const unsigned hogs = 4 * std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 0; i < hogs; ++i) {
    hogs_.emplace_back([until_ns] { Spin(until_ns - SteadyNowNs()); });
  }
}

engine::Sensors FaultInjector::sensors() const {
  engine::Sensors s;
  for (const auto& camera : cameras_) s.cameras.push_back(camera.get());
  s.laser = laser_.get();
  return s;
}

std::vector<FaultRecord> FaultInjector::records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return records_;
}

int FaultInjector::ActiveFault(int source, uint64_t cycle) const {
  // The last fault starting at or before `cycle` (the schedule is sorted and disjoint).
  const auto it =
      std::upper_bound(schedule_.begin(), schedule_.end(), cycle,
                       [](uint64_t c, const ScheduledFault& f) { return c < f.start_cycle; });
  if (it == schedule_.begin()) return -1;
  const ScheduledFault& f = *(it - 1);
  if (cycle >= f.end_cycle() || !f.Affects(source)) return -1;
  return static_cast<int>(it - 1 - schedule_.begin());
}

void FaultInjector::Note(int fault, int64_t begin_ns, int64_t end_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  FaultRecord& r = records_[fault];
  if (r.faulty_calls == 0 || begin_ns < r.begin_wall_ns) r.begin_wall_ns = begin_ns;
  r.end_wall_ns = std::max(r.end_wall_ns, end_ns);
  ++r.faulty_calls;
}

namespace {

// Records every delivered cycle; preallocated for the run, so nothing grows on the graph's path.
class SoakSink : public engine::ScanSink {
 public:
  SoakSink(const engine::RobotConfig& config, uint64_t cycles, uint64_t warmup_cycles)
      : period_s_(1.0 / config.rate_hz), warmup_cycles_(warmup_cycles) {
    cycles_.reserve(cycles);
  }
  void Consume(const engine::CycleSlot& s) override {
    if (cycles_.size() == cycles_.capacity()) return;
    SoakCycle c;
    c.cycle = s.cycle;
    c.cameras = s.camera_count();
    c.frame_ok = s.frame_ok;
    c.frame_fault = s.frame_fault;
    c.laser_ok = s.laser_ok;
    c.laser_fault = s.laser_fault;
    c.degraded_any = s.scan.degraded_any;
    c.range_nan = std::any_of(s.scan.range_m.begin(), s.scan.range_m.end(),
                              [](float r) { return std::isnan(r); });
    c.max_speed_mps = s.scan.max_speed_mps;
    c.full_speed_mps =
        nodes::MaxSafeSpeed(s.scan.reaction_time_s, s.options.speed.detection_distance_m,
                            s.options.speed.deceleration_mps2);
    c.latency_speed_mps =
        nodes::MaxSafeSpeed(period_s_ + s.latency_s, s.options.speed.detection_distance_m,
                            s.options.speed.deceleration_mps2);
    c.latency_s = s.latency_s;
    c.post_wall_ns = s.post_wall_ns;
    c.out_wall_ns = s.out_wall_ns;
    cycles_.push_back(c);
    if (s.cycle + 1 >= warmup_cycles_) warm_.store(true, std::memory_order_relaxed);
  }
  const std::vector<SoakCycle>& cycles() const { return cycles_; }
  const std::atomic<bool>& warm() const { return warm_; }

 private:
  double period_s_;
  uint64_t warmup_cycles_;
  std::vector<SoakCycle> cycles_;
  std::atomic<bool> warm_{false};
};

// "VmHWM:" or "VmRSS:" of /proc/self/status in MiB, 0 where unreadable.
double ProcStatusMib(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) != 0) continue;
    std::istringstream fields(line.substr(key.size()));
    double kib = 0.0;
    fields >> kib;
    return kib / 1024.0;
  }
  return 0.0;
}

// Samples the resident set every 50 ms on a thread of its own (off the graph's path): the
// largest before the warm-up ended and over the whole run.
class MemorySampler {
 public:
  explicit MemorySampler(const std::atomic<bool>* warm)
      : warm_(warm), ticker_(std::chrono::milliseconds(50), true, [this] { Sample(); }) {}
  void Stop() { ticker_.Stop(); }
  double warmup_mib() const { return warmup_mib_; }  // after Stop()
  double peak_mib() const { return peak_mib_; }

 private:
  void Sample() {
    const double rss = ProcStatusMib("VmRSS:");
    if (!warm_->load(std::memory_order_relaxed)) warmup_mib_ = std::max(warmup_mib_, rss);
    peak_mib_ = std::max(peak_mib_, rss);
  }

  const std::atomic<bool>* warm_;
  double warmup_mib_ = 0.0;
  double peak_mib_ = 0.0;
  Periodic ticker_;  // last: samples only once the members above exist
};

bool AtFullSpeed(const SoakCycle& c) {
  return std::all_of(c.frame_ok.begin(), c.frame_ok.begin() + c.cameras,
                     [](bool ok) { return ok; }) &&
         c.laser_ok && !c.degraded_any &&
         std::abs(c.max_speed_mps - c.full_speed_mps) <= kSpeedTolerance * c.full_speed_mps;
}

std::string Describe(const SoakCycle& c) {
  std::ostringstream out;
  out << "cameras";
  for (int i = 0; i < c.cameras; ++i) {
    out << (i == 0 ? " " : "/") << nodes::InputFaultName(c.frame_fault[i]);
  }
  for (int i = 0; i < c.cameras; ++i) {
    if (!c.frame_ok[i]) out << " (" << i << " out)";
  }
  out << ", laser " << nodes::InputFaultName(c.laser_fault) << (c.laser_ok ? "" : " (out)")
      << ", degraded " << (c.degraded_any ? "yes" : "no") << ", speed " << std::setprecision(4)
      << c.max_speed_mps << " of " << c.full_speed_mps << " m/s";
  return out.str();
}

bool SourceOk(const SoakCycle& c, int source) {
  return source == kLaserSource ? c.laser_ok : c.frame_ok[source];
}

nodes::InputFault SourceFault(const SoakCycle& c, int source) {
  return source == kLaserSource ? c.laser_fault : c.frame_fault[source];
}

}  // namespace

SoakReport EvaluateSoak(const std::vector<ScheduledFault>& schedule,
                        const std::vector<FaultRecord>& records,
                        const std::vector<SoakCycle>& cycles, const engine::RunStats& stats,
                        int recovery_frames, double degraded_speed_factor) {
  SoakReport report;
  report.recovery_frames = recovery_frames;
  report.stats = stats;
  report.delivered = cycles.size();
  const int cameras = cycles.empty() ? 0 : cycles.front().cameras;
  auto fail = [&report](int fault, uint64_t cycle, const std::string& what) {
    report.failures.push_back({fault, cycle, what});
  };
  // Delivered cycles by number (the engine numbers every cycle, dropped ones leave gaps; the
  // run's last cycle is never dropped).
  const uint64_t total = cycles.empty() ? 0 : cycles.back().cycle + 1;
  std::vector<int> at(total, -1);
  for (size_t k = 0; k < cycles.size(); ++k) at[cycles[k].cycle] = static_cast<int>(k);
  auto lost_in = [&](uint64_t from, uint64_t to) {
    uint64_t n = 0;
    for (uint64_t c = from; c < std::min(to, total); ++c) n += at[c] < 0 ? 1 : 0;
    return n;
  };

  // Invariants of every scan: no NaN beam, and never faster than the scan's own latency allows.
  for (const SoakCycle& c : cycles) {
    if (c.range_nan) fail(-1, c.cycle, "a beam is NaN");
    if (c.max_speed_mps > c.latency_speed_mps * (1.0 + kSpeedTolerance)) {
      std::ostringstream what;
      what << "speed " << c.max_speed_mps << " m/s above eq. 4.1 at its own latency ("
           << c.latency_speed_mps << " m/s)";
      fail(-1, c.cycle, what.str());
    }
  }

  const uint64_t first_fault = schedule.empty() ? total : schedule.front().start_cycle;
  report.lost_in_warmup = lost_in(0, first_fault);
  if (report.lost_in_warmup > 0) {
    fail(-1, 0, std::to_string(report.lost_in_warmup) + " cycles lost before the first fault");
  }
  for (uint64_t c = 0; c < std::min<uint64_t>(first_fault, total); ++c) {
    if (at[c] >= 0) report.warmup_full_speed_mps = cycles[at[c]].full_speed_mps;
    if (at[c] >= 0 && !AtFullSpeed(cycles[at[c]])) {
      fail(-1, c, "not at full speed before the first fault: " + Describe(cycles[at[c]]));
      break;
    }
  }

  uint64_t lost_total = report.lost_in_warmup;
  for (size_t i = 0; i < schedule.size(); ++i) {
    const ScheduledFault& f = schedule[i];
    const int index = static_cast<int>(i);
    FaultResult r;
    r.fault = f;
    r.record = i < records.size() ? records[i] : FaultRecord{};
    const uint64_t window_end = i + 1 < schedule.size() ? schedule[i + 1].start_cycle : total;
    r.cycles_lost = lost_in(f.start_cycle, window_end);
    lost_total += r.cycles_lost;
    for (uint64_t c = f.start_cycle; c < window_end; ++c) {
      if (at[c] < 0) continue;
      const double v = cycles[at[c]].full_speed_mps;
      if (r.slowest_full_speed_mps == 0.0 || v < r.slowest_full_speed_mps) {
        r.slowest_full_speed_mps = v;
      }
    }
    // Load faults: every core busy. The sources still deliver, late or (starved) in time or
    // not, and the engine itself runs behind, so cycles may be dropped (counted). What must hold
    // is every scan's own safety (above) and the return to full speed after.
    const bool starved = f.kind == FaultKind::kCameraStarved;
    const bool overload = f.kind == FaultKind::kOverload || starved;
    if (r.cycles_lost > 0 && !overload) {
      fail(index, f.start_cycle,
           std::to_string(r.cycles_lost) + " cycles lost outside an overload");
    }
    std::vector<int> sources;
    for (int s = 0; s <= kLaserSource; ++s) {
      if ((s == kLaserSource || s < cameras) && f.Affects(s)) sources.push_back(s);
    }

    // 1. Time to safe, from the first delivered faulty cycle.
    int first = -1;
    for (uint64_t c = f.start_cycle; c < std::min(f.end_cycle(), total); ++c) {
      if (at[c] >= 0) {
        first = at[c];
        break;
      }
    }
    if (first < 0 || r.record.faulty_calls == 0) {
      fail(index, f.start_cycle,
           first < 0 ? "no faulty cycle delivered" : "the fault was never applied");
      report.faults.push_back(r);
      continue;
    }
    const SoakCycle& s0 = cycles[first];
    r.time_to_safe_ms = (s0.out_wall_ns - r.record.begin_wall_ns) * 1e-6;
    if (r.time_to_safe_ms > kTimeToSafeBoundMs && !starved) {  // starved: the engine too
      std::ostringstream what;
      what << "time to safe " << std::fixed << std::setprecision(1) << r.time_to_safe_ms << " ms > "
           << kTimeToSafeBoundMs << " ms";
      fail(index, s0.cycle, what.str());
    }
    if (overload) {
      // Every source still delivers, only late: safe is the speed for the latency it causes
      // (checked for every scan above); report any input the deadline turned away.
      for (int s = 0; s < s0.cameras; ++s) {
        if (!s0.frame_ok[s]) r.reason = nodes::InputFaultName(s0.frame_fault[s]);
      }
    } else {
      if (sources.empty()) {
        fail(index, f.start_cycle, "the fault's source is not on this robot");
        report.faults.push_back(r);
        continue;
      }
      const int source = sources.front();
      r.reason = nodes::InputFaultName(SourceFault(s0, source));
      const double factor = source == kLaserSource ? 0.0 : degraded_speed_factor;
      const double expected = factor * s0.full_speed_mps;
      if (SourceOk(s0, source) || !s0.degraded_any ||
          std::abs(s0.max_speed_mps - expected) > kSpeedTolerance * s0.full_speed_mps) {
        fail(index, s0.cycle, "first faulty scan not safe: " + Describe(s0));
      }
      for (uint64_t c = s0.cycle + 1; c < std::min(f.end_cycle(), total); ++c) {
        if (at[c] >= 0 && SourceOk(cycles[at[c]], source)) {
          fail(index, c, "faulty source reported ok: " + Describe(cycles[at[c]]));
          break;
        }
      }
    }

    // 2. Time to full speed, from the last cycle that entered the graph before the fault ended
    // (its last faulty Acquire returned: a hung driver returns cycles after its last cycle).
    r.ended_cycle = f.end_cycle() - 1;
    for (const SoakCycle& c : cycles) {
      if (c.post_wall_ns <= r.record.end_wall_ns) r.ended_cycle = std::max(r.ended_cycle, c.cycle);
    }
    int full = -1;
    for (uint64_t c = r.ended_cycle + 1; c < window_end; ++c) {
      if (at[c] >= 0 && AtFullSpeed(cycles[at[c]])) {
        full = at[c];
        break;
      }
    }
    if (full < 0) {
      fail(index, r.ended_cycle, "not back at full speed before the next fault");
      report.faults.push_back(r);
      continue;
    }
    r.full_speed_cycles = static_cast<int>(cycles[full].cycle - r.ended_cycle);
    r.full_speed_ms = (cycles[full].out_wall_ns - r.record.end_wall_ns) * 1e-6;
    if (r.full_speed_cycles > recovery_frames + 2) {
      fail(index, cycles[full].cycle,
           "full speed " + std::to_string(r.full_speed_cycles) +
               " cycles after the fault ended (bound: recovery_frames + 2 = " +
               std::to_string(recovery_frames + 2) + ")");
    }
    // Quiet until the next fault: full speed throughout (no false refusal).
    for (uint64_t c = cycles[full].cycle + 1; c < window_end; ++c) {
      if (at[c] >= 0 && !AtFullSpeed(cycles[at[c]])) {
        fail(index, c, "not at full speed in a quiet cycle: " + Describe(cycles[at[c]]));
        break;
      }
    }
    report.faults.push_back(r);
  }

  // 3. Every lost cycle is one the engine counted as dropped.
  if (lost_total != stats.dropped) {
    fail(-1, 0,
         std::to_string(lost_total) + " cycles missing from the scans, " +
             std::to_string(stats.dropped) + " counted dropped");
  }

  for (const FaultResult& r : report.faults) {
    KindSummary& k = report.kinds[static_cast<int>(r.fault.kind)];
    ++k.faults;
    k.time_to_safe_max_ms = std::max(k.time_to_safe_max_ms, r.time_to_safe_ms);
    k.full_speed_max_ms = std::max(k.full_speed_max_ms, r.full_speed_ms);
    k.full_speed_max_cycles = std::max(k.full_speed_max_cycles, r.full_speed_cycles);
    k.cycles_lost += r.cycles_lost;
    if (k.slowest_full_speed_mps == 0.0 || r.slowest_full_speed_mps < k.slowest_full_speed_mps) {
      k.slowest_full_speed_mps = r.slowest_full_speed_mps;
    }
    if (!r.reason.empty() &&
        std::find(k.reasons.begin(), k.reasons.end(), r.reason) == k.reasons.end()) {
      k.reasons.push_back(r.reason);
    }
  }
  return report;
}

SoakReport RunSoak(const SoakOptions& options) {
  if (!(options.seconds > 0.0 && options.seconds <= 86400.0)) {
    throw ConfigError("soak: --seconds must be in (0, 86400]");
  }
  const engine::RobotConfig config =
      robot::LoadCommandConfig(options.config_path, options.preset, options.overrides);
  const std::shared_ptr<const hw::Scene> scene = robot::LoadScene("");
  robot::SimulatedRobot robot = robot::MakeSimulatedRobot(config, scene);
  std::string floor_note;
  const std::optional<engine::FloorModels> floor_models =
      robot::PrepareFloorModels(config, *scene, &floor_note);

  const int recovery = config.engine.input.recovery_frames;
  ScheduleOptions so;
  so.cycles = static_cast<uint64_t>(std::llround(options.seconds * config.rate_hz));
  so.warmup_cycles = options.warmup_cycles;
  so.min_gap = recovery + 5;
  so.max_gap = so.min_gap + 10;
  so.kinds = options.kinds;
  so.cameras = static_cast<int>(config.cameras.size());
  const std::vector<ScheduledFault> schedule = MakeFaultSchedule(options.seed, so);

  FaultInjector injector(schedule, 1.0 / config.rate_hz, robot.camera_pointers(),
                         robot.laser.get());
  SoakSink sink(config, so.cycles, so.warmup_cycles);
  std::vector<FaultRecord> records;
  engine::RunStats stats;
  // The recorder is made before the warm-up memory sample: its backlog is preallocated.
  std::unique_ptr<robot::RecordingWriter> recorder;
  if (!options.record_dir.empty()) {
    robot::RecordingOptions ro;
    ro.when_full = robot::WhenBacklogFull::kDrop;  // as a real-time run records
    recorder = std::make_unique<robot::RecordingWriter>(
        options.record_dir, config, floor_models ? &*floor_models : nullptr, ro);
  }
  robot::RecordingStats recording;
  MemorySampler memory(&sink.warm());
  {
    // The injector outlives the engine: destroying the engine waits for its deadline threads,
    // which may still be inside a hung call of the injector's.
    engine::Engine engine(config, injector.sensors(), engine::RunSettings{options.threads, true},
                          floor_models ? &*floor_models : nullptr);
    engine.AddSink(&sink);
    if (recorder) engine.AddSink(recorder.get());
    StopOnSignal stop(&engine);
    engine.Run(so.cycles);
    stats = engine.Stats();
  }
  if (recorder) recording = recorder->Close();
  memory.Stop();
  records = injector.records();

  SoakReport report = EvaluateSoak(schedule, records, sink.cycles(), stats, recovery,
                                   config.engine.degraded_speed_factor);
  report.seed = options.seed;
  report.seconds = options.seconds;
  report.rss_warmup_mib = memory.warmup_mib();
  report.rss_peak_mib = memory.peak_mib();
  report.hwm_mib = ProcStatusMib("VmHWM:");
  report.rss_bound_mib = report.rss_warmup_mib + options.memory_margin_mib;
  if (report.rss_peak_mib > report.rss_bound_mib) {
    std::ostringstream what;
    what << std::fixed << std::setprecision(1) << "peak RSS " << report.rss_peak_mib
         << " MiB above the bound " << report.rss_bound_mib << " MiB (warm-up + "
         << options.memory_margin_mib << ")";
    report.failures.push_back({-1, 0, what.str()});
  }
  if (recorder) {
    report.recorded = true;
    report.recorded_written = recording.cycles_written;
    report.recorded_dropped = recording.dropped;
    report.recorded_lost_after_error = recording.lost_after_error;
    report.recording_error = recording.error;
    const uint64_t accounted =
        recording.cycles_written + recording.dropped + recording.lost_after_error;
    if (accounted != report.delivered) {
      report.failures.push_back({-1, 0,
                                 "recording: " + std::to_string(accounted) +
                                     " cycles written or counted of " +
                                     std::to_string(report.delivered) + " delivered"});
    }
    try {
      report.replayable_cycles = robot::OpenReplay(options.record_dir)->cycles();
    } catch (const ConfigError& e) {
      report.failures.push_back({-1, 0, std::string("recording does not replay: ") + e.what()});
    }
    if (report.replayable_cycles != recording.cycles_written) {
      report.failures.push_back({-1, 0,
                                 "recording: " + std::to_string(report.replayable_cycles) +
                                     " whole cycles replay of " +
                                     std::to_string(recording.cycles_written) + " written"});
    }
  }
  if (report.delivered + stats.dropped < so.cycles) {  // stopped by a signal
    report.failures.push_back({-1, report.delivered,
                               "run ended after " + std::to_string(report.delivered) + " + " +
                                   std::to_string(stats.dropped) + " dropped of " +
                                   std::to_string(so.cycles) + " cycles"});
  }
  return report;
}

void PrintSoakReport(const SoakReport& r, std::ostream& out) {
  const engine::RunStats& st = r.stats;
  out << std::fixed << std::setprecision(1);
  out << "tofguard soak: seed " << r.seed << ", " << r.seconds << " s, " << r.faults.size()
      << " faults, real-time\n";
  out << "  cycles " << st.cycles << "  dropped " << st.dropped << "  acquire failures "
      << st.acquire_failures << " (" << st.acquire_timeouts
      << " past the deadline)  degraded scans " << st.degraded_scans << "  stop scans "
      << st.stop_scans << "  rate " << st.rate_hz << " Hz\n";
  out << "  kind                faults  to safe max  to full speed max   lost  eq. 4.1 min  "
         "reason\n";
  out << "                                     (ms)     (ms)  (cycles)             (m/s)\n";
  for (int k = 0; k < kFaultKindCount; ++k) {
    const KindSummary& s = r.kinds[k];
    if (s.faults == 0) continue;
    std::string reasons;
    for (const std::string& reason : s.reasons) reasons += (reasons.empty() ? "" : ",") + reason;
    out << "  " << std::left << std::setw(18) << FaultKindName(static_cast<FaultKind>(k))
        << std::right << std::setw(8) << s.faults << std::setw(13) << s.time_to_safe_max_ms
        << std::setw(9) << s.full_speed_max_ms << std::setw(10) << s.full_speed_max_cycles
        << std::setw(7) << s.cycles_lost << std::setprecision(3) << std::setw(13)
        << s.slowest_full_speed_mps << std::setprecision(1) << "  "
        << (reasons.empty() ? "-" : reasons) << "\n";
  }
  out << "  eq. 4.1 speed before the first fault " << std::setprecision(3)
      << r.warmup_full_speed_mps << std::setprecision(1)
      << " m/s; to full speed: all sources in, no beam degraded, at the scan's eq. 4.1 speed\n";
  out << "  memory: RSS " << r.rss_warmup_mib << " MiB after warm-up, peak " << r.rss_peak_mib
      << " MiB (bound " << r.rss_bound_mib << "), VmHWM " << r.hwm_mib << " MiB\n";
  if (r.recorded) {
    out << "  recording: cycles written " << r.recorded_written << "  dropped (backlog full) "
        << r.recorded_dropped << "  lost after error " << r.recorded_lost_after_error
        << "  whole cycles replayed back " << r.replayable_cycles << "\n";
  }
  if (r.passed()) {
    out << "  every check passed (bounds: to safe " << kTimeToSafeBoundMs
        << " ms, to full speed recovery_frames + 2 = " << r.recovery_frames + 2
        << " cycles, no cycle lost outside an overload)\n";
    return;
  }
  out << "  FAILED checks: " << r.failures.size() << "\n";
  for (const SoakFailure& f : r.failures) {
    out << "    ";
    if (f.fault >= 0) {
      out << "fault " << f.fault << " (" << FaultKindName(r.faults[f.fault].fault.kind) << ") ";
    }
    out << "cycle " << f.cycle << ": " << f.what << "\n";
  }
}

nlohmann::json SoakJson(const SoakReport& r) {
  nlohmann::json kinds = nlohmann::json::object();
  for (int k = 0; k < kFaultKindCount; ++k) {
    const KindSummary& s = r.kinds[k];
    kinds[FaultKindName(static_cast<FaultKind>(k))] = {
        {"faults", s.faults},
        {"time_to_safe_max_ms", s.time_to_safe_max_ms},
        {"full_speed_max_ms", s.full_speed_max_ms},
        {"full_speed_max_cycles", s.full_speed_max_cycles},
        {"cycles_lost", s.cycles_lost},
        {"slowest_full_speed_mps", s.slowest_full_speed_mps},
        {"reasons", s.reasons}};
  }
  nlohmann::json faults = nlohmann::json::array();
  for (const FaultResult& f : r.faults) {
    faults.push_back({{"kind", FaultKindName(f.fault.kind)},
                      {"camera", f.fault.camera},
                      {"start_cycle", f.fault.start_cycle},
                      {"duration_cycles", f.fault.duration_cycles},
                      {"faulty_calls", f.record.faulty_calls},
                      {"reason", f.reason},
                      {"time_to_safe_ms", f.time_to_safe_ms},
                      {"ended_cycle", f.ended_cycle},
                      {"full_speed_ms", f.full_speed_ms},
                      {"full_speed_cycles", f.full_speed_cycles},
                      {"cycles_lost", f.cycles_lost},
                      {"slowest_full_speed_mps", f.slowest_full_speed_mps}});
  }
  nlohmann::json failures = nlohmann::json::array();
  for (const SoakFailure& f : r.failures) {
    failures.push_back({{"fault", f.fault},
                        {"kind", f.fault >= 0 ? FaultKindName(r.faults[f.fault].fault.kind) : ""},
                        {"cycle", f.cycle},
                        {"what", f.what}});
  }
  return {{"seed", r.seed},
          {"seconds", r.seconds},
          {"passed", r.passed()},
          {"cycles", r.stats.cycles},
          {"dropped", r.stats.dropped},
          {"acquire_timeouts", r.stats.acquire_timeouts},
          {"degraded_scans", r.stats.degraded_scans},
          {"stop_scans", r.stats.stop_scans},
          {"recovery_frames", r.recovery_frames},
          {"warmup_full_speed_mps", r.warmup_full_speed_mps},
          {"kinds", kinds},
          {"memory_mib",
           {{"rss_warmup", r.rss_warmup_mib},
            {"rss_peak", r.rss_peak_mib},
            {"rss_bound", r.rss_bound_mib},
            {"vm_hwm", r.hwm_mib}}},
          {"recording",
           {{"recorded", r.recorded},
            {"cycles_written", r.recorded_written},
            {"dropped", r.recorded_dropped},
            {"lost_after_error", r.recorded_lost_after_error},
            {"replayable_cycles", r.replayable_cycles},
            {"error", r.recording_error}}},
          {"faults", faults},
          {"failures", failures}};
}

int SoakCommand(const SoakOptions& options) {
  std::ofstream json_out;
  if (!options.json_path.empty()) {
    json_out.open(options.json_path);
    if (!json_out) throw ConfigError(options.json_path + ": cannot open for writing");
  }
  const SoakReport report = RunSoak(options);
  PrintSoakReport(report, std::cout);
  if (json_out.is_open()) {
    json_out << SoakJson(report).dump(2) << "\n";
    if (!json_out) throw ConfigError(options.json_path + ": write failed");
  }
  return report.passed() ? 0 : 1;
}

}  // namespace tofguard::app
