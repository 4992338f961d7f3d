#include "robot/ros2_monitor_stream.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <thread>
#include <unordered_map>

#include "core/yaml_reader.h"
#include "robot/config_file.h"
#include "robot/ros2_robot.h"

namespace tofguard::robot {

namespace {

using hw::ros2::ImageMessage;
using hw::ros2::MessageReader;
using hw::ros2::MessageType;
using hw::ros2::MessageWriter;
using hw::ros2::ScanMessage;
using hw::ros2::StatusMessage;

// Images and scans: sensor data, the newest few. The config: late joiners get the last one.
const hw::Ros2Qos kDataQos{hw::Ros2Qos::Reliability::kBestEffort,
                           hw::Ros2Qos::Durability::kVolatile, 4};
const hw::Ros2Qos kConfigQos{hw::Ros2Qos::Reliability::kReliable,
                             hw::Ros2Qos::Durability::kTransientLocal, 1};
constexpr size_t kCyclesKept = 8;  // per topic on the monitor's side

// The cycle's figures as the status message's key=value pairs, and back. Numbers are written
// to round-trip exactly (%.17g for doubles, %.9g for floats). Written over the pairs of the last
// message, so that a publish allocates nothing once the strings have their sizes; Done() drops
// what this message did not write.
class Fields {
 public:
  explicit Fields(std::vector<std::pair<std::string, std::string>>* out) : out_(out) {}
  void Add(std::string_view key, std::string_view value) {
    if (n_ < out_->size()) {
      (*out_)[n_].first.assign(key);
      (*out_)[n_].second.assign(value);
    } else {
      out_->emplace_back(key, value);
    }
    ++n_;
  }
  void Int(std::string_view key, int64_t v) { Add(key, Number(v)); }
  void Uint(std::string_view key, uint64_t v) { Add(key, Number(v)); }
  void Double(std::string_view key, double v) {
    std::snprintf(number_, sizeof number_, "%.17g", v);
    Add(key, number_);
  }
  void Float(std::string_view key, float v) {
    std::snprintf(number_, sizeof number_, "%.9g", static_cast<double>(v));
    Add(key, number_);
  }
  void Done() { out_->resize(n_); }

 private:
  template <typename T>
  std::string_view Number(T v) {
    const auto end = std::to_chars(number_, number_ + sizeof number_, v).ptr;
    return std::string_view(number_, static_cast<size_t>(end - number_));
  }

  std::vector<std::pair<std::string, std::string>>* out_;
  size_t n_ = 0;
  char number_[40];
};

}  // namespace

class StatusFields {
 public:
  explicit StatusFields(const std::vector<std::pair<std::string, std::string>>& values) {
    for (const auto& [k, v] : values) map_[k] = v;
  }
  bool Has(const std::string& key) const { return map_.count(key) > 0; }
  std::string Text(const std::string& key) const {
    const auto it = map_.find(key);
    return it == map_.end() ? std::string() : it->second;
  }
  int64_t Int(const std::string& key) const {
    const std::string t = Text(key);
    return t.empty() ? 0 : std::strtoll(t.c_str(), nullptr, 10);
  }
  uint64_t Uint(const std::string& key) const {
    const std::string t = Text(key);
    return t.empty() ? 0 : std::strtoull(t.c_str(), nullptr, 10);
  }
  double Double(const std::string& key) const {
    const std::string t = Text(key);
    return t.empty() ? 0.0 : std::strtod(t.c_str(), nullptr);
  }

 private:
  std::unordered_map<std::string, std::string> map_;
};

namespace {

// "what.i.field" without an allocation: the publisher writes some 50 such keys a cycle.
struct Key {
  char text[64];
  operator std::string_view() const { return text; }
  operator std::string() const { return text; }
};

Key Indexed(const char* what, size_t i, const char* field) {
  Key k;
  std::snprintf(k.text, sizeof k.text, "%s.%zu.%s", what, i, field);
  return k;
}

// The step camera c's images were sent with (CycleSnapshot::image_step): 1 when not given.
int64_t ImageStepOf(const StatusFields& f, int c) {
  const std::string key = Indexed("camera", c, "image_step");
  return f.Has(key) ? f.Int(key) : 1;
}

// Per beam one character: the BeamSource, degraded and remembered as bits.
char BeamCode(const VirtualScan& s, size_t i) {
  int code = i < s.source.size() ? static_cast<int>(s.source[i]) & 7 : 0;
  if (i < s.degraded.size() && s.degraded[i] != 0) code |= 8;
  if (i < s.remembered.size() && s.remembered[i] != 0) code |= 16;
  return static_cast<char>('0' + code);
}

// *m as a scan of `ranges` with the virtual scan's geometry, its buffers reused.
ScanMessage& ScanOf(int64_t stamp_ns, const std::string& frame_id, const VirtualScan& geometry,
                    const std::vector<float>& ranges, ScanMessage* m) {
  m->stamp_ns = stamp_ns;
  m->frame_id = frame_id;
  m->angle_min_rad = geometry.angle_min_rad;
  m->angle_increment_rad = geometry.angle_increment_rad;
  m->range_max_m = geometry.range_max_m;
  m->ranges_m.assign(ranges.begin(), ranges.end());
  m->intensities.clear();
  return *m;
}

const char* const kCameraImages[] = {"depth",    "amplitude",   "intensity",
                                     "smoothed", "uncertainty", "classes"};
constexpr int kCameraImageCount = 6;

int64_t WallNow() { return SteadyNowNs(); }

}  // namespace

// --- the robot's side --------------------------------------------------------------------------

struct MonitorPublisher::Camera {
  Camera(const hw::ros2::Participant& p, const std::string& prefix, const std::string& name)
      : beams(p, MessageType::kScan, prefix + "/" + name + "/beams", kDataQos) {
    for (int k = 0; k < kCameraImageCount; ++k) {
      images.push_back(std::make_unique<MessageWriter>(
          p, MessageType::kImage, prefix + "/" + name + "/" + kCameraImages[k], kDataQos));
    }
  }
  std::vector<std::unique_ptr<MessageWriter>> images;
  MessageWriter beams;
  std::array<ImageMessage, kCameraImageCount> image_messages;
  ScanMessage beams_message;
};

MonitorPublisher::MonitorPublisher(const hw::ros2::Participant& participant,
                                   const engine::RobotConfig& config,
                                   const LatestSnapshotSink* sink, const engine::LiveStatus* live,
                                   std::vector<std::string> step_names)
    : config_(config),
      sink_(sink),
      live_(live),
      step_names_(std::move(step_names)),
      prefix_(hw::MonitorTopicPrefix(config.ros2.robot_name)),
      config_writer_(participant, MessageType::kString, prefix_ + "/robot_config", kConfigQos),
      scan_(participant, MessageType::kScan, prefix_ + "/scan", kDataQos),
      laser_(participant, MessageType::kScan, prefix_ + "/laser", kDataQos),
      tof_(participant, MessageType::kScan, prefix_ + "/tof", kDataQos),
      truth_(participant, MessageType::kScan, prefix_ + "/truth", kDataQos),
      status_(participant, MessageType::kStatus, prefix_ + "/status", kDataQos),
      points_(participant, MessageType::kPoints, prefix_ + "/points", kDataQos) {
  for (const CameraConfig& c : config.cameras) {
    cameras_.push_back(std::make_unique<Camera>(participant, prefix_, c.name));
    for (ImageMessage& m : cameras_.back()->image_messages) m.frame_id = c.name + "_optical_frame";
    full_geometry_.push_back(ComputePixelGeometry(c.intrinsics, c.mount));
  }
  for (const std::string& name : step_names_) step_keys_.push_back("step." + name);
  options_fields_ = ListOptions(config_.processing);
  seen_options_ = config_.processing;
  seen_fields_ = ListOptions(seen_options_);
  geometry_ = full_geometry_;
  geometry_step_.assign(geometry_.size(), 1);
  config_yaml_ = RobotConfigYaml(config_);
  config_writer_.Write(config_yaml_);
}

MonitorPublisher::~MonitorPublisher() = default;

bool MonitorPublisher::OptionsChanged(const engine::ProcessingOptions& options) {
  // A camera count of its own: lists of other lengths (rebuilt, which allocates; never while a
  // robot runs).
  if (options.floor_method.size() != seen_options_.floor_method.size()) {
    seen_options_ = options;
    seen_fields_ = ListOptions(seen_options_);
    return true;
  }
  seen_options_ = options;  // same sizes: copied in place
  if (seen_fields_.size() != options_fields_.size()) return true;
  for (size_t i = 0; i < seen_fields_.size(); ++i) {
    if (!seen_fields_[i].Equals(options_fields_[i])) return true;
  }
  return false;
}

void MonitorPublisher::View(const CycleSnapshot& s) {
  if (!s.valid) return;
  // The processing options in force changed (the operator applied others): the config again.
  // Compared field by field (no allocation); the YAML only when one differs.
  if (OptionsChanged(s.options)) {
    engine::RobotConfig now_config = config_;
    now_config.processing = s.options;
    if (std::string yaml = RobotConfigYaml(now_config); yaml != config_yaml_) {
      config_ = std::move(now_config);
      config_yaml_ = std::move(yaml);
      config_writer_.Write(config_yaml_);
    }
    options_fields_ = ListOptions(config_.processing);
  }
  const int64_t stamp = s.timing.start_ns;
  const std::string& laser_frame = config_.ros2.laser_frame_id;
  const int cameras = std::min<int>(s.camera_count(), static_cast<int>(cameras_.size()));
  for (int c = 0; c < cameras; ++c) {
    Camera& cam = *cameras_[c];
    if (const int step = s.image_step[c]; step != geometry_step_[c]) {
      const PixelGeometry& full = full_geometry_[c];
      PixelGeometry& g = geometry_[c];
      g = full;
      DecimateImage(full.ray, step, &g.ray);
      DecimateImage(full.azimuth_rad, step, &g.azimuth_rad);
      DecimateImage(full.floor_range_m, step, &g.floor_range_m);
      g.width = g.ray.cols;
      g.height = g.ray.rows;
      geometry_step_[c] = step;
    }
    const cv::Mat images[kCameraImageCount] = {s.frames[c].distance_m, s.frames[c].amplitude,
                                               s.frames[c].intensity,  s.results[c].distance_m,
                                               s.results[c].dl_m,      s.results[c].classes};
    for (int k = 0; k < kCameraImageCount; ++k) {
      if (images[k].empty()) continue;  // a camera that delivered nothing yet
      ImageMessage& m = cam.image_messages[k];
      m.stamp_ns = stamp;
      m.image = images[k].isContinuous() ? images[k] : images[k].clone();
      cam.images[k]->Write(m);
    }
    cam.beams.Write(
        ScanOf(stamp, laser_frame, s.scan, s.results[c].beam_range_m, &cam.beams_message));
  }
  ScanOf(stamp, laser_frame, s.scan, s.scan.range_m, &scan_message_);
  scan_message_.intensities.assign(s.scan.degraded.begin(), s.scan.degraded.end());
  scan_.Write(scan_message_);
  laser_.Write(ScanOf(stamp, laser_frame, s.scan, s.laser.ranges_m, &laser_message_));
  ScanOf(stamp, laser_frame, s.scan, s.scan.tof_range_m, &tof_message_);
  tof_message_.intensities.assign(s.scan.tof_sensor.begin(), s.scan.tof_sensor.end());
  tof_.Write(tof_message_);
  if (s.truth.valid) {
    truth_.Write(ScanOf(stamp, laser_frame, s.scan, s.truth.hazard_range_m, &truth_message_));
  }
  points_message_.stamp_ns = stamp;
  points_message_.frame_id = laser_frame;
  ClassifiedPoints(config_.laser, geometry_, s.options.projection.max_height_m,
                   std::span(s.frame_ok.data(), static_cast<size_t>(cameras)),
                   std::span(s.results.data(), static_cast<size_t>(cameras)),
                   &points_message_.points);
  points_.Write(points_message_);

  StatusMessage& m = status_message_;
  m.stamp_ns = stamp;
  m.name = "tofguard: cycle";
  const bool stop = s.scan.max_speed_mps <= 0.0;
  m.level = stop ? 2 : (s.scan.degraded_any ? 1 : 0);
  m.message = stop ? "STOP" : (s.scan.degraded_any ? "DEGRADED" : "ok");
  Fields f(&m.values);
  const int64_t now = WallNow();
  f.Uint("cycle", s.cycle);
  f.Int("cameras", cameras);
  f.Int("truth", s.truth.valid ? 1 : 0);
  f.Double("latency_s", s.latency_s);
  f.Double("cycle_rate_hz", s.cycle_rate_hz);
  f.Int("out_age_ns", now - s.out_wall_ns);
  f.Int("laser_ok", s.laser_ok ? 1 : 0);
  f.Uint("laser.cycle", s.laser.cycle);
  f.Int("laser.stamp_ns", s.laser.stamp_ns);
  f.Float("laser.angle_min_rad", s.laser.angle_min_rad);
  f.Float("laser.angle_increment_rad", s.laser.angle_increment_rad);
  f.Float("laser.range_max_m", s.laser.range_max_m);
  f.Int("timing.start_ns", s.timing.start_ns);
  f.Int("timing.laser_stamp_ns", s.timing.laser_stamp_ns);
  f.Int("timing.cameras", s.timing.cameras);
  for (int c = 0; c < s.timing.cameras && c < kMaxCameras; ++c) {
    const hw::ExposureTiming& t = s.timing.camera[c];
    f.Int(Indexed("timing", c, "trigger_ns"), t.trigger_ns);
    f.Int(Indexed("timing", c, "exposure_start_ns"), t.exposure_start_ns);
    f.Int(Indexed("timing", c, "exposure_end_ns"), t.exposure_end_ns);
    f.Int(Indexed("timing", c, "ready_ns"), t.ready_ns);
    f.Int(Indexed("timing", c, "overlap"), t.overlap ? 1 : 0);
  }
  f.Uint("scan.cycle", s.scan.cycle);
  f.Int("scan.stamp_ns", s.scan.stamp_ns);
  f.Double("scan.reaction_time_s", s.scan.reaction_time_s);
  f.Double("scan.max_speed_mps", s.scan.max_speed_mps);
  f.Int("scan.degraded_any", s.scan.degraded_any ? 1 : 0);
  f.Int("scan.sources_out", s.scan.sources_out);
  beam_codes_.resize(s.scan.range_m.size());
  for (size_t i = 0; i < beam_codes_.size(); ++i) beam_codes_[i] = BeamCode(s.scan, i);
  f.Add("scan.beams", beam_codes_);
  f.Int("scan.has_degraded", s.scan.degraded.empty() ? 0 : 1);
  f.Int("scan.has_remembered", s.scan.remembered.empty() ? 0 : 1);
  for (int c = 0; c < cameras; ++c) {
    const TofFrame& fr = s.frames[c];
    const CameraResult& r = s.results[c];
    f.Int(Indexed("camera", c, "frame_ok"), s.frame_ok[c] ? 1 : 0);
    f.Int(Indexed("camera", c, "sensor_id"), fr.sensor_id);
    f.Uint(Indexed("camera", c, "cycle"), fr.cycle);
    f.Int(Indexed("camera", c, "exposure_start_ns"), fr.exposure_start_ns);
    f.Double(Indexed("camera", c, "integration_s"), fr.integration_s);
    f.Uint(Indexed("camera", c, "flags"), fr.flags);
    f.Float(Indexed("camera", c, "frame_offset_m"), r.frame_offset_m);
    f.Int(Indexed("camera", c, "floor_fallback"), r.floor_fallback ? 1 : 0);
    f.Int(Indexed("camera", c, "source_failed"), r.source_failed ? 1 : 0);
    f.Int(Indexed("camera", c, "image_step"), s.image_step[c]);
    char counts[kPixelClassCount * 12];
    size_t used = 0;
    for (int k = 0; k < kPixelClassCount; ++k) {
      used += static_cast<size_t>(std::snprintf(counts + used, sizeof counts - used, "%s%d",
                                                k ? "," : "", r.class_count[k]));
    }
    f.Add(Indexed("camera", c, "class_count"), std::string_view(counts, used));
  }
  for (size_t j = 0; j < s.sources.size(); ++j) {
    const SourceHealth& h = s.sources[j];
    if (h.delivered == 0 && h.failed == 0) continue;  // unused entry
    f.Uint(Indexed("source", j, "delivered"), h.delivered);
    f.Uint(Indexed("source", j, "failed"), h.failed);
    f.Int(Indexed("source", j, "last_ok_age_ns"),
          h.last_ok_wall_ns == 0 ? -1 : now - h.last_ok_wall_ns);
    f.Int(Indexed("source", j, "last_ok_stamp_ns"), h.last_ok_stamp_ns);
    f.Int(Indexed("source", j, "expected_stamp_ns"), h.expected_stamp_ns);
    f.Double(Indexed("source", j, "rate_hz"), h.rate_hz);
    f.Int(Indexed("source", j, "used"), h.used ? 1 : 0);
    f.Int(Indexed("source", j, "fault"), static_cast<int>(h.fault));
    f.Add(Indexed("source", j, "fault_name"), nodes::InputFaultName(h.fault));
  }
  for (size_t k = 0; k < step_names_.size() && k < s.step_ns.size(); ++k) {
    f.Int(step_keys_[k], s.step_ns[k]);
  }
  if (sink_ != nullptr) {
    const TimingSummary l = sink_->latency();
    f.Uint("latency.count", l.count);
    f.Double("latency.mean_s", l.mean_s);
    f.Double("latency.p50_s", l.p50_s);
    f.Double("latency.p99_s", l.p99_s);
    f.Double("latency.max_s", l.max_s);
  }
  if (live_ != nullptr) f.Uint("engine_dropped", live_->dropped.load());
  f.Done();
  status_.Write(m);
  ++published_;
}

std::chrono::nanoseconds MonitorCopyInterval(double hz) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(0.9 / hz));
}

MonitorStream::MonitorStream(const engine::RobotConfig& config, engine::Engine* engine) {
  try {
    participant_ =
        std::make_unique<hw::ros2::Participant>(config.ros2.domain_id, config.ros2.dds_config);
    const double hz = config.ros2.monitor_rate_hz;
    sink_ = std::make_unique<LatestSnapshotSink>(0, MonitorCopyInterval(hz),
                                                 config.ros2.monitor_max_pixels);
    publisher_ = std::make_unique<MonitorPublisher>(*participant_, config, sink_.get(),
                                                    &engine->live(), engine->StepNames());
    engine->AddSink(sink_.get());
    thread_ = std::make_unique<SnapshotViewerThread>(sink_.get(), publisher_.get(), hz);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const ConfigError*>(&e) != nullptr) throw;
    throw ConfigError(std::string("ros2.monitor_rate_hz: the monitor stream: ") + e.what());
  }
}

MonitorStream::~MonitorStream() { thread_.reset(); }

uint64_t MonitorStream::published() const { return thread_ ? thread_->frames() : 0; }

namespace {

class StreamViewer final : public SnapshotViewer {
 public:
  explicit StreamViewer(const engine::RobotConfig& config)
      : participant_(config.ros2.domain_id, config.ros2.dds_config),
        publisher_(participant_, config, nullptr, nullptr, {}),
        subscriber_(config.ros2.domain_id, config.ros2.dds_config, config.ros2.robot_name, 5.0) {}
  void View(const CycleSnapshot& snapshot) override { publisher_.View(snapshot); }

 private:
  hw::ros2::Participant participant_;
  MonitorPublisher publisher_;
  RemoteRobot subscriber_;
};

}  // namespace

SnapshotViewerFactory MonitorStreamViewer() {
  return [](const engine::RobotConfig& config) -> std::unique_ptr<SnapshotViewer> {
    return std::make_unique<StreamViewer>(config);
  };
}

// --- the operator's side -----------------------------------------------------------------------

struct RemoteRobot::Camera {
  Camera(const hw::ros2::Participant& p, const std::string& prefix, const std::string& name)
      : beams(p, MessageType::kScan, prefix + "/" + name + "/beams", kDataQos) {
    for (int k = 0; k < kCameraImageCount; ++k) {
      images.push_back(std::make_unique<MessageReader>(
          p, MessageType::kImage, prefix + "/" + name + "/" + kCameraImages[k], kDataQos));
    }
  }
  std::vector<std::unique_ptr<MessageReader>> images;
  MessageReader beams;
  std::array<std::map<int64_t, ImageMessage>, kCameraImageCount> received;
  std::map<int64_t, ScanMessage> beams_received;
};

namespace {

template <typename M>
void Keep(std::map<int64_t, M>* kept, M&& m) {
  const int64_t stamp = m.stamp_ns;
  (*kept)[stamp] = std::move(m);
  while (kept->size() > kCyclesKept) kept->erase(kept->begin());
}

template <typename M>
void TakeInto(MessageReader* reader, std::map<int64_t, M>* kept, int64_t* last_wall_ns) {
  reader->Take(std::function<void(M &&)>([&](M&& m) {
    Keep(kept, std::move(m));
    *last_wall_ns = WallNow();
  }));
}

template <typename M>
void DropUpTo(std::map<int64_t, M>* kept, int64_t stamp) {
  kept->erase(kept->begin(), kept->upper_bound(stamp));
}

}  // namespace

RemoteRobot::RemoteRobot(int domain_id, const std::string& dds_config,
                         const std::string& robot_name, double timeout_s)
    : prefix_(hw::MonitorTopicPrefix(robot_name)),
      participant_([&] {
        try {
          return std::make_unique<hw::ros2::Participant>(domain_id, dds_config);
        } catch (const std::runtime_error& e) {
          throw ConfigError(std::string("--connect: ") + e.what());
        }
      }()),
      config_reader_(*participant_, MessageType::kString, prefix_ + "/robot_config", kConfigQos) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (config_yaml_.empty()) {
    TakeConfig();
    if (!config_yaml_.empty()) break;
    if (std::chrono::steady_clock::now() >= until) {
      char s[64];
      std::snprintf(s, sizeof s, "%.1f s", timeout_s);
      throw ConfigError("--connect: no robot published " + prefix_ +
                        "/robot_config on DDS domain " + std::to_string(domain_id) + " within " +
                        s +
                        " (is it running with ros2.monitor_rate_hz > 0, on this domain and "
                        "robot name?)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (const CameraConfig& c : config_.cameras) {
    cameras_.push_back(std::make_unique<Camera>(*participant_, prefix_, c.name));
  }
  scan_ = std::make_unique<MessageReader>(*participant_, MessageType::kScan, prefix_ + "/scan",
                                          kDataQos);
  laser_ = std::make_unique<MessageReader>(*participant_, MessageType::kScan, prefix_ + "/laser",
                                           kDataQos);
  tof_ = std::make_unique<MessageReader>(*participant_, MessageType::kScan, prefix_ + "/tof",
                                         kDataQos);
  truth_ = std::make_unique<MessageReader>(*participant_, MessageType::kScan, prefix_ + "/truth",
                                           kDataQos);
  status_ = std::make_unique<MessageReader>(*participant_, MessageType::kStatus,
                                            prefix_ + "/status", kDataQos);
  snapshot_.frames.resize(config_.cameras.size());
  snapshot_.results.resize(config_.cameras.size());
  snapshot_.options = config_.processing;
}

RemoteRobot::~RemoteRobot() = default;

void RemoteRobot::TakeConfig() {
  std::string newest;
  config_reader_.Take(std::function<void(std::string &&)>([&](std::string&& s) { newest = s; }));
  if (newest.empty() || newest == config_yaml_) return;
  if (config_yaml_.empty()) {
    config_ = ParseRobotConfig(newest, prefix_ + "/robot_config");  // the first: its errors say why
  } else {
    // Only the processing options change while a robot runs; the rest was read at the start. A
    // config that does not parse, or names other cameras, keeps the one in use.
    try {
      engine::RobotConfig parsed = ParseRobotConfig(newest, prefix_ + "/robot_config");
      if (parsed.processing.floor_method.size() != config_.cameras.size()) {
        ++refused_;
        return;
      }
      config_.processing = parsed.processing;
    } catch (const ConfigError&) {
      ++refused_;
      return;
    }
  }
  config_yaml_ = std::move(newest);
  last_message_wall_ns_ = WallNow();
}

const CycleSnapshot& RemoteRobot::Latest() {
  TakeConfig();
  for (auto& cam : cameras_) {
    for (int k = 0; k < kCameraImageCount; ++k) {
      TakeInto(cam->images[k].get(), &cam->received[k], &last_message_wall_ns_);
    }
    TakeInto(&cam->beams, &cam->beams_received, &last_message_wall_ns_);
  }
  TakeInto(scan_.get(), &scans_, &last_message_wall_ns_);
  TakeInto(laser_.get(), &lasers_, &last_message_wall_ns_);
  TakeInto(tof_.get(), &tofs_, &last_message_wall_ns_);
  TakeInto(truth_.get(), &truths_, &last_message_wall_ns_);
  TakeInto(status_.get(), &statuses_, &last_message_wall_ns_);
  // The newest cycle whose every message came; older statuses than it are given up.
  for (auto it = statuses_.rbegin(); it != statuses_.rend();) {
    const Assembly made = Assemble(it->second);
    if (made == Assembly::kIncomplete) {
      ++it;
      continue;
    }
    if (made == Assembly::kRefused) {  // counted once: its status goes
      ++refused_;
      it = std::make_reverse_iterator(statuses_.erase(std::next(it).base()));
      continue;
    }
    const int64_t stamp = it->first;
    const auto given_up =
        static_cast<uint64_t>(std::distance(statuses_.begin(), statuses_.upper_bound(stamp))) - 1;
    incomplete_ += given_up;
    DropUpTo(&statuses_, stamp);
    DropUpTo(&scans_, stamp);
    DropUpTo(&lasers_, stamp);
    DropUpTo(&tofs_, stamp);
    DropUpTo(&truths_, stamp);
    for (auto& cam : cameras_) {
      for (auto& r : cam->received) DropUpTo(&r, stamp);
      DropUpTo(&cam->beams_received, stamp);
    }
    break;
  }
  return snapshot_;
}

// What the dashboard indexes by must fit the robot: every per-beam array the laser's beams,
// every image its camera's size and type, every camera index one of the cameras.
bool RemoteRobot::WellFormed(int64_t stamp, const StatusFields& f, int cameras, bool truth) const {
  const auto beams = static_cast<size_t>(config_.laser.beams);
  const ScanMessage& tof = tofs_.at(stamp);
  if (scans_.at(stamp).ranges_m.size() != beams || lasers_.at(stamp).ranges_m.size() != beams ||
      tof.ranges_m.size() != beams || tof.intensities.size() != beams ||
      (truth && truths_.at(stamp).ranges_m.size() != beams)) {
    return false;
  }
  for (float sensor : tof.intensities) {
    if (!(sensor >= -1.0f && sensor < static_cast<float>(cameras))) return false;
  }
  const std::string codes = f.Text("scan.beams");
  if (codes.size() != beams) return false;
  for (char ch : codes) {
    const int code = ch - '0';
    if (code < 0 || code > 31 || CameraOf(static_cast<BeamSource>(code & 7)) >= cameras) {
      return false;
    }
  }
  for (int c = 0; c < cameras; ++c) {
    const Camera& cam = *cameras_[c];
    if (cam.beams_received.at(stamp).ranges_m.size() != beams) return false;
    const CameraIntrinsics& in = config_.cameras[c].intrinsics;
    const int64_t step = ImageStepOf(f, c);
    if (step < 1 || step > std::max(in.width, in.height)) return false;
    const int s = static_cast<int>(step);
    for (int k = 0; k < kCameraImageCount; ++k) {
      const auto it = cam.received[k].find(stamp);
      if (it == cam.received[k].end()) continue;
      const cv::Mat& m = it->second.image;
      if (m.cols != (in.width + s - 1) / s || m.rows != (in.height + s - 1) / s ||
          m.type() != (k == kCameraImageCount - 1 ? CV_8UC1 : CV_32FC1)) {
        return false;
      }
    }
    const int64_t id = f.Int(Indexed("camera", c, "sensor_id"));
    if (id < -1 || id >= kMaxCameras) return false;
  }
  for (size_t j = 0; j < kMaxCameras + 1; ++j) {
    const int64_t fault = f.Int(Indexed("source", j, "fault"));
    if (fault < 0 || fault >= nodes::kInputFaultCount) return false;
  }
  const int64_t timing_cameras = f.Int("timing.cameras");
  return timing_cameras >= 0 && timing_cameras <= kMaxCameras;
}

RemoteRobot::Assembly RemoteRobot::Assemble(const StatusMessage& status) {
  const int64_t stamp = status.stamp_ns;
  const StatusFields f(status.values);
  const int cameras = static_cast<int>(f.Int("cameras"));
  const bool truth = f.Int("truth") != 0;
  if (cameras != static_cast<int>(cameras_.size())) return Assembly::kRefused;
  if (!scans_.count(stamp) || !lasers_.count(stamp) || !tofs_.count(stamp) ||
      (truth && !truths_.count(stamp))) {
    return Assembly::kIncomplete;
  }
  for (int c = 0; c < cameras; ++c) {
    const Camera& cam = *cameras_[c];
    if (!cam.beams_received.count(stamp)) return Assembly::kIncomplete;
    // A camera that has delivered nothing yet sends no images (the first cycles of a run).
    for (int k = 0; k < kCameraImageCount; ++k) {
      if (!cam.received[k].count(stamp) && f.Int(Indexed("camera", c, "frame_ok")) != 0) {
        return Assembly::kIncomplete;
      }
    }
  }
  if (!WellFormed(stamp, f, cameras, truth)) return Assembly::kRefused;
  CycleSnapshot& s = snapshot_;
  s.valid = true;
  ++s.seq;
  s.cycle = f.Uint("cycle");
  s.options = config_.processing;
  s.latency_s = f.Double("latency_s");
  s.cycle_rate_hz = f.Double("cycle_rate_hz");
  const int64_t now = WallNow();
  s.out_wall_ns = now - f.Int("out_age_ns");
  s.laser_ok = f.Int("laser_ok") != 0;
  s.timing = hw::CycleTiming{};
  s.timing.start_ns = f.Int("timing.start_ns");
  s.timing.laser_stamp_ns = f.Int("timing.laser_stamp_ns");
  s.timing.cameras = static_cast<int>(std::clamp<int64_t>(f.Int("timing.cameras"), 0, kMaxCameras));
  for (int c = 0; c < s.timing.cameras; ++c) {
    hw::ExposureTiming& t = s.timing.camera[c];
    t.trigger_ns = f.Int(Indexed("timing", c, "trigger_ns"));
    t.exposure_start_ns = f.Int(Indexed("timing", c, "exposure_start_ns"));
    t.exposure_end_ns = f.Int(Indexed("timing", c, "exposure_end_ns"));
    t.ready_ns = f.Int(Indexed("timing", c, "ready_ns"));
    t.overlap = f.Int(Indexed("timing", c, "overlap")) != 0;
  }

  ScanMessage& scan = scans_[stamp];
  VirtualScan& v = s.scan;
  v.cycle = f.Uint("scan.cycle");
  v.stamp_ns = f.Int("scan.stamp_ns");
  v.angle_min_rad = scan.angle_min_rad;
  v.angle_increment_rad = scan.angle_increment_rad;
  v.range_max_m = scan.range_max_m;
  v.range_m = scan.ranges_m;
  const size_t beams = v.range_m.size();
  v.laser_range_m = lasers_[stamp].ranges_m;
  v.tof_range_m = tofs_[stamp].ranges_m;
  v.tof_sensor.assign(beams, -1);
  const std::vector<float>& tof_sensor = tofs_[stamp].intensities;
  for (size_t i = 0; i < beams && i < tof_sensor.size(); ++i) {
    v.tof_sensor[i] = static_cast<int8_t>(tof_sensor[i]);
  }
  const std::string codes = f.Text("scan.beams");
  v.source.assign(beams, BeamSource::kNone);
  v.degraded.assign(beams, 0);
  v.remembered.assign(beams, 0);
  for (size_t i = 0; i < beams && i < codes.size(); ++i) {
    const int code = codes[i] - '0';
    v.source[i] = static_cast<BeamSource>(code & 7);
    v.degraded[i] = (code & 8) ? 1 : 0;
    v.remembered[i] = (code & 16) ? 1 : 0;
  }
  if (f.Int("scan.has_degraded") == 0) v.degraded.clear();
  if (f.Int("scan.has_remembered") == 0) v.remembered.clear();
  v.degraded_any = f.Int("scan.degraded_any") != 0;
  v.sources_out = static_cast<int>(f.Int("scan.sources_out"));
  v.reaction_time_s = f.Double("scan.reaction_time_s");
  v.max_speed_mps = f.Double("scan.max_speed_mps");

  s.laser.cycle = f.Uint("laser.cycle");
  s.laser.stamp_ns = f.Int("laser.stamp_ns");
  s.laser.angle_min_rad = static_cast<float>(f.Double("laser.angle_min_rad"));
  s.laser.angle_increment_rad = static_cast<float>(f.Double("laser.angle_increment_rad"));
  s.laser.range_max_m = static_cast<float>(f.Double("laser.range_max_m"));
  s.laser.ranges_m = v.laser_range_m;
  s.truth.valid = truth;
  s.truth.hazard_range_m = truth ? truths_[stamp].ranges_m : std::vector<float>();

  for (int c = 0; c < cameras; ++c) {
    Camera& cam = *cameras_[c];
    TofFrame& fr = s.frames[c];
    CameraResult& r = s.results[c];
    s.frame_ok[c] = f.Int(Indexed("camera", c, "frame_ok")) != 0;
    fr.sensor_id = static_cast<int>(f.Int(Indexed("camera", c, "sensor_id")));
    fr.cycle = f.Uint(Indexed("camera", c, "cycle"));
    fr.exposure_start_ns = f.Int(Indexed("camera", c, "exposure_start_ns"));
    fr.integration_s = f.Double(Indexed("camera", c, "integration_s"));
    fr.flags = static_cast<uint32_t>(f.Uint(Indexed("camera", c, "flags")));
    r.sensor_id = fr.sensor_id;
    r.cycle = s.cycle;
    r.frame_offset_m = static_cast<float>(f.Double(Indexed("camera", c, "frame_offset_m")));
    r.floor_fallback = f.Int(Indexed("camera", c, "floor_fallback")) != 0;
    r.source_failed = f.Int(Indexed("camera", c, "source_failed")) != 0;
    const std::string counts = f.Text(Indexed("camera", c, "class_count"));
    r.class_count.fill(0);
    size_t pos = 0;
    for (int k = 0; k < kPixelClassCount && pos <= counts.size(); ++k) {
      r.class_count[k] = std::atoi(counts.c_str() + pos);
      const size_t comma = counts.find(',', pos);
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    // Sent decimated: each pixel shown as the block it stands for, at the camera's size.
    const int step = static_cast<int>(ImageStepOf(f, c));
    s.image_step[c] = step;
    const CameraIntrinsics& in = config_.cameras[c].intrinsics;
    auto image = [&](int k) -> cv::Mat {
      const auto it = cam.received[k].find(stamp);
      if (it == cam.received[k].end()) return cv::Mat();
      if (step == 1) return it->second.image;
      cv::Mat full;
      ExpandImage(it->second.image, step, cv::Size(in.width, in.height), &full);
      return full;
    };
    fr.distance_m = image(0);
    fr.amplitude = image(1);
    fr.intensity = image(2);
    r.distance_m = image(3);
    r.dl_m = image(4);
    r.classes = image(5);
    r.beam_range_m = cam.beams_received[stamp].ranges_m;
  }
  for (size_t j = 0; j < s.sources.size(); ++j) {
    SourceHealth& h = s.sources[j];
    h = SourceHealth{};
    if (!f.Has(Indexed("source", j, "delivered"))) continue;
    h.delivered = f.Uint(Indexed("source", j, "delivered"));
    h.failed = f.Uint(Indexed("source", j, "failed"));
    const int64_t age = f.Int(Indexed("source", j, "last_ok_age_ns"));
    h.last_ok_wall_ns = age < 0 ? 0 : now - age;
    h.last_ok_stamp_ns = f.Int(Indexed("source", j, "last_ok_stamp_ns"));
    h.expected_stamp_ns = f.Int(Indexed("source", j, "expected_stamp_ns"));
    h.rate_hz = f.Double(Indexed("source", j, "rate_hz"));
    h.used = f.Int(Indexed("source", j, "used")) != 0;
    h.fault = static_cast<nodes::InputFault>(f.Int(Indexed("source", j, "fault")));
  }
  // The step times, in the order the robot sent them.
  step_names_.clear();
  s.step_ns.clear();
  for (const auto& [key, value] : status.values) {
    if (key.rfind("step.", 0) != 0) continue;
    step_names_.push_back(key.substr(5));
    s.step_ns.push_back(std::strtoll(value.c_str(), nullptr, 10));
  }
  if (f.Has("latency.count")) {
    latency_.count = f.Uint("latency.count");
    latency_.mean_s = f.Double("latency.mean_s");
    latency_.p50_s = f.Double("latency.p50_s");
    latency_.p99_s = f.Double("latency.p99_s");
    latency_.max_s = f.Double("latency.max_s");
  }
  engine_dropped_ = f.Uint("engine_dropped");
  return Assembly::kShown;
}

}  // namespace tofguard::robot
