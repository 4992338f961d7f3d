#include "engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>

#include "core/yaml_reader.h"
#include "engine/tsan_annotations.h"
#include "nodes/amplitude_correction.h"
#include "nodes/blocked_sector.h"
#include "nodes/floor_classifier.h"
#include "nodes/flying_pixels.h"
#include "nodes/input_check.h"
#include "nodes/merge.h"
#include "nodes/projection.h"
#include "nodes/smoothing.h"
#include "nodes/speed_governor.h"
#include "nodes/temporal_confirm.h"
#include "nodes/uncertainty.h"

namespace tofguard::engine {

namespace flow = tbb::flow;

namespace {

// The message every edge carries: the cycle's place in the run and its preallocated slot.
struct Tick {
  uint64_t seq = 0;
  CycleSlot* slot = nullptr;
};

using JoinNode = flow::join_node<std::tuple<Tick, Tick, Tick>, flow::key_matching<uint64_t>>;
using StepNode = flow::function_node<Tick, Tick>;

struct NodeClock {
  std::string name;
  int index = 0;  // in Graph::clocks, and in CycleSlot::step_ns for the first kStepTimeCount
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
void LogOnce(std::atomic<bool>* logged, const std::string& message) {
  if (!logged->exchange(true)) std::fprintf(stderr, "tofguard: %s\n", message.c_str());
}

// ThreadSanitizer's view of the hand-offs oneTBB orders inside libtbb (engine/tsan_annotations.h).
// Up to the join a cycle runs as three parallel chains, camera 0's, camera 1's and the laser's;
// from the merge on as one. Each chain's sync address is the part of the slot it fills.
const void* CameraChain(const CycleSlot& s, int camera) { return &s.results[camera]; }
const void* LaserChain(const CycleSlot& s) { return &s.laser; }
const void* MergedChain(const CycleSlot& s) { return &s.scan; }
// Released at the end of every engine's construction and acquired first thing in every node
// body, before it reads its captures: a body runs only after its graph was built, but a worker
// thread that an earlier engine started learns of the new graph inside libtbb. Only its address
// is used, fixed at link time, so that taking it reads nothing the constructor wrote.
char graph_built;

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

int ResolveThreads(int threads) {
  return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency());
}

}  // namespace

CalibratedFloor CalibratedFloor::Of(const nodes::FloorModel& model,
                                    const cv::Mat_<float>& geometric_floor_range_m) {
  CalibratedFloor f;
  f.model = model;
  f.expected_range_m = nodes::CalibratedFloorRange(model, geometric_floor_range_m);
  f.extrapolated_range_m = nodes::ExtrapolatedFloorRange(model, geometric_floor_range_m);
  f.noise_sd_m = nodes::PooledFloorNoise(model);
  f.noise_per_dl = nodes::FloorNoisePerDl(model);
  if (!model.log_amplitude.empty()) f.floor_amplitude = nodes::FloorAmplitude(model);
  return f;
}

nodes::FloorReference CalibratedFloor::Reference(const nodes::FloorOptions& options,
                                                 const PixelGeometry* geometry) const {
  nodes::FloorReference r;
  r.geometry = geometry;
  const bool extrapolate = options.extrapolate_reference;
  r.calibrated_range_m = extrapolate ? &extrapolated_range_m : &expected_range_m;
  r.calibrated_noise = {&noise_sd_m, extrapolate ? noise_per_dl : 0.0f};
  return r;
}

struct Engine::Graph {
  explicit Graph(int slots)
      : control(tbb::global_control::max_allowed_parallelism, slots), arena(slots) {}

  tbb::global_control control;
  tbb::task_arena arena;
  std::unique_ptr<flow::graph> g;

  std::unique_ptr<flow::broadcast_node<Tick>> trigger;
  std::array<std::unique_ptr<StepNode>, kCameraCount> acquire, uncertainty, smooth, classify,
      project;
  // Per camera, the projected beams in cycle order into the temporal filter, which keeps state.
  std::array<std::unique_ptr<flow::sequencer_node<Tick>>, kCameraCount> camera_order;
  std::array<std::unique_ptr<StepNode>, kCameraCount> confirm;
  std::array<nodes::BeamConfirmer, kCameraCount> confirmers;  // each touched by its serial node
  std::unique_ptr<StepNode> acquire_laser;
  std::unique_ptr<JoinNode> join;
  std::unique_ptr<flow::function_node<JoinNode::output_type, Tick>> merge;
  std::unique_ptr<flow::sequencer_node<Tick>> order;
  std::unique_ptr<flow::function_node<Tick, flow::continue_msg>> deliver;

  std::vector<std::unique_ptr<NodeClock>> clocks;
  NodeClock* Clock(const std::string& name) {
    clocks.push_back(std::make_unique<NodeClock>());
    clocks.back()->name = name;
    clocks.back()->index = static_cast<int>(clocks.size()) - 1;
    return clocks.back().get();
  }

  std::array<PixelGeometry, kCameraCount> geometry;
  std::array<std::vector<float>, kCameraCount> blocked;  // per-beam near edge of each view
  nodes::BeamGeometry beams;
  std::array<double, kCameraCount> unambiguous_m{};

  std::atomic<uint64_t> acquire_failures{0};
  std::atomic<uint64_t> step_failures{0};
  std::atomic<bool> logged_step_failure{false};
  std::atomic<uint64_t> overlapped_frames{0};
  std::array<std::atomic<uint64_t>, kCameraCount> floor_fallbacks{};
  std::atomic<bool> logged_camera_failure{false};
  std::atomic<bool> logged_laser_failure{false};

  // Fail-safe. Histories: each touched only by its source's serial acquire node.
  std::array<nodes::InputHistory, kCameraCount> camera_history;
  nodes::InputHistory laser_history;
  std::array<std::atomic<uint64_t>, nodes::kInputFaultCount> input_faults{};
  std::array<std::atomic<bool>, nodes::kInputFaultCount> logged_fault{};
  std::atomic<uint64_t> degraded_scans{0};
  std::atomic<uint64_t> stop_scans{0};
  std::unique_ptr<RecentP99> recent_latency;  // the deliver node's window
  std::atomic<int64_t> worst_reaction_p99_ns{0};
  std::atomic<double> lowest_speed_mps{std::numeric_limits<double>::infinity()};

  // Counts an input that is not used and logs its kind once per run (the message is built only
  // then: steady state allocates nothing).
  void CountFault(nodes::InputFault fault, const char* kind, const std::string& name) {
    if (fault == nodes::InputFault::kOk) return;
    const int k = static_cast<int>(fault);
    input_faults[k].fetch_add(1, std::memory_order_relaxed);
    if (fault == nodes::InputFault::kRecovering || logged_fault[k].load()) return;
    LogOnce(&logged_fault[k], std::string(kind) + name + ": input refused (" +
                                  nodes::InputFaultName(fault) +
                                  "), its view reported blocked; counted in the run summary");
  }
};

Engine::Engine(const RobotConfig& config, const Sensors& sensors, const RunSettings& settings,
               const FloorModels* floor_models)
    : config_(config),
      sensors_(sensors),
      settings_(settings),
      chain_(config.trigger, config.rate_hz,
             {config.cameras[0].integration_s, config.cameras[1].integration_s}) {
  if (const std::string problem = config.processing.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": processing: " + problem);
  }
  if (const std::string problem = config.trigger.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": trigger: " + problem);
  }
  if (const std::string problem = config.engine.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": " + problem);
  }
  for (const hw::TofCamera* camera : sensors.cameras) {
    if (camera == nullptr) throw ConfigError("engine: a camera is missing");
  }
  if (sensors.laser == nullptr) throw ConfigError("engine: the laser is missing");
  // Configure the devices as a driver would before the first trigger.
  for (int i = 0; i < kCameraCount; ++i) {
    try {
      sensors.cameras[i]->SetIntegrationTime(config.cameras[i].integration_s);
      sensors.cameras[i]->SetFrameRate(config.rate_hz);
      sensors.cameras[i]->SetTriggerMode(config.trigger.mode);
    } catch (const std::exception& e) {
      throw ConfigError(config.source + ": cameras[" + std::to_string(i) + "] (" +
                        config.cameras[i].name + "): " + e.what());
    }
  }

  if (settings_.realtime) {
    const double timeout_s = config.engine.input.deadline_periods * chain_.period_s();
    for (int i = 0; i < kCameraCount; ++i) {
      deadline_cameras_[i] = std::make_unique<hw::DeadlineCamera>(sensors.cameras[i], timeout_s);
      sensors_.cameras[i] = deadline_cameras_[i].get();
    }
    deadline_laser_ = std::make_unique<hw::DeadlineLaser>(sensors.laser, timeout_s);
    sensors_.laser = deadline_laser_.get();
  }
  settings_.threads = ResolveThreads(settings.threads);
  // In real time an acquire node only waits for its sensor's deadline thread (the driver runs
  // there), holding a worker for up to the deadline: the three waits get slots of their own, so
  // that `threads` workers stay free for the laser and the processing of complete cycles.
  const int wait_slots = settings_.realtime ? kCameraCount + 1 : 0;
  graph_ = std::make_unique<Graph>(settings_.threads + wait_slots);
  Graph& gr = *graph_;
  gr.beams = nodes::BeamGeometry::FromLaser(config.laser);
  for (int i = 0; i < kCameraCount; ++i) {
    gr.geometry[i] = ComputePixelGeometry(config.cameras[i].intrinsics, config.cameras[i].mount);
    nodes::ComputeBlockedSector(gr.geometry[i], gr.beams, &gr.blocked[i]);
    gr.unambiguous_m[i] = UnambiguousRange(config.cameras[i].modulation_hz);
  }
  gr.recent_latency = std::make_unique<RecentP99>(config.engine.reaction_window_cycles);
  if (floor_models != nullptr) {
    for (int i = 0; i < kCameraCount; ++i) {
      if (const std::string problem =
              MakeCalibratedFloor(i, (*floor_models)[i], &current_floor_[i]);
          !problem.empty()) {
        throw ConfigError(problem);
      }
    }
  }
  if (const std::string problem = CheckOptionsLocked(config.processing); !problem.empty()) {
    throw ConfigError(config.source + ": " + problem);
  }

  // Tokens: one preallocated slot per cycle in flight.
  const int tokens = config.engine.max_in_flight;
  free_slots_.reserve(tokens);
  for (int i = 0; i < tokens; ++i) {
    auto slot = std::make_unique<CycleSlot>();
    for (int c = 0; c < kCameraCount; ++c) {
      const CameraIntrinsics& in = config.cameras[c].intrinsics;
      slot->frames[c].distance_m.create(in.height, in.width);
      slot->frames[c].amplitude.create(in.height, in.width);
      slot->frames[c].intensity.create(in.height, in.width);
      slot->results[c].sensor_id = c;
      slot->results[c].distance_m.create(in.height, in.width);
      slot->results[c].corrected_m.create(in.height, in.width);
      slot->results[c].projected_m.create(in.height, in.width);
      slot->corrected_raw_m[c].create(in.height, in.width);
      slot->results[c].dl_m.create(in.height, in.width);
      slot->results[c].classes.create(in.height, in.width);
      slot->results[c].beam_range_m.assign(config.laser.beams, kInf);
      slot->results[c].supported_classes.create(in.height, in.width);
      slot->results[c].supported_beam_range_m.assign(config.laser.beams, kInf);
    }
    slot->laser.ranges_m.assign(config.laser.beams, kNaN);
    slot->truth.hazard_range_m.assign(config.laser.beams, kInf);
    VirtualScan& scan = slot->scan;
    scan.laser_range_m.assign(config.laser.beams, kInf);
    scan.tof_range_m.assign(config.laser.beams, kInf);
    scan.tof_sensor.assign(config.laser.beams, -1);
    scan.range_m.assign(config.laser.beams, kInf);
    scan.source.assign(config.laser.beams, BeamSource::kNone);
    scan.degraded.assign(config.laser.beams, 0);
    free_slots_.push_back(slot.get());
    slots_.push_back(std::move(slot));
  }
  current_options_ = config.processing;

  gr.arena.execute([&] {
    gr.g = std::make_unique<flow::graph>();
    flow::graph& g = *gr.g;
    gr.trigger = std::make_unique<flow::broadcast_node<Tick>>(g);

    for (int i = 0; i < kCameraCount; ++i) {
      const std::string cam = config.cameras[i].name;
      NodeClock* t_acquire = gr.Clock("acquire " + cam);
      NodeClock* t_uncertainty = gr.Clock("uncertainty " + cam);
      NodeClock* t_smooth = gr.Clock("smooth " + cam);
      NodeClock* t_classify = gr.Clock("classify " + cam);
      NodeClock* t_project = gr.Clock("project " + cam);
      NodeClock* t_confirm = gr.Clock("confirm " + cam);

      // The camera is a device: one acquisition at a time.
      gr.acquire[i] = std::make_unique<StepNode>(g, flow::serial, [this, i, t_acquire](Tick t) {
        TsanAcquire(&graph_built);
        CycleSlot& s = *t.slot;
        // Released after the step time is written (destroyed after `timed`).
        HandOff hand_off(CameraChain(s, i), &graph_->acquire[i]);
        Timed timed(t_acquire, t.slot);
        TofFrame& frame = s.frames[i];
        bool ok = false;
        try {
          ok = sensors_.cameras[i]->Acquire(s.cycle, s.timing.camera[i], &frame);
        } catch (const std::exception& e) {
          LogOnce(&graph_->logged_camera_failure,
                  "camera " + config_.cameras[i].name + " failed: " + e.what());
        }
        // Boundary checks (docs/safety.md): a refused frame is a missing one.
        const CameraIntrinsics& in = config_.cameras[i].intrinsics;
        const hw::ExposureTiming& expected_timing = s.timing.camera[i];
        const nodes::ExpectedInput expected{s.cycle,
                                            in.width,
                                            in.height,
                                            expected_timing.exposure_start_ns,
                                            expected_timing.exposure_end_ns,
                                            chain_.period_s()};
        nodes::InputFault fault = nodes::InputFault::kMissing;
        uint64_t hash = 0;
        if (ok) {
          fault = nodes::CheckFrame(frame, expected, graph_->camera_history[i],
                                    config_.engine.input, &hash);
        }
        if (fault == nodes::InputFault::kMissing || fault == nodes::InputFault::kWrongSize) {
          graph_->acquire_failures.fetch_add(1, std::memory_order_relaxed);
        }
        if (ok && (frame.flags & kFrameExposureOverlap)) {
          graph_->overlapped_frames.fetch_add(1, std::memory_order_relaxed);
        }
        fault = nodes::UpdateHistory(fault, frame.cycle, frame.exposure_start_ns, hash,
                                     config_.engine.input, &graph_->camera_history[i]);
        graph_->CountFault(fault, "camera ", config_.cameras[i].name);
        s.frame_fault[i] = fault;
        s.frame_ok[i] = fault == nodes::InputFault::kOk;
        return t;
      });
      // Stateless steps: any number of cycles at once.
      gr.uncertainty[i] =
          std::make_unique<StepNode>(g, flow::unlimited, [this, i, t_uncertainty](Tick t) {
            TsanAcquire(&graph_built);
            CycleSlot& s = *t.slot;
            // Released after the step time is written (destroyed after `timed`).
            HandOff hand_off(CameraChain(s, i));
            Timed timed(t_uncertainty, t.slot);
            if (s.frame_ok[i]) {
              Guard(s, i, [&] {
                nodes::ComputeUncertainty(s.frames[i].amplitude, s.frames[i].intensity,
                                          graph_->unambiguous_m[i], &s.results[i].dl_m);
                nodes::RejectFlyingPixels(s.frames[i].distance_m, s.options.flying_pixels,
                                          &s.results[i].dl_m);
              });
            }
            return t;
          });
      gr.smooth[i] = std::make_unique<StepNode>(g, flow::unlimited, [this, i, t_smooth](Tick t) {
        TsanAcquire(&graph_built);
        CycleSlot& s = *t.slot;
        // Released after the step time is written (destroyed after `timed`).
        HandOff hand_off(CameraChain(s, i));
        Timed timed(t_smooth, t.slot);
        if (s.frame_ok[i]) {
          Guard(s, i, [&] {
            nodes::SmoothDistance(s.frames[i].distance_m, s.results[i].dl_m,
                                  s.options.uncertainty.threshold_m, s.options.smoothing,
                                  &s.smoothing_scratch[i], &s.results[i].distance_m);
            const CalibratedFloor* floor = s.floor[i].get();
            CameraResult& r = s.results[i];
            r.amplitude_corrected = false;
            const nodes::FloorOptions& fo = s.options.floor;
            if (floor != nullptr && nodes::CorrectsAmplitude(fo, floor->model)) {
              // Smoothed a second time only when a pixel was corrected (none: the same image).
              r.amplitude_corrected =
                  nodes::CorrectAmplitude(s.frames[i].distance_m, s.frames[i].amplitude, r.dl_m,
                                          s.options.uncertainty.threshold_m, floor->floor_amplitude,
                                          floor->model.amplitude_slope_m,
                                          fo.amplitude_correction_below,
                                          fo.amplitude_correction_above, &s.corrected_raw_m[i]) > 0;
            }
            if (r.amplitude_corrected) {
              nodes::SmoothDistance(s.corrected_raw_m[i], r.dl_m, s.options.uncertainty.threshold_m,
                                    s.options.smoothing, &s.smoothing_scratch[i], &r.corrected_m);
            }
          });
        }
        return t;
      });
      gr.classify[i] =
          std::make_unique<StepNode>(g, flow::unlimited, [this, i, t_classify](Tick t) {
            TsanAcquire(&graph_built);
            CycleSlot& s = *t.slot;
            // Released after the step time is written (destroyed after `timed`).
            HandOff hand_off(CameraChain(s, i));
            Timed timed(t_classify, t.slot);
            CameraResult& r = s.results[i];
            r.cycle = s.cycle;
            if (s.frame_ok[i]) {
              Guard(s, i, [&] {
                nodes::FloorReference reference;
                reference.geometry = &graph_->geometry[i];
                if (s.floor[i]) {
                  reference = s.floor[i]->Reference(s.options.floor, reference.geometry);
                }
                // The sampler's stream: the same cycle and camera draw the same samples on any
                // thread, so runs stay deterministic.
                const uint64_t stream = s.cycle * 16 + static_cast<uint64_t>(i);
                const nodes::FloorOutcome outcome = nodes::ClassifyFloor(
                    s.options.floor_method[i], r.amplitude_corrected ? r.corrected_m : r.distance_m,
                    r.dl_m, reference, s.options.floor, s.options.ransac, s.options.slope,
                    s.options.uncertainty, stream, &s.ransac_scratch[i], &r.classes);
                r.class_count = outcome.class_count;
                r.frame_offset_m = outcome.frame_offset_m;
                r.floor_fallback = outcome.fell_back;
                s.floor_fit[i] = outcome.fit;
                if (outcome.fell_back) {
                  graph_->floor_fallbacks[i].fetch_add(1, std::memory_order_relaxed);
                }
              });
            }
            if (!s.frame_ok[i]) {
              r.class_count = {};
              r.frame_offset_m = 0.0f;
              r.floor_fallback = false;
              r.classes.setTo(static_cast<uint8_t>(PixelClass::kNoReturn));
            }
            return t;
          });
      gr.project[i] = std::make_unique<StepNode>(g, flow::unlimited, [this, i, t_project](Tick t) {
        TsanAcquire(&graph_built);
        CycleSlot& s = *t.slot;
        // Released after the step time is written (destroyed after `timed`).
        HandOff hand_off(CameraChain(s, i));
        Timed timed(t_project, t.slot);
        CameraResult& r = s.results[i];
        r.range_corrected = false;
        if (s.frame_ok[i]) {
          Guard(s, i, [&] {
            const CalibratedFloor* floor = s.floor[i].get();
            const nodes::ProjectionOptions& po = s.options.projection;
            if (floor != nullptr && nodes::CorrectsObstacleRanges(po, floor->model)) {
              const nodes::FloorReference reference =
                  floor->Reference(s.options.floor, &graph_->geometry[i]);
              r.range_corrected =
                  nodes::CorrectObstacleRanges(
                      r.distance_m, s.frames[i].amplitude, r.classes,
                      graph_->geometry[i].floor_range_m, *reference.calibrated_range_m,
                      r.frame_offset_m, floor->floor_amplitude, floor->model.amplitude_slope_m,
                      po.range_correction_above, po.range_correction_margin_m, &r.projected_m) > 0;
            }
            const cv::Mat_<float>& projected = r.range_corrected ? r.projected_m : r.distance_m;
            nodes::ProjectToBeams(projected, r.classes, graph_->geometry[i], graph_->beams, po,
                                  &r.beam_range_m);
            if (s.options.temporal.UsesPixelSupport()) {
              nodes::KeepSupportedPixels(r.classes, s.options.temporal.pixel_support,
                                         &r.supported_classes);
              nodes::ProjectToBeams(projected, r.supported_classes, graph_->geometry[i],
                                    graph_->beams, po, &r.supported_beam_range_m);
            }
          });
        }
        r.source_failed = !s.frame_ok[i];
        if (!s.frame_ok[i]) {
          // No frame is never free space: the camera's whole sector is blocked (SPEC §8).
          std::copy(graph_->blocked[i].begin(), graph_->blocked[i].end(), r.beam_range_m.begin());
        }
        return t;
      });
      gr.camera_order[i] = std::make_unique<flow::sequencer_node<Tick>>(
          g, [](const Tick& t) { return static_cast<size_t>(t.seq); });
      gr.confirmers[i] = nodes::BeamConfirmer(config.laser.beams);
      // Stateful: one cycle at a time, in cycle order (the sequencer), so that the temporal
      // filter's output does not depend on threads or scheduling.
      gr.confirm[i] = std::make_unique<StepNode>(g, flow::serial, [this, i, t_confirm](Tick t) {
        TsanAcquire(&graph_built);
        CycleSlot& s = *t.slot;
        HandOff hand_off(CameraChain(s, i), &graph_->confirm[i]);
        Timed timed(t_confirm, t.slot);
        CameraResult& r = s.results[i];
        try {
          graph_->confirmers[i].Process(
              s.options.temporal, r.source_failed, &r.beam_range_m,
              s.options.temporal.UsesPixelSupport() ? &r.supported_beam_range_m : nullptr);
        } catch (const std::exception& e) {
          // Unfiltered beams are the thesis's memoryless output: safe to pass on.
          graph_->step_failures.fetch_add(1, std::memory_order_relaxed);
          LogOnce(&graph_->logged_step_failure, std::string("confirm failed: ") + e.what());
        }
        return t;
      });
    }

    NodeClock* t_laser = gr.Clock("acquire " + config.laser.name);
    gr.acquire_laser = std::make_unique<StepNode>(g, flow::serial, [this, t_laser](Tick t) {
      TsanAcquire(&graph_built);
      CycleSlot& s = *t.slot;
      // Released after the step time is written (destroyed after `timed`).
      HandOff hand_off(LaserChain(s), &graph_->acquire_laser);
      Timed timed(t_laser, t.slot);
      bool ok = false;
      try {
        ok = sensors_.laser->Acquire(s.cycle, s.timing.laser_stamp_ns, &s.laser);
        if (sensors_.truth != nullptr) sensors_.truth->Fill(s.cycle, &s.truth);
      } catch (const std::exception& e) {
        LogOnce(&graph_->logged_laser_failure, std::string("laser failed: ") + e.what());
      }
      const nodes::ExpectedInput expected{s.cycle,
                                          config_.laser.beams,
                                          1,
                                          s.timing.laser_stamp_ns,
                                          s.timing.laser_stamp_ns,
                                          chain_.period_s()};
      nodes::InputFault fault = nodes::InputFault::kMissing;
      uint64_t hash = 0;
      if (ok) {
        fault =
            nodes::CheckScan(s.laser, expected, graph_->laser_history, config_.engine.input, &hash);
      }
      if (fault == nodes::InputFault::kMissing || fault == nodes::InputFault::kWrongSize) {
        graph_->acquire_failures.fetch_add(1, std::memory_order_relaxed);
      }
      fault = nodes::UpdateHistory(fault, s.laser.cycle, s.laser.stamp_ns, hash,
                                   config_.engine.input, &graph_->laser_history);
      graph_->CountFault(fault, "", config_.laser.name);
      s.laser_fault = fault;
      ok = fault == nodes::InputFault::kOk;
      if (!ok) {
        // NaN beams are reported blocked by the merge, never free.
        s.laser.cycle = s.cycle;
        s.laser.stamp_ns = s.timing.laser_stamp_ns;
        s.laser.angle_min_rad = static_cast<float>(config_.laser.first_angle_rad);
        s.laser.angle_increment_rad = static_cast<float>(config_.laser.angle_step_rad);
        s.laser.range_max_m = static_cast<float>(config_.laser.max_range_m);
        s.laser.ranges_m.assign(config_.laser.beams, kNaN);
      }
      s.laser_ok = ok;
      return t;
    });

    auto key = [](const Tick& t) { return t.seq; };
    gr.join = std::make_unique<JoinNode>(g, key, key, key);

    NodeClock* t_merge = gr.Clock("merge");
    gr.merge = std::make_unique<flow::function_node<JoinNode::output_type, Tick>>(
        g, flow::unlimited, [this, t_merge](const JoinNode::output_type& in) {
          TsanAcquire(&graph_built);
          Tick t = std::get<0>(in);
          CycleSlot& s = *t.slot;
          // The join hands on all three chains of the cycle.
          for (int c = 0; c < kCameraCount; ++c) TsanAcquire(CameraChain(s, c));
          TsanAcquire(LaserChain(s));
          HandOff hand_off(MergedChain(s));
          Timed timed(t_merge, t.slot);  // destroyed first: the step time is written before
          const std::array<const CameraResult*, kCameraCount> cams = {&s.results[0], &s.results[1]};
          try {
            nodes::MergeScan(s.laser, cams, s.options.merge, &s.scan);
          } catch (const std::exception& e) {
            // Nothing trustworthy left for this cycle: every beam blocked, never free.
            graph_->step_failures.fetch_add(1, std::memory_order_relaxed);
            LogOnce(&graph_->logged_step_failure, std::string("merge failed: ") + e.what());
            std::fill(s.scan.range_m.begin(), s.scan.range_m.end(),
                      static_cast<float>(s.options.merge.laser_blocked_range_m));
            std::fill(s.scan.source.begin(), s.scan.source.end(), BeamSource::kLaser);
            std::fill(s.scan.degraded.begin(), s.scan.degraded.end(), uint8_t{1});
            s.scan.degraded_any = true;
          }
          return t;
        });
    gr.order = std::make_unique<flow::sequencer_node<Tick>>(
        g, [](const Tick& t) { return static_cast<size_t>(t.seq); });

    NodeClock* t_deliver = gr.Clock("deliver");
    // Every clock before this one times a per-cycle step (CycleSlot::step_ns).
    if (t_deliver->index != kStepTimeCount) {
      throw std::logic_error("engine: " + std::to_string(t_deliver->index) +
                             " timed steps, kStepTimeCount says " + std::to_string(kStepTimeCount));
    }
    gr.deliver = std::make_unique<flow::function_node<Tick, flow::continue_msg>>(
        g, flow::serial, [this, t_deliver](Tick t) {
          TsanAcquire(&graph_built);
          {
            Timed timed(t_deliver);
            CycleSlot& s = *t.slot;
            HandOff hand_off(MergedChain(s), &graph_->deliver);  // after the sequencer
            s.out_wall_ns = SteadyNowNs();
            const int64_t first_exposure = std::min(s.timing.camera[0].exposure_start_ns,
                                                    s.timing.camera[1].exposure_start_ns);
            const int64_t sensor_ns = s.timing.complete_ns() - first_exposure;
            const int64_t latency_ns = (s.out_wall_ns - s.due_wall_ns) + sensor_ns;
            s.latency_s = latency_ns * 1e-9;
            // The speed governor: how fast the robot may go given the worst recent reaction
            // time, and whether every source is in.
            Graph& gr = *graph_;
            const int64_t p99_ns = gr.recent_latency->Record(latency_ns);
            if (p99_ns > gr.worst_reaction_p99_ns.load(std::memory_order_relaxed)) {
              gr.worst_reaction_p99_ns.store(p99_ns, std::memory_order_relaxed);
            }
            s.scan.reaction_time_s = chain_.period_s() + p99_ns * 1e-9;
            int cameras_out = 0;
            for (bool ok : s.frame_ok) cameras_out += ok ? 0 : 1;
            s.scan.sources_out = cameras_out + (s.laser_ok ? 0 : 1);
            s.scan.degraded_any = s.scan.degraded_any || s.scan.sources_out > 0;
            s.scan.max_speed_mps = nodes::GovernedSpeed(
                nodes::MaxSafeSpeed(s.scan.reaction_time_s, s.options.speed.detection_distance_m,
                                    s.options.speed.deceleration_mps2),
                cameras_out, kCameraCount, !s.laser_ok, config_.engine.degraded_speed_factor);
            if (s.scan.degraded_any) gr.degraded_scans.fetch_add(1, std::memory_order_relaxed);
            if (s.scan.max_speed_mps == 0.0) gr.stop_scans.fetch_add(1, std::memory_order_relaxed);
            if (s.scan.max_speed_mps < gr.lowest_speed_mps.load(std::memory_order_relaxed)) {
              gr.lowest_speed_mps.store(s.scan.max_speed_mps, std::memory_order_relaxed);
            }
            latency_.Record(latency_ns);
            engine_latency_.Record(s.out_wall_ns - s.post_wall_ns);
            for (ScanSink* sink : sinks_) sink->Consume(s);
            float nearest = kInf;
            for (float r : s.scan.range_m) nearest = std::min(nearest, r);
            live_.nearest_m.store(nearest, std::memory_order_relaxed);
            live_.last_latency_ns.store(latency_ns, std::memory_order_relaxed);
            live_.max_speed_mps.store(static_cast<float>(s.scan.max_speed_mps),
                                      std::memory_order_relaxed);
            live_.cycles.fetch_add(1, std::memory_order_relaxed);
          }
          ReleaseSlot(t.slot);
          TsanRelease(graph_.get());  // before wait_for_all() returns
          return flow::continue_msg();
        });

    // The diagram.
    for (int i = 0; i < kCameraCount; ++i) {
      flow::make_edge(*gr.trigger, *gr.acquire[i]);
      flow::make_edge(*gr.acquire[i], *gr.uncertainty[i]);
      flow::make_edge(*gr.uncertainty[i], *gr.smooth[i]);
      flow::make_edge(*gr.smooth[i], *gr.classify[i]);
      flow::make_edge(*gr.classify[i], *gr.project[i]);
      flow::make_edge(*gr.project[i], *gr.camera_order[i]);
      flow::make_edge(*gr.camera_order[i], *gr.confirm[i]);
    }
    flow::make_edge(*gr.trigger, *gr.acquire_laser);
    flow::make_edge(*gr.confirm[0], flow::input_port<0>(*gr.join));
    flow::make_edge(*gr.confirm[1], flow::input_port<1>(*gr.join));
    flow::make_edge(*gr.acquire_laser, flow::input_port<2>(*gr.join));
    flow::make_edge(*gr.join, *gr.merge);
    flow::make_edge(*gr.merge, *gr.order);
    flow::make_edge(*gr.order, *gr.deliver);
  });
  pending_.resize(config.engine.pending_depth);
  // One clock thread for the engine's life, so that a Run() allocates nothing.
  clock_ = std::thread([this] { ClockThread(); });
  TsanRelease(&graph_built);
}

template <typename Step>
void Engine::Guard(CycleSlot& slot, int camera, Step&& step) {
  // No exception escapes a node body: a failed step makes the frame unusable, and an unusable
  // frame blocks the camera's sector downstream.
  try {
    step();
  } catch (const std::exception& e) {
    slot.frame_ok[camera] = false;
    graph_->step_failures.fetch_add(1, std::memory_order_relaxed);
    LogOnce(&graph_->logged_step_failure,
            "processing " + config_.cameras[camera].name + " failed: " + e.what());
  }
}

Engine::~Engine() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  clock_wake_.notify_one();
  if (clock_.joinable()) clock_.join();
  if (graph_ && graph_->g) {
    graph_->arena.execute([&] { graph_->g->wait_for_all(); });
    TsanAcquire(graph_.get());
  }
}

void Engine::AddSink(ScanSink* sink) { sinks_.push_back(sink); }

std::string Engine::CheckOptionsLocked(const ProcessingOptions& options) const {
  if (std::string problem = options.Validate(); !problem.empty()) return "processing: " + problem;
  for (int i = 0; i < kCameraCount; ++i) {
    if (nodes::NeedsFloorModel(options.floor_method[i]) && !current_floor_[i]) {
      return "camera " + config_.cameras[i].name + ": floor method '" +
             nodes::FloorMethodName(options.floor_method[i]) +
             "' needs a floor model (floor_calibration.file, made by tofguard calibrate-floor)";
    }
  }
  return "";
}

std::string Engine::MakeCalibratedFloor(int camera, const nodes::FloorModel& model,
                                        std::shared_ptr<const CalibratedFloor>* out) const {
  const CameraConfig& cam = config_.cameras[camera];
  const std::string mismatch = model.key.Mismatch(nodes::FloorModelKey::Of(cam));
  if (!mismatch.empty()) {
    return "floor model for camera " + cam.name + " does not fit: " + mismatch;
  }
  if (model.range_m.rows != cam.intrinsics.height || model.range_m.cols != cam.intrinsics.width) {
    return "floor model for camera " + cam.name + ": image size differs from its key";
  }
  if (!model.log_amplitude.empty() && model.log_amplitude.size() != model.range_m.size()) {
    return "floor model for camera " + cam.name + ": amplitude image size differs from its key";
  }
  *out = std::make_shared<CalibratedFloor>(
      CalibratedFloor::Of(model, graph_->geometry[camera].floor_range_m));
  return "";
}

std::string Engine::SetProcessingOptions(const ProcessingOptions& options) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::string problem = CheckOptionsLocked(options); !problem.empty()) return problem;
  current_options_ = options;
  return "";
}

std::string Engine::SetFloorModel(int camera, const nodes::FloorModel& model) {
  if (camera < 0 || camera >= kCameraCount) return "no camera " + std::to_string(camera);
  std::shared_ptr<const CalibratedFloor> floor;
  if (std::string problem = MakeCalibratedFloor(camera, model, &floor); !problem.empty()) {
    return problem;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  current_floor_[camera] = std::move(floor);
  return "";
}

bool Engine::has_floor_model(int camera) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return camera >= 0 && camera < kCameraCount && current_floor_[camera] != nullptr;
}

float Engine::floor_amplitude_slope(int camera) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (camera < 0 || camera >= kCameraCount || current_floor_[camera] == nullptr) return 0.0f;
  return current_floor_[camera]->model.amplitude_slope_m;
}

ProcessingOptions Engine::processing_options() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_options_;
}

CycleSlot* Engine::AcquireSlotLocked() {
  if (free_slots_.empty()) return nullptr;
  CycleSlot* slot = free_slots_.back();
  free_slots_.pop_back();
  ++in_flight_;
  counters_.max_in_flight_seen = std::max(counters_.max_in_flight_seen, in_flight_);
  slot->options = current_options_;
  slot->floor = current_floor_;
  return slot;
}

void Engine::ReleaseSlot(CycleSlot* slot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    free_slots_.push_back(slot);
    --in_flight_;
    ++counters_.cycles;
  }
  slot_freed_.notify_one();
}

void Engine::Post(uint64_t cycle, int64_t due_wall_ns, bool last_of_run, CycleSlot* slot) {
  slot->seq = next_seq_++;
  slot->cycle = cycle;
  slot->last_of_run = last_of_run;  // slots are reused: set for every cycle
  // The timing the inputs were taken with; the wall-clock pacing stays by cycle (a replay does
  // not wait out the live run's gaps).
  slot->timing = chain_.Timing(sensors_.cycle_map ? sensors_.cycle_map->SensorCycle(cycle) : cycle);
  slot->due_wall_ns = due_wall_ns;
  slot->post_wall_ns = SteadyNowNs();
  // The broadcast hands the slot to the three chains.
  for (int c = 0; c < kCameraCount; ++c) TsanRelease(CameraChain(*slot, c));
  TsanRelease(LaserChain(*slot));
  graph_->trigger->try_put(Tick{slot->seq, slot});
}

void Engine::ClockThread() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    clock_wake_.wait(lock, [this] { return stop_ || requested_cycles_ > 0; });
    if (stop_) return;
    const uint64_t count = requested_cycles_;
    requested_cycles_ = 0;
    ClockLoop(count, lock);
    lock.unlock();
    TsanRelease(graph_.get());  // before wait_for_all() returns
    graph_->g->release_wait();  // matches the reserve_wait in Run()
    lock.lock();
  }
}

void Engine::ClockLoop(uint64_t count, std::unique_lock<std::mutex>& lock) {
  uint64_t end = next_cycle_ + count;
  // Cycles whose data is complete but that wait for a token, oldest first, in a fixed ring so
  // that overload never grows memory.
  const int depth = config_.engine.pending_depth;
  int pending_head = 0;
  int pending_size = 0;
  auto pending_at = [&](int k) -> PendingCycle& { return pending_[(pending_head + k) % depth]; };

  while (next_cycle_ < end || pending_size > 0) {
    if (stop_requested_.load(std::memory_order_relaxed)) end = std::min(end, next_cycle_);
    // Hand waiting cycles to free tokens.
    while (pending_size > 0) {
      CycleSlot* slot = AcquireSlotLocked();
      if (slot == nullptr) break;
      const PendingCycle waiting = pending_at(0);
      pending_head = (pending_head + 1) % depth;
      --pending_size;
      lock.unlock();
      Post(waiting.cycle, waiting.due_wall_ns, waiting.cycle + 1 == end, slot);
      lock.lock();
    }
    if (next_cycle_ >= end) {
      if (pending_size > 0) slot_freed_.wait(lock);
      continue;
    }
    int64_t due_wall_ns = 0;
    if (settings_.realtime) {
      due_wall_ns = run_start_wall_ns_ + chain_.Timing(next_cycle_).complete_ns();
      const int64_t now = SteadyNowNs();
      if (now < due_wall_ns) {
        // Sleep until the cycle's data is complete, or a token frees up for a waiting cycle.
        slot_freed_.wait_for(lock, std::chrono::nanoseconds(due_wall_ns - now));
        continue;
      }
      if (pending_size == depth) {
        // Overload: the oldest waiting cycle gives way to the newest.
        pending_head = (pending_head + 1) % depth;
        --pending_size;
        ++counters_.dropped;
        live_.dropped.fetch_add(1, std::memory_order_relaxed);
      }
    } else {
      if (pending_size == depth) {
        slot_freed_.wait(lock);  // fast mode: back-pressure, never drop
        continue;
      }
      due_wall_ns = SteadyNowNs();
    }
    pending_at(pending_size) = {next_cycle_, due_wall_ns};
    ++pending_size;
    ++next_cycle_;
  }
}

void Engine::Run(uint64_t count) {
  Graph& gr = *graph_;
  const int64_t wall_start = SteadyNowNs();
  gr.g->reserve_wait();  // released by the clock thread when it has posted every cycle
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The sensor clock's origin on the wall clock: the next cycle starts now.
    run_start_wall_ns_ = wall_start - chain_.Timing(next_cycle_).start_ns;
    requested_cycles_ = count;
  }
  if (count == 0) {
    gr.g->release_wait();
  } else {
    clock_wake_.notify_one();
  }
  gr.arena.execute([&] { gr.g->wait_for_all(); });
  TsanAcquire(graph_.get());
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.wall_s += (SteadyNowNs() - wall_start) * 1e-9;
}

void Engine::ResetStats() {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_ = RunStats();
  latency_.Reset();
  engine_latency_.Reset();
  for (auto& clock : graph_->clocks) clock->histogram.Reset();
  graph_->acquire_failures.store(0);
  graph_->step_failures.store(0);
  graph_->overlapped_frames.store(0);
  for (auto& f : graph_->floor_fallbacks) f.store(0);
  for (auto& f : graph_->input_faults) f.store(0);
  graph_->degraded_scans.store(0);
  graph_->stop_scans.store(0);
  graph_->worst_reaction_p99_ns.store(0);
  graph_->lowest_speed_mps.store(std::numeric_limits<double>::infinity());
  graph_->recent_latency->Reset();
}

std::vector<std::string> Engine::StepNames() const {
  std::vector<std::string> names;
  for (int k = 0; k < kStepTimeCount; ++k) names.push_back(graph_->clocks[k]->name);
  return names;
}

RunStats Engine::Stats() const {
  RunStats s;
  ProcessingOptions o;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s = counters_;
    o = current_options_;
  }
  s.acquire_failures = graph_->acquire_failures.load();
  for (const auto& camera : deadline_cameras_) {
    if (camera) s.acquire_timeouts += camera->timeouts() + camera->refused_busy();
  }
  if (deadline_laser_)
    s.acquire_timeouts += deadline_laser_->timeouts() + deadline_laser_->refused_busy();
  s.step_failures = graph_->step_failures.load();
  s.overlapped_frames = graph_->overlapped_frames.load();
  for (int i = 0; i < kCameraCount; ++i) s.floor_fallbacks[i] = graph_->floor_fallbacks[i].load();
  s.rate_hz = s.wall_s > 0.0 ? s.cycles / s.wall_s : 0.0;
  s.latency = latency_.Summary();
  for (int k = 0; k < nodes::kInputFaultCount; ++k) s.input_faults[k] = graph_->input_faults[k];
  s.degraded_scans = graph_->degraded_scans.load();
  s.stop_scans = graph_->stop_scans.load();
  s.reaction_time_s = chain_.period_s() + graph_->worst_reaction_p99_ns.load() * 1e-9;
  s.reaction_speed_mps = nodes::MaxSafeSpeed(s.reaction_time_s, o.speed.detection_distance_m,
                                             o.speed.deceleration_mps2);
  const double lowest = graph_->lowest_speed_mps.load();
  s.max_speed_mps = std::isfinite(lowest) ? lowest : 0.0;
  s.engine_latency = engine_latency_.Summary();
  for (const auto& clock : graph_->clocks) {
    s.nodes.push_back({clock->name, clock->histogram.Summary()});
  }
  return s;
}

}  // namespace tofguard::engine
