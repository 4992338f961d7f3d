#include "hw/camera_info.h"

#include <algorithm>
#include <cmath>

#include "core/yaml_reader.h"

namespace tofguard::hw {

namespace {

// The distortion models ROS names (sensor_msgs/distortion_models.hpp).
const std::vector<std::string> kKnownModels = {"plumb_bob", "rational_polynomial", "equidistant"};

// One {rows, cols, data} matrix of `parent`: data must hold rows * cols numbers, and the shape
// be `want_rows` x `want_cols` (0: any). *rows and *cols get the shape.
std::vector<double> Matrix(YamlMap& parent, const std::string& key, int want_rows, int want_cols,
                           int* rows_out = nullptr, int* cols_out = nullptr) {
  YamlMap m = parent.Map(key);
  m.RejectUnknown({"rows", "cols", "data"});
  if (!m.Has("rows")) m.Fail("rows", "missing required key");
  if (!m.Has("cols")) m.Fail("cols", "missing required key");
  const int rows = m.Int("rows", 0, 0, 64);
  const int cols = m.Int("cols", 0, 0, 64);
  if ((want_rows > 0 && rows != want_rows) || (want_cols > 0 && cols != want_cols)) {
    m.Fail("rows", std::to_string(rows) + "x" + std::to_string(cols) + ", expected " +
                       std::to_string(want_rows) + "x" + std::to_string(want_cols));
  }
  const YAML::Node data = m.Raw("data");
  if (!data.IsDefined() || data.IsNull()) m.Fail("data", "missing required key");
  if (!data.IsSequence()) m.Fail("data", "expected a list of numbers");
  const size_t count = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  if (data.size() != count) {
    m.Fail("data", std::to_string(data.size()) + " numbers, rows x cols = " + std::to_string(rows) +
                       "x" + std::to_string(cols) + " needs " + std::to_string(count));
  }
  std::vector<double> out = m.Doubles("data", count, -1e9, 1e9);
  m.Finish();
  if (rows_out != nullptr) *rows_out = rows;
  if (cols_out != nullptr) *cols_out = cols;
  return out;
}

}  // namespace

std::string ApplyCameraInfo(const CameraInfoData& info, CameraIntrinsics* in) {
  if (info.width < 2 || info.height < 2 || info.width > 4096 || info.height > 4096) {
    return "image size " + std::to_string(info.width) + "x" + std::to_string(info.height) +
           " outside 2..4096";
  }
  const std::array<double, 9>& k = info.k;
  if (!(k[0] > 0.0 && k[4] > 0.0 && std::isfinite(k[0]) && std::isfinite(k[4]) &&
        std::isfinite(k[2]) && std::isfinite(k[5]))) {
    return "K has no positive focal lengths";
  }
  std::array<double, 5> d{};
  for (size_t i = 0; i < info.d.size(); ++i) {
    const double c = info.d[i];
    if (!std::isfinite(c)) return "D has a non-finite coefficient";
    if (i < 5) {
      d[i] = c;
    } else if (c != 0.0) {
      return "distortion model '" + info.distortion_model +
             "' with coefficients beyond k3 (only plumb_bob)";
    }
  }
  if (!info.d.empty() && info.distortion_model != "plumb_bob" &&
      info.distortion_model != "rational_polynomial") {
    return "distortion model '" + info.distortion_model + "' (only plumb_bob)";
  }
  in->width = info.width;
  in->height = info.height;
  in->fx_px = k[0];
  in->fy_px = k[4];
  in->cx_px = k[2];
  in->cy_px = k[5];
  in->fov_h_rad = 2.0 * std::atan(0.5 * in->width / in->fx_px);
  in->fov_v_rad = 2.0 * std::atan(0.5 * in->height / in->fy_px);
  in->distortion = d;
  return "";
}

CameraInfoData ParseCameraInfoYaml(const std::string& text, const std::string& source) {
  YamlMap root(ParseYaml(text, source), source, "");
  root.RejectUnknown({"image_width", "image_height", "camera_name", "camera_matrix",
                      "distortion_model", "distortion_coefficients", "rectification_matrix",
                      "projection_matrix"});
  for (const char* key : {"image_width", "image_height", "camera_matrix"}) {
    if (!root.Has(key)) root.Fail(key, "missing required key");
  }
  CameraInfoData info;
  info.width = root.Int("image_width", 0, 2, 4096);
  info.height = root.Int("image_height", 0, 2, 4096);
  info.camera_name = root.String("camera_name", "");
  const std::vector<double> k = Matrix(root, "camera_matrix", 3, 3);
  std::copy(k.begin(), k.end(), info.k.begin());
  info.distortion_model = root.String("distortion_model", "");
  if (root.Has("distortion_model") && std::find(kKnownModels.begin(), kKnownModels.end(),
                                                info.distortion_model) == kKnownModels.end()) {
    root.Fail("distortion_model", "unknown distortion model '" + info.distortion_model +
                                      "' (known: plumb_bob, rational_polynomial, equidistant)");
  }
  if (root.Has("distortion_coefficients")) {
    int rows = 0;
    int cols = 0;
    info.d = Matrix(root, "distortion_coefficients", 0, 0, &rows, &cols);
    if (rows > 1 && cols > 1) {
      root.Fail("distortion_coefficients",
                std::to_string(rows) + "x" + std::to_string(cols) + ", expected one row");
    }
  }
  if (!info.d.empty() && !root.Has("distortion_model")) {
    root.Fail("distortion_model", "missing, and distortion_coefficients has coefficients");
  }
  if (root.Has("rectification_matrix")) Matrix(root, "rectification_matrix", 3, 3);
  if (root.Has("projection_matrix")) Matrix(root, "projection_matrix", 3, 4);
  root.Finish();
  return info;
}

}  // namespace tofguard::hw
