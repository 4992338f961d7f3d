// The dataflow engine: one oneTBB flow graph per Engine, fed by a sensor clock.
//
//   clock ──tick──► acquire A ─► uncertainty A ─► smooth A ─► classify A ─► project A ──┐
//   thread     ├──► ... one chain per camera (1 to 4) ...                                ├ gate
//              └──► acquire laser (+ ground truth) ──────────────────────────────────────┘
//                                           ─► merge ─► sequencer ─► sinks ─► token back
// (Each camera's chain ends in its temporal confirmation; the gate passes a cycle on when the
// last of its chains arrives.)
//
// Bounded by construction: every cycle in flight owns one of max_in_flight preallocated slots
// (the tokens), so no queue grows and steady-state cycles allocate nothing. When a cycle enters
// the graph, and which are dropped under overload, is the cycle clock's (engine/cycle_clock.h).
// In real time each sensor is called on a thread of its own (engine/graph.h). Scans leave in
// cycle order.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/stats.h"
#include "core/types.h"
#include "engine/config.h"
#include "engine/cycle_clock.h"
#include "engine/steps.h"
#include "hw/deadline_sensors.h"
#include "hw/sensors.h"
#include "hw/trigger_chain.h"

namespace tofguard::engine {

// The processing steps timed per cycle (CycleSlot::step_ns), in Engine::StepNames() order: per
// camera acquire, uncertainty, smooth, classify, project, confirm; then the laser's acquire and
// the merge. (The deliver node's time includes the sinks, so a sink cannot see it for its own
// cycle.) The engine's constructor checks that its timed steps are these.
inline int StepTimeCount(int cameras) { return 6 * cameras + 2; }

// Everything one cycle carries through the graph, preallocated once per token.
struct CycleSlot {
  explicit CycleSlot(int cameras = kDefaultCameraCount)
      : floor(cameras),
        frames(cameras),
        results(cameras),
        preprocess(cameras),
        ransac_scratch(cameras),
        hidden_scratch(cameras),
        floor_fit(cameras),
        step_ns(StepTimeCount(cameras), 0) {}

  uint64_t seq = 0;    // order of entry into the graph, contiguous from 0 within a run
  uint64_t cycle = 0;  // sensor cycle number (gaps where cycles were dropped)
  // The last cycle of its Run(count) call: the one numbered (first of the run) + count - 1, and
  // as it is the newest it is never dropped for overload. A Run() ended by RequestStop() may have
  // none: the flag is set when a cycle enters the graph, and the stop can come after the
  // cycle that turns out to be the last has entered.
  bool last_of_run = false;
  hw::CycleTiming timing;
  ProcessingOptions options;  // the options in force when the cycle entered the graph
  // Per camera, in config order; the vectors have one entry per camera (sized once), the flag
  // arrays use their first entries.
  // The floor models in force then (null: none loaded for that camera).
  std::vector<std::shared_ptr<const CalibratedFloor>> floor;
  std::vector<TofFrame> frames;
  std::array<bool, kMaxCameras> frame_ok{};  // frame delivered, passed the checks, source healthy
  // Why a frame was not used (kOk when frame_ok); a step failure leaves kOk with frame_ok false.
  std::array<nodes::InputFault, kMaxCameras> frame_fault{};
  std::vector<CameraResult> results;
  std::vector<PreprocessScratch> preprocess;
  std::vector<nodes::RansacScratch> ransac_scratch;
  std::vector<nodes::HiddenObstacleScratch> hidden_scratch;
  std::vector<nodes::RansacFloorFit> floor_fit;  // kRansac: the plane fit
  LaserScan laser;
  bool laser_ok = false;
  nodes::InputFault laser_fault = nodes::InputFault::kOk;
  GroundTruth truth;
  OdometryPose odometry;  // invalid without a source, or when it is older than engine.max_age_s
  VirtualScan scan;
  nodes::MemoryReport memory;
  int64_t due_wall_ns = 0;   // wall time at which the cycle's data was complete
  int64_t post_wall_ns = 0;  // wall time at which it entered the graph
  int64_t out_wall_ns = 0;   // wall time at which the scan left the graph
  // End-to-end: first exposure start to scan out (real devices: the oldest input used, by its
  // own stamp, to scan out).
  double latency_s = 0.0;
  std::vector<int64_t> step_ns;  // wall time of each step (StepTimeCount) for this cycle
  // Chains of this cycle (cameras and laser) not yet at the merge; the last one passes it on.
  // The graph's own state: a copy of the slot starts at 0.
  struct Countdown {
    std::atomic<int> n{0};
    Countdown() = default;
    Countdown(const Countdown&) {}
    Countdown& operator=(const Countdown&) { return *this; }
  };
  Countdown chains_pending;

  int camera_count() const { return static_cast<int>(frames.size()); }
};

// A consumer of finished cycles. Called from one thread, in cycle order; must not keep
// references into the slot after returning.
class ScanSink {
 public:
  virtual ~ScanSink() = default;
  virtual void Consume(const CycleSlot& slot) = 0;
};

struct Sensors {
  std::vector<hw::TofCamera*> cameras;  // one per configured camera, in config order
  hw::LaserScanner* laser = nullptr;
  hw::TruthSource* truth = nullptr;  // optional
  // Optional: the robot's odometry, read with the laser, for the obstacle memory
  // (processing.memory); without it the memory stays empty.
  hw::OdometrySource* odometry = nullptr;
  // Optional: the trigger-chain cycle each cycle's inputs were taken in (a replay's recorded
  // seq); without one, cycle n is expected at cycle n's timing.
  const hw::CycleMap* cycle_map = nullptr;
  // Real devices (hw/ros2): the clock they stamp on. Each cycle then takes the newest input of
  // every source and its latency runs from the oldest input it used (hw::SensorClock).
  const hw::SensorClock* clock = nullptr;
};

struct RunSettings {
  int threads = 0;  // 0 = all cores
  // Pace cycles on the wall clock. Real-time runs also call every sensor through a deadline
  // (hw/deadline_sensors.h, engine.deadline_periods periods): a driver whose Acquire hangs
  // makes its input missing instead of stalling the graph.
  bool realtime = false;
  // The sensor cycle the first Run() starts at: a replay seeked to its k-th cycle (the monitor)
  // starts there, as a new engine would have, with no filter state from earlier cycles.
  uint64_t first_cycle = 0;
  // >= 0: the processing part of every cycle's latency is taken to be this, not the wall time
  // the cycle took (a simulated drive renders slower than real time, and its speed governor,
  // which reads the latency, must not depend on the machine's load). < 0: measured.
  double modeled_processing_s = -1.0;
};

struct NodeTiming {
  std::string name;
  TimingSummary timing;
};

struct RunStats {
  uint64_t cycles = 0;            // scans delivered
  uint64_t dropped = 0;           // cycles dropped before entering the graph (overload)
  uint64_t acquire_failures = 0;  // sensor delivered nothing usable
  // Real-time runs: sensor calls given up on after the deadline, and calls refused because the
  // driver was still inside one of those (both also counted as acquire failures).
  uint64_t acquire_timeouts = 0;
  uint64_t step_failures = 0;      // a processing step threw (its camera's sector was blocked)
  uint64_t overlapped_frames = 0;  // frames flagged with exposure overlap
  // Inputs (camera frames and laser scans) not used, per nodes::InputFault (index 0, kOk, stays
  // 0): the boundary checks' reasons, kMissing for nothing delivered, kRecovering for good
  // inputs of a source still within engine.recovery_frames of its last fault.
  std::array<uint64_t, nodes::kInputFaultCount> input_faults{};
  uint64_t degraded_scans = 0;  // scans with VirtualScan::degraded_any
  uint64_t stop_scans = 0;      // scans whose max_speed_mps the fail-safe set to 0
  // Frames per camera whose RANSAC floor plane was refused (tilted, at the wrong height, too
  // little support), so that the simple distance test classified them instead.
  std::vector<uint64_t> floor_fallbacks;  // per camera
  int max_in_flight_seen = 0;
  double wall_s = 0.0;
  double rate_hz = 0.0;
  TimingSummary latency;  // end-to-end, exposure start to scan out
  // The worst reaction time the speed governor used: period + the latency p99 over the recent
  // engine.reaction_window_cycles, maximised over the run.
  double reaction_time_s = 0.0;
  double reaction_speed_mps = 0.0;  // eq. 4.1 at reaction_time_s, every source in (ungoverned)
  // The speed the run commanded: the lowest VirtualScan::max_speed_mps of its scans (0 when any
  // scan stopped, 0 with no scan).
  double max_speed_mps = 0.0;
  TimingSummary engine_latency;  // entry into the graph to scan out
  std::vector<NodeTiming> nodes;
};

// Live counters for a status line, readable from any thread while running.
struct LiveStatus {
  std::atomic<uint64_t> cycles{0};
  std::atomic<uint64_t> dropped{0};
  std::atomic<int64_t> last_latency_ns{0};
  std::atomic<float> nearest_m{kInf};
  std::atomic<float> max_speed_mps{0.0f};
  // The newest cycle's sources, cameras by config index and the laser at kMaxCameras: out
  // (not used) and why (nodes::InputFault; kOk when a step failed on a good input).
  std::array<std::atomic<bool>, kMaxCameras + 1> out{};
  std::array<std::atomic<uint8_t>, kMaxCameras + 1> fault{};
};

class Engine {
 public:
  // Sensors must outlive the engine. `floor_models` (optional) are the cameras' floor models,
  // needed by a camera whose floor method is "calibrated". Throws ConfigError on invalid
  // options, on a model that does not fit its camera, and on a calibrated floor method without
  // a model.
  Engine(const RobotConfig& config, const Sensors& sensors, const RunSettings& settings,
         const FloorModels* floor_models = nullptr);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // Sinks are called in the order added; add before Run().
  void AddSink(ScanSink* sink);

  // Runs the next `count` cycles and returns when every scan has left. May be called again to
  // continue (cycle numbers go on); statistics accumulate until ResetStats(). Not reentrant:
  // one Run() at a time, from one thread.
  void Run(uint64_t count);
  // Ends the Run() in progress early, and every later one at once: no further cycle enters the
  // graph, those in it are delivered. One atomic store: safe from a signal handler.
  void RequestStop() { stop_requested_.store(true, std::memory_order_relaxed); }
  void ResetStats();
  RunStats Stats() const;
  const LiveStatus& live() const { return live_; }

  // Replaces the processing options; takes effect from the next cycle entering the graph.
  // Returns the validation problem, or "" if applied. Refused, among others, when a camera is
  // to use floor calibration and has no floor model.
  std::string SetProcessingOptions(const ProcessingOptions& options);
  ProcessingOptions processing_options() const;
  // Replaces camera `camera`'s floor model from the next cycle on (the calibration wizard's
  // commit). Returns why it was refused (the model does not fit the camera), or "".
  std::string SetFloorModel(int camera, const nodes::FloorModel& model);
  bool has_floor_model(int camera) const;
  // The floor models in use, one per camera, or nullopt when a camera has none: what a new
  // engine on the same robot needs to go on as this one (a monitor's seek after a commit).
  std::optional<FloorModels> floor_models() const;
  // The amplitude slope of camera `camera`'s floor model in use (nodes::FloorModel::
  // amplitude_slope_m), 0 without one.
  float floor_amplitude_slope(int camera) const;
  int threads() const { return settings_.threads; }
  // Names of the steps of CycleSlot::step_ns ("acquire left", ..., "merge").
  std::vector<std::string> StepNames() const;

 private:
  struct Graph;
  void ClockThread();
  void ClockLoop(std::unique_lock<std::mutex>& lock);
  CycleSlot* AcquireSlotLocked();
  void ReleaseSlot(CycleSlot* slot);
  void Post(uint64_t cycle, int64_t due_wall_ns, bool last_of_run, CycleSlot* slot);
  void BuildGraph();
  // The node bodies (engine/steps.h does the work), in the order of the diagram.
  void AcquireCamera(CycleSlot& s, int camera);
  void UncertaintyNode(CycleSlot& s, int camera);
  void SmoothNode(CycleSlot& s, int camera);
  void ClassifyNode(CycleSlot& s, int camera);
  void ProjectNode(CycleSlot& s, int camera);
  void ConfirmNode(CycleSlot& s, int camera);
  void AcquireLaser(CycleSlot& s);
  void MergeNode(CycleSlot& s);
  void DeliverNode(CycleSlot& s);
  template <typename Step>
  void Guard(CycleSlot& slot, int camera, Step&& step);
  std::string CheckOptionsLocked(const ProcessingOptions& options) const;
  std::string MakeCalibratedFloor(int camera, const nodes::FloorModel& model,
                                  std::shared_ptr<const CalibratedFloor>* out) const;

  RobotConfig config_;
  Sensors sensors_;
  RunSettings settings_;
  hw::TriggerChain chain_;

  std::vector<std::unique_ptr<CycleSlot>> slots_;
  std::vector<CycleSlot*> free_slots_;  // capacity max_in_flight, never reallocates
  mutable std::mutex mutex_;            // guards tokens, counters_ and current_options_
  std::condition_variable slot_freed_;
  std::condition_variable clock_wake_;
  std::thread clock_thread_;
  bool stop_ = false;
  std::atomic<bool> stop_requested_{false};
  uint64_t requested_cycles_ = 0;
  int in_flight_ = 0;
  ProcessingOptions current_options_;
  std::vector<std::shared_ptr<const CalibratedFloor>> current_floor_;

  CycleClock clock_;  // guarded by mutex_
  uint64_t next_seq_ = 0;

  RunStats counters_;
  DurationHistogram latency_;
  DurationHistogram engine_latency_;
  LiveStatus live_;
  std::vector<ScanSink*> sinks_;
  // Real-time runs: the sensors behind their deadlines (sensors_ points to these).
  std::vector<std::unique_ptr<hw::DeadlineCamera>> deadline_cameras_;
  std::unique_ptr<hw::DeadlineLaser> deadline_laser_;
  std::unique_ptr<Graph> graph_;
};

}  // namespace tofguard::engine
