#include "engine/graph.h"

#include <cmath>
#include <exception>
#include <span>
#include <stdexcept>

#include "engine/steps.h"

namespace tofguard::engine {

namespace {

// What every node body does around its step: TSan's view of the hand-off along the cycle's
// chain (and on a serial node, from its previous body), and the step's time.
template <typename Chain, typename Step>
auto Body(NodeClock* clock, Chain chain, const void* serial_node, Step step) {
  return [clock, chain, serial_node, step](Tick t) {
    TsanAcquire(&graph_built);
    CycleSlot& s = *t.slot;
    HandOff hand_off(chain(s), serial_node);  // released after the step time is written
    Timed timed(clock, t.slot);
    step(s);
    return t;
  };
}

}  // namespace

SensorThread::SensorThread(int capacity, std::function<Tick(Tick)> body)
    : body_(std::move(body)), queue_(capacity), thread_([this] { Loop(); }) {}

SensorThread::~SensorThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void SensorThread::Submit(Tick tick, Gateway& gateway) {
  gateway.reserve_wait();  // the graph is not idle until the cycle is put back
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (size_ == static_cast<int>(queue_.size())) {
      throw std::logic_error("engine: more cycles queued for a sensor than there are tokens");
    }
    queue_[(head_ + size_) % queue_.size()] = tick;
    ++size_;
    gateway_ = &gateway;
  }
  wake_.notify_one();
}

void SensorThread::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || size_ > 0; });
    if (size_ == 0) return;  // stopping, nothing left
    const Tick tick = queue_[head_];
    head_ = (head_ + 1) % static_cast<int>(queue_.size());
    --size_;
    Gateway* gateway = gateway_;
    lock.unlock();
    gateway->try_put(body_(tick));
    gateway->release_wait();
    lock.lock();
  }
}

void Engine::BuildGraph() {
  Graph& gr = *graph_;
  gr.g = std::make_unique<flow::graph>();
  flow::graph& g = *gr.g;
  gr.trigger = std::make_unique<flow::broadcast_node<Tick>>(g);
  auto by_seq = [](const Tick& t) { return static_cast<size_t>(t.seq); };
  // Real time: an acquire node whose body runs on a sensor thread of its own.
  auto async_acquire = [&](std::function<Tick(Tick)> body) {
    gr.sensor_threads.push_back(
        std::make_unique<SensorThread>(config_.engine.max_in_flight, std::move(body)));
    SensorThread* thread = gr.sensor_threads.back().get();
    return std::make_unique<AcquireNode>(
        g, flow::serial, [thread](const Tick& t, AcquireNode::gateway_type& gateway) {
          thread->Submit(t, gateway);
        });
  };

  // The clocks are made in CycleSlot::step_ns order: per camera its six steps, then the laser
  // and the merge.
  const int cameras = static_cast<int>(config_.cameras.size());
  for (int i = 0; i < cameras; ++i) {
    const std::string& cam = config_.cameras[i].name;
    auto chain = [i](const CycleSlot& s) { return CameraChain(s, i); };
    // The camera is a device: one acquisition at a time.
    auto acquire = Body(gr.Clock("acquire " + cam), chain, &gr.acquire[i],
                        [this, i](CycleSlot& s) { AcquireCamera(s, i); });
    if (settings_.realtime) {
      gr.acquire_async[i] = async_acquire(acquire);
    } else {
      gr.acquire[i] = std::make_unique<StepNode>(g, flow::serial, acquire);
    }
    // Stateless steps: any number of cycles at once.
    gr.uncertainty[i] =
        std::make_unique<StepNode>(g, flow::unlimited,
                                   Body(gr.Clock("uncertainty " + cam), chain, nullptr,
                                        [this, i](CycleSlot& s) { UncertaintyNode(s, i); }));
    gr.smooth[i] = std::make_unique<StepNode>(g, flow::unlimited,
                                              Body(gr.Clock("smooth " + cam), chain, nullptr,
                                                   [this, i](CycleSlot& s) { SmoothNode(s, i); }));
    gr.classify[i] =
        std::make_unique<StepNode>(g, flow::unlimited,
                                   Body(gr.Clock("classify " + cam), chain, nullptr,
                                        [this, i](CycleSlot& s) { ClassifyNode(s, i); }));
    gr.project[i] =
        std::make_unique<StepNode>(g, flow::unlimited,
                                   Body(gr.Clock("project " + cam), chain, nullptr,
                                        [this, i](CycleSlot& s) { ProjectNode(s, i); }));
    gr.camera_order[i] = std::make_unique<flow::sequencer_node<Tick>>(g, by_seq);
    gr.confirmers[i] = nodes::BeamConfirmer(config_.laser.beams);
    // Stateful: one cycle at a time, in cycle order (the sequencer), so that the temporal
    // filter's output does not depend on threads or scheduling.
    gr.confirm[i] =
        std::make_unique<StepNode>(g, flow::serial,
                                   Body(gr.Clock("confirm " + cam), chain, &gr.confirm[i],
                                        [this, i](CycleSlot& s) { ConfirmNode(s, i); }));
  }
  auto acquire_laser = Body(gr.Clock("acquire " + config_.laser.name), LaserChain,
                            &gr.acquire_laser, [this](CycleSlot& s) { AcquireLaser(s); });
  if (settings_.realtime) {
    gr.acquire_laser_async = async_acquire(acquire_laser);
  } else {
    gr.acquire_laser = std::make_unique<StepNode>(g, flow::serial, acquire_laser);
  }

  // The last chain of a cycle to arrive sees what the others wrote (acq_rel) and passes it on.
  gr.gate = std::make_unique<GateNode>(
      g, flow::unlimited, [](const Tick& t, GateNode::output_ports_type& out) {
        if (t.slot->chains_pending.n.fetch_sub(1, std::memory_order_acq_rel) == 1) {
          std::get<0>(out).try_put(t);
        }
      });
  NodeClock* t_merge = gr.Clock("merge");
  gr.merge = std::make_unique<StepNode>(g, flow::unlimited, [this, t_merge, cameras](Tick t) {
    TsanAcquire(&graph_built);
    CycleSlot& s = *t.slot;
    // The gate hands on every chain of the cycle.
    for (int c = 0; c < cameras; ++c) TsanAcquire(CameraChain(s, c));
    TsanAcquire(LaserChain(s));
    HandOff hand_off(MergedChain(s));
    Timed timed(t_merge, t.slot);  // destroyed first: the step time is written before
    MergeNode(s);
    return t;
  });
  gr.order = std::make_unique<flow::sequencer_node<Tick>>(g, by_seq);

  NodeClock* t_deliver = gr.Clock("deliver");
  // Every clock before this one times a per-cycle step (CycleSlot::step_ns).
  if (t_deliver->index != StepTimeCount(cameras)) {
    throw std::logic_error("engine: " + std::to_string(t_deliver->index) +
                           " timed steps, StepTimeCount says " +
                           std::to_string(StepTimeCount(cameras)));
  }
  gr.deliver = std::make_unique<flow::function_node<Tick, flow::continue_msg>>(
      g, flow::serial, [this, t_deliver](Tick t) {
        TsanAcquire(&graph_built);
        {
          Timed timed(t_deliver);
          HandOff hand_off(MergedChain(*t.slot), &graph_->deliver);  // after the sequencer
          DeliverNode(*t.slot);
        }
        ReleaseSlot(t.slot);
        TsanRelease(graph_.get());  // before wait_for_all() returns
        return flow::continue_msg();
      });

  // The diagram.
  for (int i = 0; i < cameras; ++i) {
    if (settings_.realtime) {
      flow::make_edge(*gr.trigger, *gr.acquire_async[i]);
      flow::make_edge(*gr.acquire_async[i], *gr.uncertainty[i]);
    } else {
      flow::make_edge(*gr.trigger, *gr.acquire[i]);
      flow::make_edge(*gr.acquire[i], *gr.uncertainty[i]);
    }
    flow::make_edge(*gr.uncertainty[i], *gr.smooth[i]);
    flow::make_edge(*gr.smooth[i], *gr.classify[i]);
    flow::make_edge(*gr.classify[i], *gr.project[i]);
    flow::make_edge(*gr.project[i], *gr.camera_order[i]);
    flow::make_edge(*gr.camera_order[i], *gr.confirm[i]);
    flow::make_edge(*gr.confirm[i], *gr.gate);
  }
  if (settings_.realtime) {
    flow::make_edge(*gr.trigger, *gr.acquire_laser_async);
    flow::make_edge(*gr.acquire_laser_async, *gr.gate);
  } else {
    flow::make_edge(*gr.trigger, *gr.acquire_laser);
    flow::make_edge(*gr.acquire_laser, *gr.gate);
  }
  flow::make_edge(flow::output_port<0>(*gr.gate), *gr.merge);
  flow::make_edge(*gr.merge, *gr.order);
  flow::make_edge(*gr.order, *gr.deliver);
}

void Engine::AcquireCamera(CycleSlot& s, int i) {
  Graph& gr = *graph_;
  TofFrame& frame = s.frames[i];
  bool delivered = false;
  try {
    delivered = sensors_.cameras[i]->Acquire(s.cycle, s.timing.camera[i], &frame);
  } catch (const std::exception& e) {
    LogOnce(&gr.logged_camera_failure,
            "camera " + config_.cameras[i].name + " failed: " + e.what());
  }
  // Boundary checks (docs/safety.md): a refused frame is a missing one.
  const CameraIntrinsics& in = config_.cameras[i].intrinsics;
  const hw::ExposureTiming& timing = s.timing.camera[i];
  const nodes::ExpectedInput expected{s.cycle,
                                      in.width,
                                      in.height,
                                      timing.exposure_start_ns,
                                      timing.exposure_end_ns,
                                      chain_.period_s(),
                                      sensors_.clock != nullptr,
                                      sensors_.cameras[i]->timeout_s()};
  const nodes::InputFault fault =
      CheckCameraInput(delivered, frame, expected, config_.engine.input, &gr.camera_history[i]);
  if (fault == nodes::InputFault::kMissing || fault == nodes::InputFault::kWrongSize) {
    gr.acquire_failures.fetch_add(1, std::memory_order_relaxed);
  }
  if (delivered && (frame.flags & kFrameExposureOverlap)) {
    gr.overlapped_frames.fetch_add(1, std::memory_order_relaxed);
  }
  gr.CountFault(fault, static_cast<int>(i), "camera ", config_.cameras[i].name);
  s.frame_fault[i] = fault;
  s.frame_ok[i] = fault == nodes::InputFault::kOk;
}

void Engine::UncertaintyNode(CycleSlot& s, int i) {
  if (!s.frame_ok[i]) return;
  Guard(s, i, [&] {
    Reliability(s.frames[i], graph_->cameras[i].unambiguous_m, s.options, &s.results[i]);
  });
}

void Engine::SmoothNode(CycleSlot& s, int i) {
  if (!s.frame_ok[i]) return;
  Guard(s, i,
        [&] { Smooth(s.frames[i], s.options, s.floor[i].get(), &s.preprocess[i], &s.results[i]); });
}

void Engine::ClassifyNode(CycleSlot& s, int i) {
  CameraResult& r = s.results[i];
  r.cycle = s.cycle;
  if (s.frame_ok[i]) {
    Guard(s, i, [&] {
      // The sampler's stream: the same cycle and camera draw the same samples on any thread,
      // so runs stay deterministic.
      const uint64_t stream = s.cycle * 16 + static_cast<uint64_t>(i);
      const nodes::FloorOutcome outcome = Classify(
          s.options, s.options.floor_method[i], s.floor[i].get(), graph_->cameras[i].geometry,
          config_.cameras[i].min_object_height_m, stream, &s.ransac_scratch[i], &r);
      s.floor_fit[i] = outcome.fit;
      if (outcome.fell_back) graph_->floor_fallbacks[i].fetch_add(1, std::memory_order_relaxed);
    });
  }
  if (!s.frame_ok[i]) ClearClasses(&r);
}

void Engine::ProjectNode(CycleSlot& s, int i) {
  CameraResult& r = s.results[i];
  r.range_corrected = false;
  if (s.frame_ok[i]) {
    Guard(s, i, [&] {
      Project(s.frames[i], s.options, s.floor[i].get(), graph_->cameras[i].geometry, graph_->beams,
              &s.hidden_scratch[i], &r);
    });
  }
  r.source_failed = !s.frame_ok[i];
  if (!s.frame_ok[i]) BlockSector(graph_->cameras[i].blocked_m, &r);
}

void Engine::ConfirmNode(CycleSlot& s, int i) {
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
}

void Engine::AcquireLaser(CycleSlot& s) {
  Graph& gr = *graph_;
  bool delivered = false;
  try {
    delivered = sensors_.laser->Acquire(s.cycle, s.timing.laser_stamp_ns, &s.laser);
    if (sensors_.truth != nullptr) sensors_.truth->Fill(s.cycle, &s.truth);
    s.odometry = OdometryPose{};
    if (sensors_.odometry != nullptr &&
        sensors_.odometry->Read(s.cycle, s.timing.laser_stamp_ns, &s.odometry)) {
      // Too old to move the memory by: as missing.
      const double age_s = (s.timing.laser_stamp_ns - s.odometry.stamp_ns) * 1e-9;
      const double limit_s = sensors_.odometry->timeout_s() > 0.0 ? sensors_.odometry->timeout_s()
                                                                  : config_.engine.input.max_age_s;
      if (!(std::abs(age_s) <= limit_s)) s.odometry.valid = false;
    } else {
      s.odometry.valid = false;
    }
  } catch (const std::exception& e) {
    LogOnce(&gr.logged_laser_failure, std::string("laser failed: ") + e.what());
  }
  const nodes::ExpectedInput expected{s.cycle,
                                      config_.laser.beams,
                                      1,
                                      s.timing.laser_stamp_ns,
                                      s.timing.laser_stamp_ns,
                                      chain_.period_s(),
                                      sensors_.clock != nullptr,
                                      sensors_.laser->timeout_s()};
  const nodes::InputFault fault =
      CheckLaserInput(delivered, s.laser, expected, config_.engine.input, &gr.laser_history);
  if (fault == nodes::InputFault::kMissing || fault == nodes::InputFault::kWrongSize) {
    gr.acquire_failures.fetch_add(1, std::memory_order_relaxed);
  }
  gr.CountFault(fault, kMaxCameras, "", config_.laser.name);
  s.laser_fault = fault;
  s.laser_ok = fault == nodes::InputFault::kOk;
  // NaN beams are reported blocked by the merge, never free.
  if (!s.laser_ok) BlankLaserScan(config_.laser, s.cycle, s.timing.laser_stamp_ns, &s.laser);
}

void Engine::MergeNode(CycleSlot& s) {
  std::array<const CameraResult*, kMaxCameras> cameras{};
  const int n = s.camera_count();
  for (int c = 0; c < n; ++c) cameras[c] = &s.results[c];
  if (const std::string failure =
          MergeCycle(s.laser, std::span(cameras.data(), n), s.options.merge, &s.scan);
      !failure.empty()) {
    graph_->step_failures.fetch_add(1, std::memory_order_relaxed);
    LogOnce(&graph_->logged_step_failure, "merge failed: " + failure);
  }
}

void Engine::DeliverNode(CycleSlot& s) {
  Graph& gr = *graph_;
  s.out_wall_ns = SteadyNowNs();
  int64_t first_exposure = s.timing.camera[0].exposure_start_ns;
  for (int c = 1; c < s.timing.cameras; ++c) {
    first_exposure = std::min(first_exposure, s.timing.camera[c].exposure_start_ns);
  }
  const int64_t sensor_ns = s.timing.complete_ns() - first_exposure;
  int64_t latency_ns = (s.out_wall_ns - s.due_wall_ns) + sensor_ns;
  if (settings_.modeled_processing_s >= 0.0) {
    latency_ns = sensor_ns + static_cast<int64_t>(settings_.modeled_processing_s * 1e9);
  }
  if (sensors_.clock != nullptr) {
    // Real devices: from the oldest input used, by its own stamp (none used: the cycle's time).
    int64_t oldest = s.laser_ok ? s.laser.stamp_ns : s.timing.start_ns;
    for (int c = 0; c < s.camera_count(); ++c) {
      if (s.frame_ok[c]) oldest = std::min(oldest, s.frames[c].exposure_start_ns);
    }
    latency_ns = std::max<int64_t>(0, sensors_.clock->NowNs() - oldest);
  }
  s.latency_s = latency_ns * 1e-9;
  // The speed governor: how fast the robot may go given the worst recent reaction time, and
  // whether every source is in.
  const int64_t p99_ns = gr.recent_latency->Record(latency_ns);
  if (p99_ns > gr.worst_reaction_p99_ns.load(std::memory_order_relaxed)) {
    gr.worst_reaction_p99_ns.store(p99_ns, std::memory_order_relaxed);
  }
  s.memory = gr.memory.Update(s.options.memory, s.odometry,
                              std::span(s.frame_ok.data(), s.camera_count()), &s.scan);
  Govern(std::span(s.frame_ok.data(), s.camera_count()), s.laser_ok, chain_.period_s(),
         s.options.temporal.confirm_cycles, p99_ns, s.options.speed,
         config_.engine.degraded_speed_factor, &s.scan);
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
  live_.max_speed_mps.store(static_cast<float>(s.scan.max_speed_mps), std::memory_order_relaxed);
  for (int c = 0; c < s.camera_count(); ++c) {
    live_.out[c].store(!s.frame_ok[c], std::memory_order_relaxed);
    live_.fault[c].store(static_cast<uint8_t>(s.frame_fault[c]), std::memory_order_relaxed);
  }
  live_.out[kMaxCameras].store(!s.laser_ok, std::memory_order_relaxed);
  live_.fault[kMaxCameras].store(static_cast<uint8_t>(s.laser_fault), std::memory_order_relaxed);
  live_.cycles.fetch_add(1, std::memory_order_relaxed);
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

}  // namespace tofguard::engine
