// A camera's calibration as ROS describes it (sensor_msgs/CameraInfo): the image size, K and D
// become this project's pinhole (CameraIntrinsics) by one rule, whether they arrive over DDS
// or from a CameraInfo YAML file as camera_calibration_parsers writes it. Pure functions,
// thread-safe; problems are returned (or, for files, thrown as ConfigError naming file, line
// and key).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/robot_model.h"

namespace tofguard::hw {

struct CameraInfoData {
  std::string camera_name;
  int width = 0;
  int height = 0;
  std::array<double, 9> k{};  // row-major 3x3
  std::string distortion_model;
  std::vector<double> d;
};

// Replaces in->width, height, fx/fy/cx/cy, the fields of view and the distortion by `info`'s,
// or returns the problem (and leaves *in as it was): a size outside 2..4096, no positive focal
// lengths, a non-finite coefficient, coefficients beyond k3 that are not 0, or coefficients of a
// model other than plumb_bob (rational_polynomial with only its first five set is plumb_bob).
std::string ApplyCameraInfo(const CameraInfoData& info, CameraIntrinsics* in);

// Parses a CameraInfo YAML file's text (image_width, image_height, camera_name, camera_matrix,
// distortion_model, distortion_coefficients, rectification_matrix, projection_matrix; each
// matrix {rows, cols, data} with rows * cols numbers). `source` names it in errors. Unknown keys,
// a missing key, a matrix whose data has not rows * cols numbers or of the wrong shape, and an
// unknown distortion model are refused. Throws ConfigError.
CameraInfoData ParseCameraInfoYaml(const std::string& text, const std::string& source);

}  // namespace tofguard::hw
