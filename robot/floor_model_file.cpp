#include "robot/floor_model_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/yaml_reader.h"

namespace tofguard::robot {

namespace {

constexpr const char* kFormat = "tofguard-floor-model-2";
// Format 1 recorded no pixel geometry, so a model of it cannot be checked against the camera.
constexpr const char* kFormat1 = "tofguard-floor-model-1";
constexpr double kMaxRange = 100.0;

double Deg(double rad) { return rad * 180.0 / M_PI; }

void WriteImage(std::ostream& out, const char* key, const cv::Mat_<float>& image) {
  out << "    " << key << ":\n";
  char value[32];
  for (int v = 0; v < image.rows; ++v) {
    out << "      - [";
    for (int u = 0; u < image.cols; ++u) {
      const float x = image(v, u);
      if (std::isfinite(x)) {
        // 9 digits: reads back as the same float, so a replay classifies as the live run did.
        std::snprintf(value, sizeof(value), "%.9g", x);
      } else {
        std::snprintf(value, sizeof(value), ".nan");
      }
      out << (u ? ", " : "") << value;
    }
    out << "]\n";
  }
}

cv::Mat_<float> ReadImage(YamlMap& m, const char* key, int width, int height) {
  std::vector<float> values;
  m.FloatRows(key, height, width, 0.0, kMaxRange, &values);
  cv::Mat_<float> image(height, width);
  std::copy(values.begin(), values.end(), image.begin());
  return image;
}

}  // namespace

void SaveFloorModels(const engine::FloorModels& models, const std::string& path,
                     const std::string& note) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path + ": cannot open for writing");
  out << "# tofguard floor model: the mean floor reading per pixel of each camera over free,\n"
         "# flat floor (thesis 4.5.5.2). Valid only for the camera, mount and integration time\n"
         "# recorded with it; recalibrate (tofguard calibrate-floor) when any of them or the\n"
         "# floor covering changes.\n";
  if (!note.empty()) out << "# " << note << "\n";
  out << "format: " << kFormat << "\n";
  out << "cameras:\n";
  char line[256];
  for (const nodes::FloorModel& model : models) {
    const nodes::FloorModelKey& k = model.key;
    out << "  - camera: " << k.camera << "\n";
    out << "    sensor_id: " << k.sensor_id << "\n";
    out << "    width: " << k.width << "\n";
    out << "    height: " << k.height << "\n";
    std::snprintf(line, sizeof(line),
                  "    intrinsics: {fx_px: %.12g, fy_px: %.12g, cx_px: %.12g, cy_px: %.12g, "
                  "rotation_deg: %d, mirror: %s}\n",
                  k.fx_px, k.fy_px, k.cx_px, k.cy_px, k.rotation_deg, k.mirror ? "true" : "false");
    out << line;
    std::snprintf(line, sizeof(line), "    distortion: [%.12g, %.12g, %.12g, %.12g, %.12g]\n",
                  k.distortion[0], k.distortion[1], k.distortion[2], k.distortion[3],
                  k.distortion[4]);
    out << line;
    std::snprintf(line, sizeof(line),
                  "    mount: {x_m: %.12g, y_m: %.12g, z_m: %.12g, yaw_deg: %.12g, pitch_deg: "
                  "%.12g, roll_deg: %.12g}\n",
                  k.mount.x_m, k.mount.y_m, k.mount.z_m, Deg(k.mount.yaw_rad),
                  Deg(k.mount.pitch_rad), Deg(k.mount.roll_rad));
    out << line;
    std::snprintf(line, sizeof(line), "    integration_us: %.12g\n    modulation_mhz: %.12g\n",
                  k.integration_s * 1e6, k.modulation_hz * 1e-6);
    out << line;
    out << "    frames: " << model.frames << "\n";
    out << "    invalid_pixels: " << model.InvalidPixels() << "\n";
    WriteImage(out, "range_m", model.range_m);
    WriteImage(out, "sd_m", model.sd_m);
    if (!model.reliable_sd_m.empty()) WriteImage(out, "reliable_sd_m", model.reliable_sd_m);
    if (!model.reliable_dl_m.empty()) WriteImage(out, "reliable_dl_m", model.reliable_dl_m);
    if (!model.log_amplitude.empty()) {
      WriteImage(out, "log_amplitude", model.log_amplitude);
      std::snprintf(line, sizeof(line), "    amplitude_slope_m: %.9g\n", model.amplitude_slope_m);
      out << line;
    }
  }
  out.flush();
  if (!out) throw ConfigError(path + ": write failed");
}

namespace {

// What a floor model file for `config`'s cameras may hold: five images of every camera's
// pixels, at most 16 bytes a value as SaveFloorModels writes them, and the keys around them;
// twice that, so that a model of another resolution is still read far enough to say so.
std::pair<size_t, YamlLimits> FloorModelFileLimits(const engine::RobotConfig& config) {
  size_t values = 0;
  for (const CameraConfig& cam : config.cameras) {
    const size_t w = static_cast<size_t>(cam.intrinsics.width);
    const size_t h = static_cast<size_t>(cam.intrinsics.height);
    values += 5 * (w * h + h) + 100;
  }
  YamlLimits limits;
  limits.max_nodes = 2 * values + 1000;
  limits.max_depth = 8;
  return {16 * limits.max_nodes + (size_t{64} << 10), limits};
}

}  // namespace

engine::FloorModels LoadFloorModels(const std::string& path, const engine::RobotConfig& config) {
  const auto [max_bytes, limits] = FloorModelFileLimits(config);
  YamlMap root(LoadYamlFile(path, max_bytes, limits), path, "");
  root.RejectUnknown({"format", "cameras"});
  const std::string format = root.String("format", "");
  if (format == kFormat1) {
    root.Fail("format", std::string(kFormat1) +
                            " records no camera intrinsics, so it cannot be checked against the "
                            "camera; recalibrate with tofguard calibrate-floor");
  }
  if (format != kFormat) {
    root.Fail("format", std::string("not a tofguard floor model (expected format: ") + kFormat +
                            "); make one with tofguard calibrate-floor --out FILE");
  }
  std::vector<YamlMap> entries = root.MapList("cameras");
  root.Finish();
  engine::FloorModels models(config.cameras.size());
  for (size_t i = 0; i < config.cameras.size(); ++i) {
    const CameraConfig& cam = config.cameras[i];
    YamlMap* found = nullptr;
    for (YamlMap& e : entries) {
      if (e.String("camera", "") == cam.name) found = &e;
    }
    if (found == nullptr) {
      throw ConfigError(path + ": no floor model for camera '" + cam.name +
                        "'; recalibrate with tofguard calibrate-floor");
    }
    YamlMap& m = *found;
    nodes::FloorModel& model = models[i];
    nodes::FloorModelKey& k = model.key;
    k.camera = cam.name;
    k.sensor_id = m.Int("sensor_id", -1, 0, 1 << 20);
    k.width = m.Int("width", 0, 2, 4096);
    k.height = m.Int("height", 0, 2, 4096);
    {
      YamlMap in = m.Map("intrinsics");
      k.fx_px = in.RequiredDouble("fx_px", 0.1, 1e6);
      k.fy_px = in.RequiredDouble("fy_px", 0.1, 1e6);
      k.cx_px = in.RequiredDouble("cx_px", -1e6, 1e6);
      k.cy_px = in.RequiredDouble("cy_px", -1e6, 1e6);
      k.rotation_deg = in.Int("rotation_deg", 0, 0, 270);
      k.mirror = in.Bool("mirror", false);
      in.Finish();
    }
    const std::vector<double> d = m.Doubles("distortion", 5, -1e3, 1e3);
    std::copy(d.begin(), d.end(), k.distortion.begin());
    {
      YamlMap mount = m.Map("mount");
      k.mount.x_m = mount.RequiredDouble("x_m", -5.0, 5.0);
      k.mount.y_m = mount.RequiredDouble("y_m", -5.0, 5.0);
      k.mount.z_m = mount.RequiredDouble("z_m", 0.0, 5.0);
      k.mount.yaw_rad = mount.RequiredDouble("yaw_deg", -180.0, 180.0) * M_PI / 180.0;
      k.mount.pitch_rad = mount.RequiredDouble("pitch_deg", -90.0, 90.0) * M_PI / 180.0;
      k.mount.roll_rad = mount.RequiredDouble("roll_deg", -180.0, 180.0) * M_PI / 180.0;
      mount.Finish();
    }
    k.integration_s = m.RequiredDouble("integration_us", 1.0, 5000.0) * 1e-6;
    k.modulation_hz = m.RequiredDouble("modulation_mhz", 1.0, 100.0) * 1e6;
    model.frames = m.Int("frames", 0, 1, 100000);
    const std::string mismatch = k.Mismatch(nodes::FloorModelKey::Of(cam));
    if (!mismatch.empty()) {
      m.Fail("camera", "the floor model does not fit camera '" + cam.name + "': " + mismatch +
                           "; recalibrate with tofguard calibrate-floor");
    }
    model.range_m = ReadImage(m, "range_m", k.width, k.height);
    model.sd_m = ReadImage(m, "sd_m", k.width, k.height);
    // Optional: a model written before they were kept has none (no noise-aware window, or no
    // noise for the pixels whose calibration readings were unreliable).
    if (m.Has("reliable_sd_m")) {
      model.reliable_sd_m = ReadImage(m, "reliable_sd_m", k.width, k.height);
    }
    if (m.Has("reliable_dl_m")) {
      model.reliable_dl_m = ReadImage(m, "reliable_dl_m", k.width, k.height);
    }
    // Optional as well: without them no amplitude correction.
    if (m.Has("log_amplitude")) {
      model.log_amplitude = ReadImage(m, "log_amplitude", k.width, k.height);
      model.amplitude_slope_m = static_cast<float>(m.Double("amplitude_slope_m", 0.0, -0.5, 0.5));
    }
    m.Int("invalid_pixels", 0, 0, k.width * k.height);  // informational; recounted
    m.Finish();
  }
  return models;
}

}  // namespace tofguard::robot
