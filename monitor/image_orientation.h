// How a camera image is turned for display so that the operator sees it upright, as a person
// standing behind the camera would: up in the world at the top, the robot's right on the
// right. The sensor may be mounted rotated and the SDK may mirror it, so this is one of the
// eight flips and quarter turns, found from the camera's geometry. Pure.
#pragma once

#include <opencv2/core.hpp>

#include "core/robot_model.h"

namespace tofguard::monitor {

// Sensor pixel (u, v) -> (a, b) = transpose ? (v, u) : (u, v), then x = flip_x ? W' - 1 - a : a
// and y = flip_y ? H' - 1 - b : b on the display image of W' x H' pixels.
struct ImageOrientation {
  bool transpose = false;
  bool flip_x = false;
  bool flip_y = false;
  friend bool operator==(const ImageOrientation&, const ImageOrientation&) = default;
};

ImageOrientation UprightOrientation(const CameraConfig& camera);

cv::Size DisplaySize(cv::Size sensor, ImageOrientation orientation);
cv::Point SensorToDisplay(cv::Point uv, cv::Size sensor, ImageOrientation orientation);
cv::Point DisplayToSensor(cv::Point xy, cv::Size sensor, ImageOrientation orientation);
// *display = the sensor image as displayed (src and display must differ).
void OrientImage(const cv::Mat& sensor_image, ImageOrientation orientation, cv::Mat* display);

}  // namespace tofguard::monitor
