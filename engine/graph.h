// Inside the engine: the graph's nodes and shared state (Engine::Graph), and what every node body
// does around its step (timing, ThreadSanitizer's view of the hand-offs). Included by
// engine/engine.cpp (construction, the clock) and engine/graph.cpp (the nodes and the edges);
// not part of the engine's interface.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>

#include "engine/engine.h"
#include "engine/tsan_annotations.h"
#include "nodes/input_check.h"
#include "nodes/temporal_confirm.h"

namespace tofguard::engine {

namespace flow = tbb::flow;

// The message every edge carries: the cycle's place in the run and its preallocated slot.
struct Tick {
  uint64_t seq = 0;
  CycleSlot* slot = nullptr;
};

// Passes a cycle on when the last of its chains arrives (CycleSlot::chains_pending).
using GateNode = flow::multifunction_node<Tick, std::tuple<Tick>>;
using StepNode = flow::function_node<Tick, Tick>;

struct NodeClock {
  std::string name;
  int index = 0;  // in Graph::clocks, and in CycleSlot::step_ns for the first StepTimeCount
  DurationHistogram histogram;
};

// Times one node body, into the node's histogram and, given a slot, into the cycle's step_ns.
class Timed {
 public:
  explicit Timed(NodeClock* clock, CycleSlot* slot = nullptr)
      : clock_(clock), slot_(slot), start_ns_(SteadyNowNs()) {}
  ~Timed() {
    const int64_t ns = SteadyNowNs() - start_ns_;
    clock_->histogram.Record(ns);
    if (slot_ != nullptr) slot_->step_ns[clock_->index] = ns;
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  NodeClock* clock_;
  CycleSlot* slot_;
  int64_t start_ns_;
};

// Logs a failure kind once per run, however often it repeats; the counters keep the number.
inline void LogOnce(std::atomic<bool>* logged, const std::string& message) {
  if (!logged->exchange(true)) std::fprintf(stderr, "tofguard: %s\n", message.c_str());
}

// ThreadSanitizer's view of the hand-offs oneTBB orders inside libtbb (engine/tsan_annotations.h).
// Up to the gate a cycle runs as parallel chains, one per camera and the laser's; from the
// merge on as one. Each chain's sync address is the part of the slot it fills.
inline const void* CameraChain(const CycleSlot& s, int camera) { return &s.results[camera]; }
inline const void* LaserChain(const CycleSlot& s) { return &s.laser; }
inline const void* MergedChain(const CycleSlot& s) { return &s.scan; }
// Released at the end of every engine's construction and acquired first thing in every node
// body, before it reads its captures: a body runs only after its graph was built, but a worker
// thread that an earlier engine started learns of the new graph inside libtbb. Only its address
// is used, fixed at link time, so that taking it reads nothing the constructor wrote.
inline char graph_built;

// One node body's place in its chain: it happens after what the chain's previous node did and
// before what its next node does, as oneTBB orders a message's put before the successor's body.
// A serial node's bodies also follow each other (on `serial_node`), as oneTBB runs them; an
// unlimited node's bodies for different cycles stay unordered, as they really are.
class HandOff {
 public:
  explicit HandOff(const void* chain, const void* serial_node = nullptr)
      : chain_(chain), serial_node_(serial_node) {
    TsanAcquire(chain_);
    if (serial_node_ != nullptr) TsanAcquire(serial_node_);
  }
  ~HandOff() {
    if (serial_node_ != nullptr) TsanRelease(serial_node_);
    TsanRelease(chain_);
  }
  HandOff(const HandOff&) = delete;
  HandOff& operator=(const HandOff&) = delete;

 private:
  const void* chain_;
  const void* serial_node_;
};

inline int ResolveThreads(int threads) {
  return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency());
}

// Real time: an acquisition runs on its sensor's own thread, not on a oneTBB worker, since it
// waits for the device (up to the deadline) and a waiting worker would stall the processing of
// complete cycles. The acquire node (an async_node) only queues the cycle here; the thread runs
// the node's body and puts the cycle back into the graph, in the order queued.
class SensorThread {
 public:
  using Gateway = flow::async_node<Tick, Tick>::gateway_type;
  // `capacity`: the most cycles that can wait at once (the engine's tokens).
  SensorThread(int capacity, std::function<Tick(Tick)> body);
  ~SensorThread();  // after the graph is idle: nothing is queued
  SensorThread(const SensorThread&) = delete;
  SensorThread& operator=(const SensorThread&) = delete;

  // Called from the acquire node's body; returns at once.
  void Submit(Tick tick, Gateway& gateway);

 private:
  void Loop();

  std::function<Tick(Tick)> body_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Tick> queue_;  // ring of `capacity`, sized once
  int head_ = 0;
  int size_ = 0;
  Gateway* gateway_ = nullptr;  // the same for every cycle
  bool stop_ = false;
  std::thread thread_;
};

using AcquireNode = flow::async_node<Tick, Tick>;

struct Engine::Graph {
  Graph(int threads, int camera_count)
      : arena(threads),
        acquire(camera_count),
        acquire_async(camera_count),
        uncertainty(camera_count),
        smooth(camera_count),
        classify(camera_count),
        project(camera_count),
        camera_order(camera_count),
        confirm(camera_count),
        confirmers(camera_count),
        cameras(camera_count),
        floor_fallbacks(camera_count),
        camera_history(camera_count) {}

  tbb::task_arena arena;
  std::unique_ptr<flow::graph> g;

  std::unique_ptr<flow::broadcast_node<Tick>> trigger;
  // The acquire nodes: function nodes in fast mode; in real time async nodes whose bodies run on
  // a SensorThread each (the order: the cameras, then the laser).
  std::vector<std::unique_ptr<StepNode>> acquire;
  std::vector<std::unique_ptr<AcquireNode>> acquire_async;
  std::unique_ptr<StepNode> acquire_laser;
  std::unique_ptr<AcquireNode> acquire_laser_async;
  std::vector<std::unique_ptr<SensorThread>> sensor_threads;
  std::vector<std::unique_ptr<StepNode>> uncertainty, smooth, classify, project;
  // Per camera, the projected beams in cycle order into the temporal filter, which keeps state.
  std::vector<std::unique_ptr<flow::sequencer_node<Tick>>> camera_order;
  std::vector<std::unique_ptr<StepNode>> confirm;
  std::vector<nodes::BeamConfirmer> confirmers;  // each touched by its serial node
  std::unique_ptr<GateNode> gate;
  std::unique_ptr<StepNode> merge;
  std::unique_ptr<flow::sequencer_node<Tick>> order;
  std::unique_ptr<flow::function_node<Tick, flow::continue_msg>> deliver;

  std::vector<std::unique_ptr<NodeClock>> clocks;
  NodeClock* Clock(const std::string& name) {
    clocks.push_back(std::make_unique<NodeClock>());
    clocks.back()->name = name;
    clocks.back()->index = static_cast<int>(clocks.size()) - 1;
    return clocks.back().get();
  }

  std::vector<CameraSetup> cameras;
  nodes::BeamGeometry beams;
  nodes::ObstacleMemory memory;  // touched by the deliver node only (cycle order)

  std::atomic<uint64_t> acquire_failures{0};
  std::atomic<uint64_t> step_failures{0};
  std::atomic<bool> logged_step_failure{false};
  std::atomic<uint64_t> overlapped_frames{0};
  std::vector<std::atomic<uint64_t>> floor_fallbacks;
  std::atomic<bool> logged_camera_failure{false};
  std::atomic<bool> logged_laser_failure{false};

  // Fail-safe. Histories: each touched only by its source's serial acquire node.
  std::vector<nodes::InputHistory> camera_history;
  nodes::InputHistory laser_history;
  std::array<std::atomic<uint64_t>, nodes::kInputFaultCount> input_faults{};
  // Per source (cameras by index, the laser last) and fault: logged already.
  std::array<std::array<std::atomic<bool>, nodes::kInputFaultCount>, kMaxCameras + 1>
      logged_fault{};
  std::atomic<uint64_t> degraded_scans{0};
  std::atomic<uint64_t> stop_scans{0};
  std::unique_ptr<RecentP99> recent_latency;  // the deliver node's window
  std::atomic<int64_t> worst_reaction_p99_ns{0};
  std::atomic<double> lowest_speed_mps{std::numeric_limits<double>::infinity()};

  // Counts an input that is not used and logs its kind once per run and source (`source`: the
  // camera's index, kMaxCameras for the laser; the message is built only then: steady state
  // allocates nothing).
  void CountFault(nodes::InputFault fault, int source, const char* kind, const std::string& name) {
    if (fault == nodes::InputFault::kOk) return;
    const int k = static_cast<int>(fault);
    input_faults[k].fetch_add(1, std::memory_order_relaxed);
    std::atomic<bool>& logged = logged_fault[std::clamp(source, 0, kMaxCameras)][k];
    if (fault == nodes::InputFault::kRecovering || logged.load()) return;
    LogOnce(&logged, std::string(kind) + name + ": input refused (" + nodes::InputFaultText(fault) +
                         "), its view reported blocked; counted in the run summary");
  }
};

}  // namespace tofguard::engine
