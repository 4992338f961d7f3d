#include "hw/sim_camera.h"

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "hw/counter_noise.h"

namespace tofguard::hw {

namespace {

void CheckIntegration(double seconds) {
  if (!(seconds > 0.0 && seconds <= kMaxIntegrationTime_s)) {
    throw std::invalid_argument("integration time " + std::to_string(seconds * 1e6) +
                                " us is outside (0, 5000] us (PMD O3)");
  }
}

}  // namespace

SimTofCamera::SimTofCamera(const CameraConfig& config, std::shared_ptr<const Scene> scene,
                           const SimOptions& options)
    : config_(config),
      scene_(std::move(scene)),
      options_(options),
      integration_s_(config.integration_s),
      unambiguous_range_m_(UnambiguousRange(config.modulation_hz)),
      width_(config.intrinsics.width),
      height_(config.intrinsics.height),
      sub_rays_per_pixel_(options.samples_per_pixel * options.samples_per_pixel),
      origin_m_(config.mount.Translation()) {
  if (!scene_) throw std::invalid_argument("SimTofCamera: no scene");
  const std::string problem = options_.Validate();
  if (!problem.empty()) throw std::invalid_argument("SimTofCamera: " + problem);
  if (!(config.modulation_hz > 0.0)) throw std::invalid_argument("SimTofCamera: modulation");
  if (width_ < 1 || height_ < 1) throw std::invalid_argument("SimTofCamera: image size");
  CheckIntegration(integration_s_);

  // Stratified sub-pixel grid: offsets (k + 1/2) / n - 1/2 of a pixel along each axis.
  const int n = options_.samples_per_pixel;
  const Eigen::Matrix3d base_from_body = config_.mount.Rotation();
  sub_rays_.reserve(static_cast<size_t>(width_) * height_ * sub_rays_per_pixel_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      for (int sv = 0; sv < n; ++sv) {
        for (int su = 0; su < n; ++su) {
          const double du = (su + 0.5) / n - 0.5;
          const double dv = (sv + 0.5) / n - 0.5;
          sub_rays_.push_back(base_from_body * PixelRayBody(config_.intrinsics, u + du, v + dv));
        }
      }
    }
  }

  fixed_offset_m_.create(height_, width_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const uint64_t pixel = static_cast<uint64_t>(v) * width_ + u;
      fixed_offset_m_(v, u) =
          static_cast<float>(options_.fixed_pattern_sd_m *
                             CounterGaussian(config_.seed, NoiseStream::kFixedPattern, 0, pixel));
    }
  }
}

void SimTofCamera::SetIntegrationTime(double seconds) {
  CheckIntegration(seconds);
  integration_s_ = seconds;
}

void SimTofCamera::SetFrameRate(double hz) {
  if (!(hz > 0.0 && hz <= kMaxTofFrameRate_hz)) {
    throw std::invalid_argument("frame rate " + std::to_string(hz) +
                                " Hz is outside (0, 25] Hz (PMD O3)");
  }
  frame_rate_hz_ = hz;
}

bool SimTofCamera::Acquire(uint64_t cycle, const ExposureTiming& timing, TofFrame* frame) {
  try {
    frame->distance_m.create(height_, width_);
    frame->amplitude.create(height_, width_);
    frame->intensity.create(height_, width_);
  } catch (const std::exception&) {
    return false;  // out of memory: the camera delivered no frame
  }
  frame->sensor_id = config_.sensor_id;
  frame->cycle = cycle;
  frame->trigger_ns = timing.trigger_ns;
  frame->exposure_start_ns = timing.exposure_start_ns;
  frame->exposure_end_ns = timing.exposure_end_ns;
  frame->ready_ns = timing.ready_ns;
  frame->integration_s = integration_s_;
  frame->flags = timing.overlap ? kFrameExposureOverlap : 0u;

  const double L = unambiguous_range_m_;
  const double phase_per_m = 2.0 * M_PI / L;  // 4 pi f / c
  const double gain = options_.signal_gain_per_s * integration_s_ / sub_rays_per_pixel_;
  const double ambient = options_.ambient_per_s * integration_s_;
  // Eq. 4.2 without the pixel's values: dL = dl_factor * sqrt(I) / A.
  const double dl_factor = L / std::sqrt(8.0) / 2.0;
  const double max_range_m = options_.max_range_m;

  const Eigen::Vector3d* ray = sub_rays_.data();
  for (int v = 0; v < height_; ++v) {
    float* distance_row = frame->distance_m[v];
    float* amplitude_row = frame->amplitude[v];
    float* intensity_row = frame->intensity[v];
    for (int u = 0; u < width_; ++u) {
      double re = 0.0;  // phasor sum S = re + i im
      double im = 0.0;
      double signal = 0.0;  // sum of the returns' amplitudes: their share of the intensity
      for (int k = 0; k < sub_rays_per_pixel_; ++k, ++ray) {
        const RayHit hit = scene_->Cast(origin_m_, *ray, max_range_m);
        if (!hit.hit || hit.reflectivity <= 0.0) continue;
        const double cos_incidence = std::abs(hit.normal.dot(*ray));
        const double a = gain * hit.reflectivity * cos_incidence / (hit.range_m * hit.range_m);
        const double phi = phase_per_m * hit.range_m;
        re += a * std::cos(phi);
        im += a * std::sin(phi);
        signal += a;
      }
      const double intensity = signal + ambient;
      intensity_row[u] = static_cast<float>(intensity);
      const double amplitude = std::hypot(re, im);
      if (!(amplitude > 0.0)) {
        distance_row[u] = kNaN;
        amplitude_row[u] = 0.0f;
        continue;
      }
      // I/Q noise of sd sigma moves the phase by sigma / A rad, the range by L / (2 pi) * that.
      const uint64_t pixel = static_cast<uint64_t>(v) * width_ + u;
      const double range_sd = options_.noise_scale * dl_factor * std::sqrt(intensity) / amplitude;
      const double sigma_iq = range_sd * phase_per_m * amplitude;
      double g0 = 0.0;
      double g1 = 0.0;
      CounterGaussianPair(config_.seed, NoiseStream::kRangeNoise, cycle, pixel, &g0, &g1);
      re += sigma_iq * g0;
      im += sigma_iq * g1;
      double phase = std::atan2(im, re);
      if (phase < 0.0) phase += 2.0 * M_PI;
      double distance = phase / phase_per_m + fixed_offset_m_(v, u);
      distance -= L * std::floor(distance / L);  // the fixed offset may leave [0, L)
      distance_row[u] = static_cast<float>(distance);
      amplitude_row[u] = static_cast<float>(std::hypot(re, im));
    }
  }
  return true;
}

}  // namespace tofguard::hw
