#include "monitor/pixel_readout.h"

#include <cmath>

namespace tofguard::monitor {

namespace {

bool Inside(const cv::Mat& m, int u, int v) { return u >= 0 && v >= 0 && u < m.cols && v < m.rows; }

}  // namespace

std::optional<PixelReadout> ReadPixel(const robot::CycleSnapshot& snapshot,
                                      const PixelGeometry& geometry, int camera, int u, int v) {
  if (!snapshot.valid || camera < 0 || camera >= snapshot.camera_count()) return std::nullopt;
  const TofFrame& f = snapshot.frames[camera];
  const CameraResult& r = snapshot.results[camera];
  if (!Inside(f.distance_m, u, v) || !Inside(r.distance_m, u, v) || !Inside(geometry.ray, u, v)) {
    return std::nullopt;
  }
  PixelReadout p;
  p.camera = camera;
  p.u = u;
  p.v = v;
  p.distance_m = f.distance_m(v, u);
  p.smoothed_m = r.distance_m(v, u);
  if (Inside(f.amplitude, u, v)) p.amplitude = f.amplitude(v, u);
  if (Inside(f.intensity, u, v)) p.intensity = f.intensity(v, u);
  if (Inside(r.dl_m, u, v)) p.dl_m = r.dl_m(v, u);
  if (Inside(r.classes, u, v)) p.pixel_class = r.classes(v, u);
  p.floor_range_m = geometry.floor_range_m(v, u);
  if (std::isfinite(p.smoothed_m)) {
    const cv::Vec3f ray = geometry.ray(v, u);
    p.point_m = geometry.origin_m + Eigen::Vector3d(ray[0], ray[1], ray[2]) * p.smoothed_m;
  }
  return p;
}

}  // namespace tofguard::monitor
