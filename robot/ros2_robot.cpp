#include "robot/ros2_robot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

#include "core/yaml_reader.h"
#include "engine/steps.h"
#include "nodes/input_check.h"

namespace tofguard::robot {

namespace {

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

Ros2Robot::Ros2Robot(engine::RobotConfig* config) {
  const hw::Ros2Options& r = config->ros2;
  const hw::ros2::StampPolicy stamps{&clock_, config->engine.input.max_age_s,
                                     config->engine.input.stamp_tolerance_s};
  try {
    participant_ = std::make_unique<hw::ros2::Participant>(r.domain_id, r.dds_config);
    for (size_t i = 0; i < config->cameras.size(); ++i) {
      cameras_.push_back(std::make_unique<hw::ros2::Ros2Camera>(
          *participant_, config->cameras[i], r.CameraTopics(i, config->cameras[i].name), stamps));
    }
    laser_ = std::make_unique<hw::ros2::Ros2Laser>(*participant_, config->laser, r.laser,
                                                   r.laser_frame_id, stamps, r.laser_timeout_s);
    if (!r.odometry.topic.empty()) {
      odometry_ = std::make_unique<hw::ros2::Ros2Odometry>(
          *participant_, r.odometry, r.odometry_frame_id, stamps, r.odometry_timeout_s);
    }
  } catch (const std::exception& e) {
    throw ConfigError(config->source + ": ros2: " + e.what());
  }
  // The cameras and the laser are awaited together: each gets the whole timeout.
  for (size_t i = 0; i < cameras_.size(); ++i) {
    if (std::string problem = cameras_[i]->Connect(r.connect_timeout_s); !problem.empty()) {
      throw ConfigError(config->source + ": ros2: " + problem);
    }
    config->cameras[i].intrinsics = cameras_[i]->config().intrinsics;
  }
  if (std::string problem = laser_->Connect(r.connect_timeout_s); !problem.empty()) {
    throw ConfigError(config->source + ": ros2: " + problem);
  }
  const LaserConfig& geometry = laser_->config();
  config->laser.first_angle_rad = geometry.first_angle_rad;
  config->laser.angle_step_rad = geometry.angle_step_rad;
  config->laser.beams = geometry.beams;
  config->laser.max_range_m = geometry.max_range_m;
  if (std::string problem = config->Validate(); !problem.empty()) {
    throw ConfigError(config->source +
                      ": with the sensors' CameraInfo and scan geometry: " + problem);
  }
}

Ros2Robot::~Ros2Robot() = default;

engine::Sensors Ros2Robot::sensors() const {
  engine::Sensors s;
  for (const auto& c : cameras_) s.cameras.push_back(c.get());
  s.laser = laser_.get();
  s.odometry = odometry_.get();  // null without an odometry topic: the memory stays idle
  s.clock = &clock_;
  return s;
}

// --- the sink -------------------------------------------------------------------------------

Ros2Sink::Ros2Sink(const hw::ros2::Participant& participant, const engine::RobotConfig& config,
                   const Ros2Robot* robot, const engine::LiveStatus* live)
    : config_(config), robot_(robot), live_(live), outputs_(participant, config.ros2) {
  size_t pixels = 0;
  for (const CameraConfig& c : config.cameras) {
    geometry_.push_back(ComputePixelGeometry(c.intrinsics, c.mount));
    pixels += static_cast<size_t>(c.intrinsics.width) * c.intrinsics.height;
  }
  cloud_.reserve(pixels);  // every pixel a point at most: no allocation per cycle
  // Every range the merge reports is >= 0 (blocked placeholders are >= 0.01 m) and at most the
  // laser's range; a ToF obstacle is nearer than the laser's maximum.
  range_min_m_ = 0.0f;
  range_max_m_ = static_cast<float>(config.laser.max_range_m);
  entries_.reserve(config.cameras.size() + 2);
}

Ros2Sink::~Ros2Sink() = default;

void ClassifiedPoints(const LaserConfig& laser, std::span<const PixelGeometry> geometry,
                      double max_height_m, std::span<const bool> frame_ok,
                      std::span<const CameraResult> results,
                      std::vector<hw::ros2::CloudPoint>* out) {
  out->clear();
  const Eigen::Vector3d laser_origin = laser.mount.Translation();
  const double yaw = laser.mount.yaw_rad;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  for (size_t c = 0; c < results.size() && c < geometry.size() && c < frame_ok.size(); ++c) {
    if (!frame_ok[c]) continue;
    const CameraResult& r = results[c];
    const cv::Mat_<float>& d = r.range_corrected ? r.projected_m : r.distance_m;
    const PixelGeometry& g = geometry[c];
    if (r.classes.rows != g.height || r.classes.cols != g.width || d.size() != r.classes.size()) {
      continue;
    }
    for (int v = 0; v < g.height; ++v) {
      const uint8_t* cls = r.classes[v];
      for (int u = 0; u < g.width; ++u) {
        const auto k = static_cast<PixelClass>(cls[u]);
        if (k != PixelClass::kObstacle && k != PixelClass::kNegative) continue;
        const cv::Vec3f& ray = g.ray(v, u);
        // A drop is reported at the floor point its pixel expected (the drop's edge).
        const double range = k == PixelClass::kObstacle ? d(v, u) : g.floor_range_m(v, u);
        if (!std::isfinite(range)) continue;
        const Eigen::Vector3d p = g.origin_m + range * Eigen::Vector3d(ray[0], ray[1], ray[2]);
        if (p.z() > max_height_m) continue;
        const Eigen::Vector3d q = p - laser_origin;
        hw::ros2::CloudPoint point;
        point.x = static_cast<float>(cy * q.x() + sy * q.y());
        point.y = static_cast<float>(-sy * q.x() + cy * q.y());
        point.z = static_cast<float>(q.z());
        point.pixel_class = cls[u];
        point.camera = static_cast<uint8_t>(c);
        out->push_back(point);
      }
    }
  }
}

void Ros2Sink::AddPoints(const engine::CycleSlot& slot) {
  ClassifiedPoints(config_.laser, geometry_, slot.options.projection.max_height_m,
                   std::span(slot.frame_ok.data(), slot.camera_count()), slot.results, &cloud_);
}

void Ros2Sink::Consume(const engine::CycleSlot& slot) {
  const VirtualScan& scan = slot.scan;
  const std::string& frame = config_.ros2.laser_frame_id;
  const int64_t stamp = scan.stamp_ns;
  try {
    if (robot_ != nullptr && robot_->odometry() != nullptr) odometry_ = robot_->odometry()->Poll();
    outputs_.PublishScan(scan, stamp, frame, range_min_m_, range_max_m_,
                         static_cast<float>(1.0 / config_.rate_hz));
    if (outputs_.has_points()) {
      AddPoints(slot);
      outputs_.PublishPoints(cloud_, stamp, frame);
    }
    outputs_.PublishSpeedLimit(scan.max_speed_mps, stamp, frame);
    const int64_t now = hw::SystemClock().NowNs();
    if (now >= next_diagnostics_ns_) {
      PublishDiagnostics(slot, now);
      // On the period's grid, so that the rate does not drift by a cycle's lateness each time;
      // after a stall, from now.
      const auto period = static_cast<int64_t>(config_.ros2.diagnostics_period_s * 1e9);
      next_diagnostics_ns_ =
          next_diagnostics_ns_ + period > now ? next_diagnostics_ns_ + period : now + period;
    }
    ++published_;
  } catch (const std::exception& e) {
    // A write the middleware refused loses this cycle's messages, not the run.
    std::fprintf(stderr, "tofguard: ros2: %s\n", e.what());
  }
}

void Ros2Sink::PublishDiagnostics(const engine::CycleSlot& slot, int64_t now_ns) {
  using hw::ros2::DiagnosticEntry;
  using hw::ros2::DiagnosticLevel;
  entries_.clear();
  const double dt = last_diagnostics_ns_ > 0 ? (now_ns - last_diagnostics_ns_) * 1e-9 : 0.0;
  size_t source_index = 0;
  auto source = [&](const std::string& name, const std::string& topic, nodes::InputFault fault,
                    const hw::ros2::SourceCounters* counters) {
    DiagnosticEntry e;
    e.name = "tofguard: " + name;
    e.hardware_id = topic;
    // The reason the network's messages were refused since the last diagnostics (the most
    // counted), which is why the engine saw no fresh input.
    const char* refused_since = nullptr;
    SourceSnapshot now_counts;
    if (counters != nullptr) {
      if (last_counts_.size() <= source_index) last_counts_.resize(source_index + 1);
      const SourceSnapshot& before = last_counts_[source_index];
      now_counts.received = counters->received.load();
      uint64_t most = 0;
      for (int k = 0; k < hw::ros2::kRefusalCount; ++k) {
        now_counts.refused[k] = counters->refused[k].load();
        if (now_counts.refused[k] - before.refused[k] > most) {
          most = now_counts.refused[k] - before.refused[k];
          refused_since = hw::ros2::RefusalName(static_cast<hw::ros2::Refusal>(k));
        }
      }
    }
    const bool no_fresh_input =
        fault == nodes::InputFault::kMissing || fault == nodes::InputFault::kStale;
    if (no_fresh_input && refused_since != nullptr) {
      e.level = DiagnosticLevel::kError;
      e.message = std::string("refused: ") + refused_since;
    } else if (fault == nodes::InputFault::kOk) {
      e.level = DiagnosticLevel::kOk;
      e.message = "ok";
    } else if (fault == nodes::InputFault::kRecovering) {
      e.level = DiagnosticLevel::kWarn;
      e.message = "recovering";
    } else if (fault == nodes::InputFault::kMissing) {
      e.level = DiagnosticLevel::kStale;
      e.message = "missing";
    } else if (fault == nodes::InputFault::kStale) {
      e.level = DiagnosticLevel::kStale;
      e.message = "stale";
    } else {
      e.level = DiagnosticLevel::kError;
      e.message = std::string("refused: ") + nodes::InputFaultName(fault);
    }
    if (counters != nullptr) {
      const SourceSnapshot& before = last_counts_[source_index];
      e.values.emplace_back(
          "received_hz",
          dt > 0.0 ? Format("%.2f", static_cast<double>(now_counts.received - before.received) / dt)
                   : "none");
      last_counts_[source_index] = now_counts;
      e.values.emplace_back("received", std::to_string(now_counts.received));
      e.values.emplace_back("superseded", std::to_string(counters->superseded.load()));
      for (int k = 0; k < hw::ros2::kRefusalCount; ++k) {
        e.values.emplace_back(
            std::string("refused_") + hw::ros2::RefusalName(static_cast<hw::ros2::Refusal>(k)),
            std::to_string(now_counts.refused[k]));
      }
      const int64_t last = counters->last_stamp_ns.load();
      e.values.emplace_back("age_s", last > 0 ? Format("%.3f", (now_ns - last) * 1e-9) : "none");
    }
    entries_.push_back(std::move(e));
    ++source_index;
  };
  for (int c = 0; c < slot.camera_count(); ++c) {
    const auto* cam = robot_ != nullptr ? robot_->cameras()[c].get() : nullptr;
    source("camera " + config_.cameras[c].name,
           hw::DdsTopicName(config_.ros2.CameraTopics(c, config_.cameras[c].name).depth),
           slot.frame_fault[c], cam != nullptr ? &cam->counters() : nullptr);
  }
  source("laser", hw::DdsTopicName(config_.ros2.laser.topic), slot.laser_fault,
         robot_ != nullptr ? &robot_->laser().counters() : nullptr);
  if (robot_ != nullptr && robot_->odometry() != nullptr) {
    // Not used by the scan yet: ok while fresh, stale (a warning, not a stop) otherwise.
    const bool fresh =
        odometry_.valid && (now_ns - odometry_.stamp_ns) * 1e-9 <= robot_->odometry()->max_age_s();
    source("odometry", hw::DdsTopicName(config_.ros2.odometry.topic),
           fresh ? nodes::InputFault::kOk
                 : (odometry_.valid ? nodes::InputFault::kStale : nodes::InputFault::kMissing),
           &robot_->odometry()->counters());
  }

  DiagnosticEntry engine;
  engine.name = "tofguard: engine";
  engine.hardware_id = "tofguard";
  const bool stop = slot.scan.max_speed_mps <= 0.0;
  engine.level = stop ? DiagnosticLevel::kError
                      : (slot.scan.degraded_any ? DiagnosticLevel::kWarn : DiagnosticLevel::kOk);
  engine.message = stop ? "stop: sources out" : (slot.scan.degraded_any ? "degraded" : "ok");
  const uint64_t cycles = live_ != nullptr ? live_->cycles.load() : published_;
  engine.values.emplace_back(
      "rate_hz", dt > 0.0 ? Format("%.2f", (cycles - cycles_at_last_diagnostics_) / dt) : "none");
  engine.values.emplace_back("cycles", std::to_string(cycles));
  engine.values.emplace_back("dropped",
                             std::to_string(live_ != nullptr ? live_->dropped.load() : 0));
  // The governor's reaction time less its period terms is the recent latency p99.
  const double periods_s =
      engine::ReactionTime(1.0 / config_.rate_hz, slot.options.temporal.confirm_cycles, 0);
  engine.values.emplace_back("latency_p99_s",
                             Format("%.4f", slot.scan.reaction_time_s - periods_s));
  engine.values.emplace_back("max_speed_mps", Format("%.3f", slot.scan.max_speed_mps));
  engine.values.emplace_back("sources_out", std::to_string(slot.scan.sources_out));
  // The cycle these values are of (its scan's and SpeedLimit's stamp); the array's own stamp
  // is the time of the report.
  engine.values.emplace_back("scan_stamp_ns", std::to_string(slot.scan.stamp_ns));
  entries_.push_back(std::move(engine));
  cycles_at_last_diagnostics_ = cycles;
  last_diagnostics_ns_ = now_ns;
  outputs_.PublishDiagnostics(entries_, now_ns);
}

}  // namespace tofguard::robot
