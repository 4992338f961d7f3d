#include "monitor/image_orientation.h"

#include <cmath>

namespace tofguard::monitor {

ImageOrientation UprightOrientation(const CameraConfig& camera) {
  const CameraIntrinsics& in = camera.intrinsics;
  const Eigen::Matrix3d r = camera.mount.Rotation();
  const double cu = 0.5 * (in.width - 1);
  const double cv = 0.5 * (in.height - 1);
  const Eigen::Vector3d axis = r * PixelRayBody(in, cu, cv);
  // The viewer's right and down, perpendicular to the optical axis, in the base frame (z up).
  Eigen::Vector3d right = axis.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-6) right = -Eigen::Vector3d::UnitY();  // looking straight up or down
  right.normalize();
  const Eigen::Vector3d down = axis.cross(right).normalized();
  const Eigen::Vector3d du = r * PixelRayBody(in, cu + 1.0, cv) - axis;  // one column on
  const Eigen::Vector3d dv = r * PixelRayBody(in, cu, cv + 1.0) - axis;  // one row down
  ImageOrientation o;
  o.transpose = std::abs(dv.dot(right)) > std::abs(du.dot(right));
  const Eigen::Vector3d& along_x = o.transpose ? dv : du;
  const Eigen::Vector3d& along_y = o.transpose ? du : dv;
  o.flip_x = along_x.dot(right) < 0.0;
  o.flip_y = along_y.dot(down) < 0.0;
  return o;
}

cv::Size DisplaySize(cv::Size sensor, ImageOrientation o) {
  return o.transpose ? cv::Size(sensor.height, sensor.width) : sensor;
}

cv::Point SensorToDisplay(cv::Point uv, cv::Size sensor, ImageOrientation o) {
  const cv::Size d = DisplaySize(sensor, o);
  cv::Point p = o.transpose ? cv::Point(uv.y, uv.x) : uv;
  if (o.flip_x) p.x = d.width - 1 - p.x;
  if (o.flip_y) p.y = d.height - 1 - p.y;
  return p;
}

cv::Point DisplayToSensor(cv::Point xy, cv::Size sensor, ImageOrientation o) {
  const cv::Size d = DisplaySize(sensor, o);
  cv::Point p = xy;
  if (o.flip_x) p.x = d.width - 1 - p.x;
  if (o.flip_y) p.y = d.height - 1 - p.y;
  return o.transpose ? cv::Point(p.y, p.x) : p;
}

void OrientImage(const cv::Mat& sensor_image, ImageOrientation o, cv::Mat* display) {
  if (o.transpose) {
    cv::transpose(sensor_image, *display);
  } else {
    sensor_image.copyTo(*display);
  }
  if (o.flip_x && o.flip_y) {
    cv::flip(*display, *display, -1);
  } else if (o.flip_x) {
    cv::flip(*display, *display, 1);
  } else if (o.flip_y) {
    cv::flip(*display, *display, 0);
  }
}

}  // namespace tofguard::monitor
