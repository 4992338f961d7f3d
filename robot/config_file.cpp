#include "robot/config_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/yaml_reader.h"
#include "robot/embedded_config.h"

namespace tofguard::robot {

namespace {

Mount ReadMount(YamlMap m, bool planar) {
  Mount mount;
  mount.x_m = m.RequiredDouble("x_m", -5.0, 5.0);
  mount.y_m = m.RequiredDouble("y_m", -5.0, 5.0);
  mount.z_m = m.RequiredDouble("z_m", 0.0, 5.0);
  mount.yaw_rad = m.AngleDeg("yaw_deg", 0.0, -180.0, 180.0);
  if (!planar) {
    mount.pitch_rad = m.AngleDeg("pitch_deg", 0.0, -90.0, 90.0);
    mount.roll_rad = m.AngleDeg("roll_deg", 0.0, -180.0, 180.0);
  }
  m.Finish();
  return mount;
}

CameraConfig ReadCamera(YamlMap m, int sensor_id) {
  CameraConfig c;
  c.sensor_id = sensor_id;
  c.name = m.String("name", sensor_id == 0 ? "A" : "B");
  CameraIntrinsics& in = c.intrinsics;
  in.width = m.Int("width", in.width, 2, 4096);
  in.height = m.Int("height", in.height, 2, 4096);
  in.fov_h_rad = m.AngleDeg("fov_h_deg", in.fov_h_rad, 1.0, 170.0);
  in.fov_v_rad = m.AngleDeg("fov_v_deg", in.fov_v_rad, 1.0, 170.0);
  in.rotation_deg = m.Int("rotation_deg", 0, 0, 270);
  if (in.rotation_deg % 90 != 0) m.Fail("rotation_deg", "must be 0, 90, 180 or 270");
  in.mirror = m.Bool("mirror", false);
  if (!m.Has("mount")) m.Fail("mount", "missing required key");
  c.mount = ReadMount(m.Map("mount"), false);
  c.integration_s = m.Double("integration_us", c.integration_s * 1e6, 1.0, 5000.0) * 1e-6;
  c.modulation_hz = m.Double("modulation_mhz", c.modulation_hz * 1e-6, 1.0, 100.0) * 1e6;
  c.seed = static_cast<uint64_t>(m.Int("seed", static_cast<int>(c.seed), 0, 1 << 30));
  m.Finish();
  return c;
}

LaserConfig ReadLaser(YamlMap m) {
  LaserConfig l;
  l.name = m.String("name", l.name);
  if (!m.Has("mount")) m.Fail("mount", "missing required key");
  l.mount = ReadMount(m.Map("mount"), true);
  l.first_angle_rad = m.AngleDeg("first_angle_deg", l.first_angle_rad, -180.0, 180.0);
  l.angle_step_rad = m.AngleDeg("angle_step_deg", l.angle_step_rad, 0.01, 10.0);
  l.beams = m.Int("beams", l.beams, 1, 100000);
  l.max_range_m = m.Double("max_range_m", l.max_range_m, 0.1, 100.0);
  l.noise_sd_m = m.Double("noise_sd_m", l.noise_sd_m, 0.0, 1.0);
  l.seed = static_cast<uint64_t>(m.Int("seed", static_cast<int>(l.seed), 0, 1 << 30));
  const double span_deg = (l.beams - 1) * l.angle_step_rad * 180.0 / M_PI;
  if (span_deg > 360.0 + 1e-6) m.Fail("beams", "beams * angle_step_deg exceeds 360 deg");
  m.Finish();
  return l;
}

hw::TriggerOptions ReadTrigger(YamlMap m) {
  hw::TriggerOptions t;
  const std::string mode = m.Choice("mode", "chained", {"chained", "free_running"});
  t.mode = mode == "chained" ? hw::TriggerMode::kChained : hw::TriggerMode::kFreeRunning;
  t.trigger_delay_s = m.Double("trigger_delay_us", t.trigger_delay_s * 1e6, 0.0, 1e5) * 1e-6;
  t.phase_readout_s = m.Double("phase_readout_ms", t.phase_readout_s * 1e3, 0.0, 100.0) * 1e-3;
  t.readout_s = m.Double("readout_ms", t.readout_s * 1e3, 0.0, 1000.0) * 1e-3;
  t.laser_offset_s = m.Double("laser_offset_ms", t.laser_offset_s * 1e3, 0.0, 1000.0) * 1e-3;
  m.Finish();
  return t;
}

// A factor that is 0 (off) or at least 1, at most max.
double OffOrFactor(YamlMap& m, const std::string& key, double fallback, double max) {
  const double value = m.Double(key, fallback, 0.0, max);
  if (value > 0.0 && value < 1.0) {
    m.Fail(key, "expected 0 (off) or a factor of at least 1, got " + std::to_string(value));
  }
  return value;
}

engine::ProcessingOptions ReadProcessing(YamlMap m) {
  engine::ProcessingOptions p;
  {
    YamlMap sm = m.Map("smoothing");
    const std::string kind =
        sm.Choice("kind", nodes::KindName(p.smoothing.kind), {"off", "mean", "gaussian", "median"});
    nodes::ParseKind(kind, &p.smoothing.kind);
    p.smoothing.kernel = sm.Int("kernel", p.smoothing.kernel, 3, 7);
    if (p.smoothing.kernel % 2 == 0) sm.Fail("kernel", "must be 3, 5 or 7");
    p.smoothing.gaussian_sigma_px = sm.Double("gaussian_sigma_px", p.smoothing.gaussian_sigma_px,
                                              0.0, nodes::SmoothingOptions::kMaxSigma);
    sm.Finish();
  }
  {
    YamlMap u = m.Map("uncertainty");
    p.uncertainty.threshold_m =
        u.Double("threshold_m", p.uncertainty.threshold_m, nodes::UncertaintyOptions::kMinThreshold,
                 nodes::UncertaintyOptions::kMaxThreshold);
    u.Finish();
  }
  {
    YamlMap fp = m.Map("flying_pixels");
    p.flying_pixels.enabled = fp.Bool("enabled", p.flying_pixels.enabled);
    p.flying_pixels.jump_fraction =
        fp.Double("jump_fraction", p.flying_pixels.jump_fraction,
                  nodes::FlyingPixelOptions::kMinJump, nodes::FlyingPixelOptions::kMaxJump);
    fp.Finish();
  }
  {
    YamlMap f = m.Map("floor");
    if (f.Has("method")) {
      // One method for both cameras, or a list with one per camera.
      const YAML::Node method = f.Raw("method");
      std::vector<std::string> names;
      if (method.IsSequence()) {
        if (method.size() != engine::kCameraCount) {
          f.Fail("method", "expected one method or a list of " +
                               std::to_string(engine::kCameraCount) + " (one per camera)");
        }
        for (const auto& item : method) names.push_back(item.IsScalar() ? item.Scalar() : "");
      } else {
        names.assign(engine::kCameraCount, method.IsScalar() ? method.Scalar() : "");
      }
      for (int i = 0; i < engine::kCameraCount; ++i) {
        if (!nodes::ParseFloorMethod(names[i], &p.floor_method[i])) {
          f.Fail("method", "expected simple, calibrated, ransac or slope, got '" + names[i] + "'");
        }
      }
    }
    p.floor.threshold = f.Double("threshold", p.floor.threshold, nodes::FloorOptions::kMinThreshold,
                                 nodes::FloorOptions::kMaxThreshold);
    p.floor.unreliable_negative_threshold =
        f.Double("unreliable_negative_threshold", p.floor.unreliable_negative_threshold,
                 nodes::FloorOptions::kMinThreshold, nodes::FloorOptions::kMaxThreshold);
    p.floor.noise_sigmas =
        f.Double("noise_sigmas", p.floor.noise_sigmas, 0.0, nodes::FloorOptions::kMaxNoiseSigmas);
    p.floor.frame_offset_max_m = f.Double("frame_offset_max_m", p.floor.frame_offset_max_m, 0.0,
                                          nodes::FloorOptions::kMaxFrameOffset);
    p.floor.extrapolate_reference = f.Bool("extrapolate_reference", p.floor.extrapolate_reference);
    p.floor.amplitude_correction_below =
        f.Double("amplitude_correction_below", p.floor.amplitude_correction_below, 0.0, 1.0);
    p.floor.amplitude_correction_above =
        OffOrFactor(f, "amplitude_correction_above", p.floor.amplitude_correction_above,
                    nodes::FloorOptions::kMaxAmplitudeAbove);
    {
      using R = nodes::RansacFloorOptions;
      R& r = p.ransac;
      YamlMap rm = f.Map("ransac");
      r.inlier_distance_m =
          rm.Double("inlier_distance_m", r.inlier_distance_m, 1e-4, R::kMaxInlierDistance);
      r.max_iterations = rm.Int("max_iterations", r.max_iterations, 1, R::kMaxIterations);
      r.success_probability =
          rm.Double("success_probability", r.success_probability, 0.01, 0.999999);
      r.outlier_ratio = rm.Double("outlier_ratio", r.outlier_ratio, 0.0, 0.99);
      r.max_tilt_deg = rm.Double("max_tilt_deg", r.max_tilt_deg, 0.1, 89.0);
      r.height_tolerance_m = rm.Double("height_tolerance_m", r.height_tolerance_m, 0.001, 1.0);
      r.max_points = rm.Int("max_points", r.max_points, 3, R::kMaxPoints);
      r.min_inliers = rm.Int("min_inliers", r.min_inliers, 3, R::kMaxPoints);
      if (r.min_inliers > r.max_points) rm.Fail("min_inliers", "must not exceed max_points");
      r.min_inlier_ratio = rm.Double("min_inlier_ratio", r.min_inlier_ratio, 0.0, 1.0);
      r.msac = rm.Bool("msac", r.msac);
      r.mount_prior = rm.Bool("mount_prior", r.mount_prior);
      r.refit = rm.Bool("refit", r.refit);
      r.early_stop = rm.Bool("early_stop", r.early_stop);
      r.seed = static_cast<uint64_t>(rm.Int("seed", static_cast<int>(r.seed), 0, 1 << 30));
      rm.Finish();
    }
    {
      using S = nodes::SlopeFloorOptions;
      S& sl = p.slope;
      YamlMap sm = f.Map("slope");
      sl.max_incline_deg = sm.Double("max_incline_deg", sl.max_incline_deg, 0.0, S::kMaxInclineDeg);
      sl.height_tolerance_m = sm.Double("height_tolerance_m", sl.height_tolerance_m, 0.0, 0.5);
      sl.inlier_distance_m = sm.Double("inlier_distance_m", sl.inlier_distance_m, 0.001, 0.2);
      sl.min_support = sm.Double("min_support", sl.min_support, 0.001, 1.0);
      sl.support_to_carry = sm.Double("support_to_carry", sl.support_to_carry, 0.001, 1.0);
      sl.max_above_share = sm.Double("max_above_share", sl.max_above_share, 0.0, S::kMaxAboveShare);
      sl.min_width_m = sm.Double("min_width_m", sl.min_width_m, 0.0, S::kMaxWidth);
      sl.plane_threshold = sm.Double("plane_threshold", sl.plane_threshold, 0.0, 0.5);
      sl.iterations = sm.Int("iterations", sl.iterations, 1, S::kMaxIterations);
      sl.max_points = sm.Int("max_points", sl.max_points, 3, nodes::RansacFloorOptions::kMaxPoints);
      sm.Finish();
    }
    f.Finish();
  }
  {
    YamlMap pr = m.Map("projection");
    p.projection.max_height_m = pr.Double("max_height_m", p.projection.max_height_m, 0.0, 5.0);
    using P = nodes::ProjectionOptions;
    p.projection.range_correction_above =
        OffOrFactor(pr, "range_correction_above", p.projection.range_correction_above,
                    P::kMaxRangeCorrectionAbove);
    p.projection.range_correction_margin_m =
        pr.Double("range_correction_margin_m", p.projection.range_correction_margin_m, 0.0,
                  P::kMaxRangeCorrectionMargin);
    pr.Finish();
  }
  {
    using T = nodes::TemporalOptions;
    YamlMap tm = m.Map("temporal");
    p.temporal.confirm_cycles =
        tm.Int("confirm_cycles", p.temporal.confirm_cycles, 1, T::kMaxConfirmCycles);
    p.temporal.range_tolerance_m =
        tm.Double("range_tolerance_m", p.temporal.range_tolerance_m, 0.0, 1.0);
    p.temporal.beam_tolerance =
        tm.Int("beam_tolerance", p.temporal.beam_tolerance, 0, T::kMaxBeamTolerance);
    p.temporal.spatial_support =
        tm.Int("spatial_support", p.temporal.spatial_support, 0, 2 * T::kMaxBeamTolerance);
    p.temporal.pixel_support =
        tm.Int("pixel_support", p.temporal.pixel_support, 0, T::kMaxPixelSupport);
    tm.Finish();
  }
  {
    YamlMap sp = m.Map("speed");
    p.speed.detection_distance_m =
        sp.Double("detection_distance_m", p.speed.detection_distance_m, 0.01, 10.0);
    p.speed.deceleration_mps2 =
        sp.Double("deceleration_mps2", p.speed.deceleration_mps2, 0.01, 20.0);
    sp.Finish();
  }
  {
    YamlMap mg = m.Map("merge");
    p.merge.laser_blocked_range_m =
        mg.Double("laser_blocked_range_m", p.merge.laser_blocked_range_m, 0.0, 10.0);
    mg.Finish();
  }
  m.Finish();
  return p;
}

// Sets, under `dst`, every key of `base` that `dst` does not set; mappings merge key by key.
void MergeUnder(YAML::Node dst, const YAML::Node& base) {
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    if (!dst[key].IsDefined() || dst[key].IsNull()) {
      dst[key] = YAML::Clone(kv.second);
    } else if (dst[key].IsMap() && kv.second.IsMap()) {
      MergeUnder(dst[key], kv.second);
    }
  }
}

// Puts preset `name` under the robot document: every option the preset sets applies wherever
// the document does not set it. The preset is checked on its own first, so that its mistakes
// are reported against its own file and line.
void ApplyPreset(const std::string& name, YAML::Node document) {
  std::string source;
  const std::string text = PresetText(name, &source);
  const YAML::Node preset = ParseYaml(text, source);
  {
    YamlMap p(preset, source, "");
    p.RejectUnknown({"description", "integration_us", "processing", "floor_calibration"});
    p.String("description", "");
    p.Double("integration_us", 450.0, 1.0, 5000.0);
    ReadProcessing(p.Map("processing"));
    YamlMap fc = p.Map("floor_calibration");
    fc.RejectUnknown({"frames"});
    fc.Int("frames", 15, 1, 1000);
    fc.Finish();
    p.Finish();
  }
  if (!preset.IsMap()) return;
  for (const char* key : {"processing", "floor_calibration"}) {
    if (!preset[key].IsDefined() || !preset[key].IsMap()) continue;
    if (!document[key].IsDefined() || document[key].IsNull()) {
      document[key] = YAML::Clone(preset[key]);
    } else if (document[key].IsMap()) {
      MergeUnder(document[key], preset[key]);
    }
  }
  // The preset's integration time is every camera's that does not set its own.
  if (preset["integration_us"].IsDefined() && document["cameras"].IsSequence()) {
    for (YAML::Node camera : document["cameras"]) {
      if (camera.IsMap() && !camera["integration_us"].IsDefined()) {
        camera["integration_us"] = YAML::Clone(preset["integration_us"]);
      }
    }
  }
}

engine::EngineOptions ReadEngine(YamlMap m) {
  engine::EngineOptions e;
  e.max_in_flight = m.Int("max_in_flight", e.max_in_flight, 1, 64);
  e.pending_depth = m.Int("pending_depth", e.pending_depth, 1, 64);
  nodes::InputCheckOptions& in = e.input;
  in.max_invalid_share = m.Double("max_invalid_share", in.max_invalid_share, 0.0, 1.0);
  in.max_saturated_share = m.Double("max_saturated_share", in.max_saturated_share, 0.0, 1.0);
  in.reject_overlap = m.Bool("reject_overlap", in.reject_overlap);
  in.stamp_tolerance_s = m.Double("stamp_tolerance_s", in.stamp_tolerance_s, 1e-6, 10.0);
  in.deadline_periods = m.Double("deadline_periods", in.deadline_periods, 0.01, 100.0);
  in.recovery_frames = m.Int("recovery_frames", in.recovery_frames, 1, 1000);
  in.laser_frozen_min_beams = m.Int("laser_frozen_min_beams", in.laser_frozen_min_beams, 0, 100000);
  e.degraded_speed_factor = m.Double("degraded_speed_factor", e.degraded_speed_factor, 0.0, 1.0);
  e.reaction_window_cycles = m.Int("reaction_window_cycles", e.reaction_window_cycles, 1, 10000);
  e.memory_limit_mb = m.Int("memory_limit_mb", e.memory_limit_mb, 16, 1 << 20);
  m.Finish();
  return e;
}

}  // namespace

namespace {

// Sets one KEY=VALUE override in the document tree.
void ApplyOverride(YAML::Node root, const std::string& setting) {
  // No option's value is longer; the error would otherwise echo the whole of it.
  constexpr size_t kMaxSetting = 4096;
  if (setting.size() > kMaxSetting) {
    throw ConfigError("--set '" + setting.substr(0, 40) +
                      "...': " + std::to_string(setting.size()) + " characters, more than the " +
                      std::to_string(kMaxSetting) + " a KEY=VALUE may have");
  }
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + setting + "': expected KEY=VALUE, e.g. floor.threshold=0.05");
  }
  std::string path = setting.substr(0, eq);
  const std::string value = setting.substr(eq + 1);
  for (const char* step : {"smoothing.", "uncertainty.", "flying_pixels.", "floor.", "projection.",
                           "temporal.", "merge.", "speed."}) {
    if (path.rfind(step, 0) == 0) path = "processing." + path;
  }
  YAML::Node node = root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    int index = -1;
    if (const size_t bracket = part.find('['); bracket != std::string::npos) {
      // Digits only, then ']' closing the part; an index past any list is refused as such below,
      // never wrapped into range.
      const char* first = part.data() + bracket + 1;
      const char* last = part.data() + part.size();
      const auto [end, ec] = std::from_chars(first, last, index);
      if (ec != std::errc() || end == first || end + 1 != last || *end != ']' || index < 0) {
        throw ConfigError("--set '" + setting + "': bad index in '" + part + "'");
      }
      part = part.substr(0, bracket);
    }
    if (part.empty()) throw ConfigError("--set '" + setting + "': empty key in '" + path + "'");
    if (!node.IsMap()) throw ConfigError("--set '" + setting + "': '" + part + "' is not a key");
    YAML::Node child = node[part];
    if (index >= 0) {
      if (!child.IsSequence() || index >= static_cast<int>(child.size())) {
        throw ConfigError("--set '" + setting + "': " + part + "[" + std::to_string(index) +
                          "] does not exist");
      }
      child.reset(child[index]);  // reset() rebinds; operator= would overwrite the tree
    }
    if (dot == std::string::npos) {
      if (index >= 0) throw ConfigError("--set '" + setting + "': cannot replace a list entry");
      // The value is YAML too, so a list can be given: floor.method=[simple,calibrated].
      YAML::Node parsed;
      try {
        parsed = YAML::Load(value);
      } catch (const YAML::Exception&) {
        parsed = YAML::Node(value);
      }
      node[part] = parsed.IsNull() ? YAML::Node(value) : parsed;
      return;
    }
    if (!child.IsDefined() || child.IsNull()) {
      node[part] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[part]);
    }
    node.reset(child);
    start = dot + 1;
  }
}

}  // namespace

engine::RobotConfig ParseRobotConfig(const std::string& yaml_text, const std::string& source,
                                     const std::vector<std::string>& overrides) {
  YAML::Node document = ParseYaml(yaml_text, source);
  for (const std::string& setting : overrides) ApplyOverride(document, setting);
  engine::RobotConfig c;
  c.source = source;
  if (document.IsMap() && document["preset"].IsDefined() && !document["preset"].IsNull()) {
    YamlMap top(document, source, "");
    c.preset = top.String("preset", "");
    ApplyPreset(c.preset, document);
  }
  YamlMap root(document, overrides.empty() ? source : source + " with --set", "");
  root.RejectUnknown({"preset", "rate_hz", "footprint", "trigger", "cameras", "laser",
                      "floor_calibration", "simulation", "processing", "engine"});
  if (root.Has("preset")) root.String("preset", "");
  c.rate_hz = root.Double("rate_hz", c.rate_hz, 0.1, 100.0);
  {
    YamlMap f = root.Map("footprint");
    c.footprint.front_m = f.Double("front_m", c.footprint.front_m, 0.0, 5.0);
    c.footprint.rear_m = f.Double("rear_m", c.footprint.rear_m, 0.0, 5.0);
    c.footprint.half_width_m = f.Double("half_width_m", c.footprint.half_width_m, 0.0, 5.0);
    f.Finish();
  }
  c.trigger = ReadTrigger(root.Map("trigger"));
  std::vector<YamlMap> cameras = root.MapList("cameras");
  if (cameras.size() != engine::kCameraCount) {
    root.Fail("cameras", "expected a list of exactly 2 cameras (A then B), got " +
                             std::to_string(cameras.size()));
  }
  for (int i = 0; i < engine::kCameraCount; ++i) c.cameras[i] = ReadCamera(cameras[i], i);
  if (!root.Has("laser")) root.Fail("laser", "missing required key");
  c.laser = ReadLaser(root.Map("laser"));
  {
    YamlMap fc = root.Map("floor_calibration");
    c.floor_calibration.file = fc.String("file", c.floor_calibration.file);
    c.floor_calibration.frames = fc.Int("frames", c.floor_calibration.frames, 1, 1000);
    c.floor_calibration.card_reflectivity =
        fc.Double("card_reflectivity", c.floor_calibration.card_reflectivity, 0.0, 1.0);
    fc.Finish();
  }
  c.simulation = hw::ReadSimOptions(root.Map("simulation"));
  c.processing = ReadProcessing(root.Map("processing"));
  c.engine = ReadEngine(root.Map("engine"));
  root.Finish();
  CheckMemoryLimit(c);
  return c;
}

MemoryEstimate EstimateMemory(const engine::RobotConfig& config, int record_backlog) {
  uint64_t pixels = 0;
  std::string sizes;
  for (const CameraConfig& cam : config.cameras) {
    pixels += static_cast<uint64_t>(cam.intrinsics.width) * cam.intrinsics.height;
    sizes += (sizes.empty() ? "" : " + ") + std::to_string(cam.intrinsics.width) + "x" +
             std::to_string(cam.intrinsics.height);
  }
  const uint64_t slots = static_cast<uint64_t>(config.engine.max_in_flight) +
                         static_cast<uint64_t>(config.engine.pending_depth);
  MemoryEstimate e;
  e.bytes =
      pixels *
      (MemoryEstimate::kFixedBytesPerPixel + slots * MemoryEstimate::kSlotBytesPerPixel +
       static_cast<uint64_t>(std::max(record_backlog, 0)) * MemoryEstimate::kBacklogBytesPerPixel);
  e.what = "cameras " + sizes + " with " + std::to_string(slots) +
           " cycle slots (engine.max_in_flight + engine.pending_depth)";
  if (record_backlog > 0) e.what += " and a recording backlog of " + std::to_string(record_backlog);
  return e;
}

void CheckMemoryLimit(const engine::RobotConfig& config, int record_backlog) {
  const MemoryEstimate e = EstimateMemory(config, record_backlog);
  const uint64_t limit = static_cast<uint64_t>(config.engine.memory_limit_mb) << 20;
  if (e.bytes > limit) {
    throw ConfigError(config.source + ": " + e.what + " need about " +
                      std::to_string((e.bytes + (1 << 20) - 1) >> 20) +
                      " MB, more than engine.memory_limit_mb " +
                      std::to_string(config.engine.memory_limit_mb) +
                      "; lower the sizes or the slots, or raise the limit");
  }
}

engine::RobotConfig LoadRobotConfig(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  if (path.empty()) {
    return ParseRobotConfig(kDefaultRobotYaml, "<embedded default robot>", overrides);
  }
  return ParseRobotConfig(ReadTextFile(path), path, overrides);
}

namespace {

double Deg(double rad) { return rad * 180.0 / M_PI; }

template <typename T>
void Pair(YAML::Emitter& out, const char* key, const T& value) {
  out << YAML::Key << key << YAML::Value << value;
}

// 12 significant digits: a value written in a file with up to 12 digits comes back to the same
// double after the unit conversions (deg <-> rad, us <-> s), and 0.18 prints as 0.18.
void Pair(YAML::Emitter& out, const char* key, double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.12g", value);
  out << YAML::Key << key << YAML::Value << text;
}

void EmitMount(YAML::Emitter& out, const Mount& m, bool planar) {
  out << YAML::Flow << YAML::BeginMap;
  Pair(out, "x_m", m.x_m);
  Pair(out, "y_m", m.y_m);
  Pair(out, "z_m", m.z_m);
  Pair(out, "yaw_deg", Deg(m.yaw_rad));
  if (!planar) {
    Pair(out, "pitch_deg", Deg(m.pitch_rad));
    Pair(out, "roll_deg", Deg(m.roll_rad));
  }
  out << YAML::EndMap;
}

}  // namespace

std::string RobotConfigYaml(const engine::RobotConfig& c) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  if (!c.preset.empty()) Pair(out, "preset", c.preset);
  Pair(out, "rate_hz", c.rate_hz);
  out << YAML::Key << "footprint" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "front_m", c.footprint.front_m);
  Pair(out, "rear_m", c.footprint.rear_m);
  Pair(out, "half_width_m", c.footprint.half_width_m);
  out << YAML::EndMap;
  out << YAML::Key << "trigger" << YAML::Value << YAML::BeginMap;
  Pair(out, "mode", c.trigger.mode == hw::TriggerMode::kChained ? "chained" : "free_running");
  Pair(out, "trigger_delay_us", c.trigger.trigger_delay_s * 1e6);
  Pair(out, "phase_readout_ms", c.trigger.phase_readout_s * 1e3);
  Pair(out, "readout_ms", c.trigger.readout_s * 1e3);
  Pair(out, "laser_offset_ms", c.trigger.laser_offset_s * 1e3);
  out << YAML::EndMap;
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const CameraConfig& cam : c.cameras) {
    out << YAML::BeginMap;
    Pair(out, "name", cam.name);
    Pair(out, "width", cam.intrinsics.width);
    Pair(out, "height", cam.intrinsics.height);
    Pair(out, "fov_h_deg", Deg(cam.intrinsics.fov_h_rad));
    Pair(out, "fov_v_deg", Deg(cam.intrinsics.fov_v_rad));
    Pair(out, "rotation_deg", cam.intrinsics.rotation_deg);
    Pair(out, "mirror", cam.intrinsics.mirror);
    out << YAML::Key << "mount" << YAML::Value;
    EmitMount(out, cam.mount, false);
    Pair(out, "integration_us", cam.integration_s * 1e6);
    Pair(out, "modulation_mhz", cam.modulation_hz * 1e-6);
    Pair(out, "seed", cam.seed);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "laser" << YAML::Value << YAML::BeginMap;
  Pair(out, "name", c.laser.name);
  out << YAML::Key << "mount" << YAML::Value;
  EmitMount(out, c.laser.mount, true);
  Pair(out, "first_angle_deg", Deg(c.laser.first_angle_rad));
  Pair(out, "angle_step_deg", Deg(c.laser.angle_step_rad));
  Pair(out, "beams", c.laser.beams);
  Pair(out, "max_range_m", c.laser.max_range_m);
  Pair(out, "noise_sd_m", c.laser.noise_sd_m);
  Pair(out, "seed", c.laser.seed);
  out << YAML::EndMap;
  out << YAML::Key << "floor_calibration" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << c.floor_calibration.file;
  Pair(out, "frames", c.floor_calibration.frames);
  Pair(out, "card_reflectivity", c.floor_calibration.card_reflectivity);
  out << YAML::EndMap;
  const hw::SimOptions& sim = c.simulation;
  out << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  Pair(out, "samples_per_pixel", sim.samples_per_pixel);
  Pair(out, "signal_gain_per_s", sim.signal_gain_per_s);
  Pair(out, "ambient_per_s", sim.ambient_per_s);
  Pair(out, "illumination_cos_power", sim.illumination_cos_power);
  Pair(out, "noise_scale", sim.noise_scale);
  Pair(out, "max_range_m", sim.max_range_m);
  Pair(out, "latency_offset_m", sim.latency_offset_m);
  Pair(out, "fixed_pattern_sd_m", sim.fixed_pattern_sd_m);
  Pair(out, "wiggling_amplitude_m", sim.wiggling_amplitude_m);
  Pair(out, "wiggling_phase_deg", Deg(sim.wiggling_phase_rad));
  Pair(out, "amplitude_bias_m", sim.amplitude_bias_m);
  Pair(out, "amplitude_reference", sim.amplitude_reference);
  Pair(out, "frame_jitter_m", sim.frame_jitter_m);
  Pair(out, "multipath_gain", sim.multipath_gain);
  Pair(out, "multipath_patch_px", sim.multipath_patch_px);
  Pair(out, "scatter_fraction", sim.scatter_fraction);
  Pair(out, "scatter_sigma_px", sim.scatter_sigma_px);
  Pair(out, "saturation_intensity", sim.saturation_intensity);
  Pair(out, "interference_ratio", sim.interference_ratio);
  out << YAML::EndMap;
  const engine::ProcessingOptions& p = c.processing;
  out << YAML::Key << "processing" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "smoothing" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "kind", nodes::KindName(p.smoothing.kind));
  Pair(out, "kernel", p.smoothing.kernel);
  Pair(out, "gaussian_sigma_px", p.smoothing.gaussian_sigma_px);
  out << YAML::EndMap;
  out << YAML::Key << "uncertainty" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "threshold_m", p.uncertainty.threshold_m);
  out << YAML::EndMap;
  out << YAML::Key << "flying_pixels" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "enabled", p.flying_pixels.enabled);
  Pair(out, "jump_fraction", p.flying_pixels.jump_fraction);
  out << YAML::EndMap;
  out << YAML::Key << "floor" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "method" << YAML::Value;
  if (std::all_of(p.floor_method.begin(), p.floor_method.end(),
                  [&](nodes::FloorMethod m) { return m == p.floor_method[0]; })) {
    out << nodes::FloorMethodName(p.floor_method[0]);
  } else {
    out << YAML::Flow << YAML::BeginSeq;
    for (nodes::FloorMethod m : p.floor_method) out << nodes::FloorMethodName(m);
    out << YAML::EndSeq;
  }
  Pair(out, "threshold", p.floor.threshold);
  Pair(out, "unreliable_negative_threshold", p.floor.unreliable_negative_threshold);
  Pair(out, "noise_sigmas", p.floor.noise_sigmas);
  Pair(out, "frame_offset_max_m", p.floor.frame_offset_max_m);
  Pair(out, "extrapolate_reference", p.floor.extrapolate_reference);
  Pair(out, "amplitude_correction_below", p.floor.amplitude_correction_below);
  Pair(out, "amplitude_correction_above", p.floor.amplitude_correction_above);
  {
    const nodes::RansacFloorOptions& r = p.ransac;
    out << YAML::Key << "ransac" << YAML::Value << YAML::Flow << YAML::BeginMap;
    Pair(out, "inlier_distance_m", r.inlier_distance_m);
    Pair(out, "max_iterations", r.max_iterations);
    Pair(out, "success_probability", r.success_probability);
    Pair(out, "outlier_ratio", r.outlier_ratio);
    Pair(out, "max_tilt_deg", r.max_tilt_deg);
    Pair(out, "height_tolerance_m", r.height_tolerance_m);
    Pair(out, "max_points", r.max_points);
    Pair(out, "min_inliers", r.min_inliers);
    Pair(out, "min_inlier_ratio", r.min_inlier_ratio);
    Pair(out, "msac", r.msac);
    Pair(out, "mount_prior", r.mount_prior);
    Pair(out, "refit", r.refit);
    Pair(out, "early_stop", r.early_stop);
    Pair(out, "seed", static_cast<int>(r.seed));
    out << YAML::EndMap;
  }
  {
    const nodes::SlopeFloorOptions& sl = p.slope;
    out << YAML::Key << "slope" << YAML::Value << YAML::Flow << YAML::BeginMap;
    Pair(out, "max_incline_deg", sl.max_incline_deg);
    Pair(out, "height_tolerance_m", sl.height_tolerance_m);
    Pair(out, "inlier_distance_m", sl.inlier_distance_m);
    Pair(out, "min_support", sl.min_support);
    Pair(out, "support_to_carry", sl.support_to_carry);
    Pair(out, "max_above_share", sl.max_above_share);
    Pair(out, "min_width_m", sl.min_width_m);
    Pair(out, "plane_threshold", sl.plane_threshold);
    Pair(out, "iterations", sl.iterations);
    Pair(out, "max_points", sl.max_points);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "projection" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "max_height_m", p.projection.max_height_m);
  Pair(out, "range_correction_above", p.projection.range_correction_above);
  Pair(out, "range_correction_margin_m", p.projection.range_correction_margin_m);
  out << YAML::EndMap;
  out << YAML::Key << "temporal" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "confirm_cycles", p.temporal.confirm_cycles);
  Pair(out, "range_tolerance_m", p.temporal.range_tolerance_m);
  Pair(out, "beam_tolerance", p.temporal.beam_tolerance);
  Pair(out, "spatial_support", p.temporal.spatial_support);
  Pair(out, "pixel_support", p.temporal.pixel_support);
  out << YAML::EndMap;
  out << YAML::Key << "merge" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "laser_blocked_range_m", p.merge.laser_blocked_range_m);
  out << YAML::EndMap;
  out << YAML::Key << "speed" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "detection_distance_m", p.speed.detection_distance_m);
  Pair(out, "deceleration_mps2", p.speed.deceleration_mps2);
  out << YAML::EndMap;
  out << YAML::EndMap;
  out << YAML::Key << "engine" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Pair(out, "max_in_flight", c.engine.max_in_flight);
  Pair(out, "pending_depth", c.engine.pending_depth);
  Pair(out, "memory_limit_mb", c.engine.memory_limit_mb);
  Pair(out, "max_invalid_share", c.engine.input.max_invalid_share);
  Pair(out, "max_saturated_share", c.engine.input.max_saturated_share);
  Pair(out, "reject_overlap", c.engine.input.reject_overlap);
  Pair(out, "stamp_tolerance_s", c.engine.input.stamp_tolerance_s);
  Pair(out, "deadline_periods", c.engine.input.deadline_periods);
  Pair(out, "recovery_frames", c.engine.input.recovery_frames);
  Pair(out, "laser_frozen_min_beams", c.engine.input.laser_frozen_min_beams);
  Pair(out, "degraded_speed_factor", c.engine.degraded_speed_factor);
  Pair(out, "reaction_window_cycles", c.engine.reaction_window_cycles);
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const EmbeddedFile& preset : kEmbeddedPresets) names.push_back(preset.name);
  return names;
}

std::string PresetText(const std::string& name_or_path, std::string* source) {
  for (const EmbeddedFile& preset : kEmbeddedPresets) {
    if (name_or_path == preset.name) {
      *source = std::string("<preset ") + preset.name + ">";
      return preset.text;
    }
  }
  if (name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".yaml")) {
    *source = name_or_path;
    return ReadTextFile(name_or_path);
  }
  std::string known;
  for (const std::string& n : PresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("preset '" + name_or_path + "' is not known (built in: " + known +
                    "; or give a preset file's path)");
}

const char* DefaultSceneYaml() { return kDefaultSceneYaml; }

}  // namespace tofguard::robot
