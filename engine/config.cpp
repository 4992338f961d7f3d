#include "engine/config.h"

#include <cmath>

#include "engine/embedded_config.h"
#include "engine/yaml_reader.h"

namespace tofguard::engine {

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

ProcessingOptions ReadProcessing(YamlMap m) {
  ProcessingOptions p;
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
    YamlMap f = m.Map("floor");
    p.floor.threshold = f.Double("threshold", p.floor.threshold, nodes::FloorOptions::kMinThreshold,
                                 nodes::FloorOptions::kMaxThreshold);
    p.floor.unreliable_negative_threshold =
        f.Double("unreliable_negative_threshold", p.floor.unreliable_negative_threshold,
                 nodes::FloorOptions::kMinThreshold, nodes::FloorOptions::kMaxThreshold);
    f.Finish();
  }
  {
    YamlMap pr = m.Map("projection");
    p.projection.max_height_m = pr.Double("max_height_m", p.projection.max_height_m, 0.0, 5.0);
    pr.Finish();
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

EngineOptions ReadEngine(YamlMap m) {
  EngineOptions e;
  e.max_in_flight = m.Int("max_in_flight", e.max_in_flight, 1, 64);
  e.pending_depth = m.Int("pending_depth", e.pending_depth, 1, 64);
  m.Finish();
  return e;
}

}  // namespace

std::string ProcessingOptions::Validate() const {
  for (const std::string& problem : {smoothing.Validate(), uncertainty.Validate(), floor.Validate(),
                                     projection.Validate(), merge.Validate()}) {
    if (!problem.empty()) return problem;
  }
  return "";
}

RobotConfig ParseRobotConfig(const std::string& yaml_text, const std::string& source) {
  YamlMap root(ParseYaml(yaml_text, source), source, "");
  root.RejectUnknown({"rate_hz", "footprint", "trigger", "cameras", "laser", "simulation",
                      "processing", "engine"});
  RobotConfig c;
  c.source = source;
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
  if (cameras.size() != kCameraCount) {
    root.Fail("cameras", "expected a list of exactly 2 cameras (A then B), got " +
                             std::to_string(cameras.size()));
  }
  for (int i = 0; i < kCameraCount; ++i) c.cameras[i] = ReadCamera(cameras[i], i);
  if (!root.Has("laser")) root.Fail("laser", "missing required key");
  c.laser = ReadLaser(root.Map("laser"));
  c.simulation = hw::ReadSimOptions(root.Map("simulation"));
  c.processing = ReadProcessing(root.Map("processing"));
  c.engine = ReadEngine(root.Map("engine"));
  root.Finish();
  return c;
}

RobotConfig LoadRobotConfig(const std::string& path) {
  if (path.empty()) return ParseRobotConfig(kDefaultRobotYaml, "<embedded default robot>");
  return ParseRobotConfig(ReadTextFile(path), path);
}

const char* DefaultSceneYaml() { return kDefaultSceneYaml; }

}  // namespace tofguard::engine
