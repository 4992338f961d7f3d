#include "engine/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "core/yaml_reader.h"
#include "engine/graph.h"
#include "nodes/floor_calibration.h"
#include "nodes/speed_governor.h"

namespace tofguard::engine {

Engine::Engine(const RobotConfig& config, const Sensors& sensors, const RunSettings& settings,
               const FloorModels* floor_models)
    : config_(config),
      sensors_(sensors),
      settings_(settings),
      chain_(config.trigger, config.rate_hz, IntegrationTimes(config)),
      clock_(&chain_, settings.realtime, config.engine.pending_depth, settings.first_cycle) {
  const int cameras = static_cast<int>(config.cameras.size());
  if (const std::string problem = config.processing.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": processing: " + problem);
  }
  if (const std::string problem = config.trigger.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": trigger: " + problem);
  }
  if (const std::string problem = config.engine.Validate(); !problem.empty()) {
    throw ConfigError(config.source + ": " + problem);
  }
  if (sensors.cameras.size() != config.cameras.size()) {
    throw ConfigError("engine: " + std::to_string(sensors.cameras.size()) + " cameras for the " +
                      std::to_string(cameras) + " of " + config.source);
  }
  for (const hw::TofCamera* camera : sensors.cameras) {
    if (camera == nullptr) throw ConfigError("engine: a camera is missing");
  }
  if (sensors.laser == nullptr) throw ConfigError("engine: the laser is missing");
  // Configure the devices as a driver would before the first trigger.
  for (int i = 0; i < cameras; ++i) {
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
    for (int i = 0; i < cameras; ++i) {
      deadline_cameras_.push_back(
          std::make_unique<hw::DeadlineCamera>(sensors.cameras[i], timeout_s));
      sensors_.cameras[i] = deadline_cameras_[i].get();
    }
    deadline_laser_ = std::make_unique<hw::DeadlineLaser>(sensors.laser, timeout_s);
    sensors_.laser = deadline_laser_.get();
  }
  settings_.threads = ResolveThreads(settings.threads);
  // In real time the acquisitions wait for their devices on sensor threads of their own
  // (engine/graph.h), so that the `threads` workers are all for processing.
  graph_ = std::make_unique<Graph>(settings_.threads, cameras);
  Graph& gr = *graph_;
  gr.beams = nodes::BeamGeometry::FromLaser(config.laser);
  for (int i = 0; i < cameras; ++i) {
    gr.cameras[i] = MakeCameraSetup(config.cameras[i], gr.beams);
  }
  gr.memory = nodes::ObstacleMemory(config.laser, config.cameras, config.footprint);
  current_floor_.resize(cameras);
  gr.recent_latency = std::make_unique<RecentP99>(config.engine.reaction_window_cycles);
  if (floor_models != nullptr) {
    if (floor_models->size() != config.cameras.size()) {
      throw ConfigError("engine: " + std::to_string(floor_models->size()) + " floor models for " +
                        std::to_string(cameras) + " cameras");
    }
    for (int i = 0; i < cameras; ++i) {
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
    auto slot = std::make_unique<CycleSlot>(cameras);
    for (int c = 0; c < cameras; ++c) {
      const CameraIntrinsics& in = config.cameras[c].intrinsics;
      slot->frames[c].distance_m.create(in.height, in.width);
      slot->frames[c].amplitude.create(in.height, in.width);
      slot->frames[c].intensity.create(in.height, in.width);
      slot->results[c].sensor_id = c;
      slot->results[c].distance_m.create(in.height, in.width);
      slot->results[c].corrected_m.create(in.height, in.width);
      slot->results[c].projected_m.create(in.height, in.width);
      slot->preprocess[c].corrected_raw_m.create(in.height, in.width);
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
    scan.remembered.assign(config.laser.beams, 0);
    free_slots_.push_back(slot.get());
    slots_.push_back(std::move(slot));
  }
  current_options_ = config.processing;

  gr.arena.execute([&] { BuildGraph(); });
  // One clock thread for the engine's life, so that a Run() allocates nothing.
  clock_thread_ = std::thread([this] { ClockThread(); });
  TsanRelease(&graph_built);
}

Engine::~Engine() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  clock_wake_.notify_one();
  if (clock_thread_.joinable()) clock_thread_.join();
  if (graph_ && graph_->g) {
    graph_->arena.execute([&] { graph_->g->wait_for_all(); });
    TsanAcquire(graph_.get());
  }
}

void Engine::AddSink(ScanSink* sink) { sinks_.push_back(sink); }

std::string Engine::CheckOptionsLocked(const ProcessingOptions& options) const {
  if (std::string problem = options.Validate(); !problem.empty()) return "processing: " + problem;
  if (options.floor_method.size() != config_.cameras.size()) {
    return "processing.floor.method has " + std::to_string(options.floor_method.size()) +
           " entries for " + std::to_string(config_.cameras.size()) + " cameras";
  }
  for (size_t i = 0; i < config_.cameras.size(); ++i) {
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
      CalibratedFloor::Of(model, graph_->cameras[camera].geometry.floor_range_m));
  return "";
}

std::string Engine::SetProcessingOptions(const ProcessingOptions& options) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::string problem = CheckOptionsLocked(options); !problem.empty()) return problem;
  current_options_ = options;
  return "";
}

std::string Engine::SetFloorModel(int camera, const nodes::FloorModel& model) {
  if (camera < 0 || camera >= static_cast<int>(current_floor_.size())) {
    return "no camera " + std::to_string(camera);
  }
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
  return camera >= 0 && camera < static_cast<int>(current_floor_.size()) &&
         current_floor_[camera] != nullptr;
}

std::optional<FloorModels> Engine::floor_models() const {
  std::lock_guard<std::mutex> lock(mutex_);
  FloorModels models;
  for (const auto& floor : current_floor_) {
    if (floor == nullptr) return std::nullopt;
    models.push_back(floor->model);
  }
  return models;
}

float Engine::floor_amplitude_slope(int camera) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (camera < 0 || camera >= static_cast<int>(current_floor_.size()) ||
      current_floor_[camera] == nullptr) {
    return 0.0f;
  }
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
  if (sensors_.clock != nullptr) {
    // Real devices: the cycle's time on their clock, against which their stamps are judged.
    const int64_t now = sensors_.clock->NowNs();
    slot->timing.start_ns = now;
    slot->timing.laser_stamp_ns = now;
    for (int c = 0; c < slot->timing.cameras; ++c) {
      slot->timing.camera[c] = hw::ExposureTiming{now, now, now, now, false, {}};
    }
  }
  slot->due_wall_ns = due_wall_ns;
  slot->post_wall_ns = SteadyNowNs();
  // The broadcast hands the slot to the chains, the gate counts them back.
  slot->chains_pending.n.store(slot->camera_count() + 1, std::memory_order_relaxed);
  for (int c = 0; c < slot->camera_count(); ++c) TsanRelease(CameraChain(*slot, c));
  TsanRelease(LaserChain(*slot));
  graph_->trigger->try_put(Tick{slot->seq, slot});
}

void Engine::ClockThread() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    clock_wake_.wait(lock, [this] { return stop_ || requested_cycles_ > 0; });
    if (stop_) return;
    requested_cycles_ = 0;
    ClockLoop(lock);
    lock.unlock();
    TsanRelease(graph_.get());  // before wait_for_all() returns
    graph_->g->release_wait();  // matches the reserve_wait in Run()
    lock.lock();
  }
}

void Engine::ClockLoop(std::unique_lock<std::mutex>& lock) {
  while (true) {
    const ClockAction action = clock_.Next(SteadyNowNs(), !free_slots_.empty(),
                                           stop_requested_.load(std::memory_order_relaxed));
    switch (action.kind) {
      case ClockAction::kPost: {
        CycleSlot* slot = AcquireSlotLocked();
        lock.unlock();
        Post(action.cycle, action.due_wall_ns, action.last_of_run, slot);
        lock.lock();
        break;
      }
      case ClockAction::kWaitUntil:
        // Until the cycle's data is complete, or a token frees up for a waiting cycle.
        slot_freed_.wait_for(lock, std::chrono::nanoseconds(action.until_ns - SteadyNowNs()));
        break;
      case ClockAction::kWaitForToken:
        slot_freed_.wait(lock);
        break;
      case ClockAction::kDropped:
        ++counters_.dropped;
        live_.dropped.fetch_add(1, std::memory_order_relaxed);
        break;
      case ClockAction::kDone:
        return;
    }
  }
}

void Engine::Run(uint64_t count) {
  Graph& gr = *graph_;
  const int64_t wall_start = SteadyNowNs();
  gr.g->reserve_wait();  // released by the clock thread when it has posted every cycle
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The sensor clock's origin on the wall clock: the next cycle starts now.
    clock_.BeginRun(count, wall_start);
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
  const int steps = StepTimeCount(static_cast<int>(config_.cameras.size()));
  for (int k = 0; k < steps; ++k) names.push_back(graph_->clocks[k]->name);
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
  s.floor_fallbacks.clear();
  for (const auto& f : graph_->floor_fallbacks) s.floor_fallbacks.push_back(f.load());
  s.rate_hz = s.wall_s > 0.0 ? s.cycles / s.wall_s : 0.0;
  s.latency = latency_.Summary();
  for (int k = 0; k < nodes::kInputFaultCount; ++k) s.input_faults[k] = graph_->input_faults[k];
  s.degraded_scans = graph_->degraded_scans.load();
  s.stop_scans = graph_->stop_scans.load();
  s.reaction_time_s = ReactionTime(chain_.period_s(), o.temporal.confirm_cycles,
                                   graph_->worst_reaction_p99_ns.load());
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
