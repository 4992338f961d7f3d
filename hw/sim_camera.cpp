#include "hw/sim_camera.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "hw/counter_noise.h"

namespace tofguard::hw {

namespace {

// A ray leaving a surface starts this far beyond it (0.1 um), so it cannot meet that surface
// again through rounding.
constexpr double kSurfaceEpsilon_m = 1e-7;
// A point counts as seen by the LED if the shadow ray meets it within this distance.
constexpr double kShadowTolerance_m = 1e-6;
// Transmissive walls a sub-ray passes through at most (a bottle in front of a cup...).
constexpr int kMaxCrossings = 4;
// The amplitude term's log ratio is clamped here: a pixel 20 times weaker than the reference
// is far beyond any dL threshold already.
constexpr double kMaxAmplitudeLog = 3.0;
// The frame jitter's sd is given at this integration time.
constexpr double kJitterReferenceIntegration_s = 450e-6;

void CheckIntegration(double seconds) {
  if (!(seconds > 0.0 && seconds <= kMaxIntegrationTime_s)) {
    throw std::invalid_argument("integration time " + std::to_string(seconds * 1e6) +
                                " us is outside (0, 5000] us (PMD O3)");
  }
}

// The normal of a hit, turned to face where the ray came from.
Eigen::Vector3d FacingNormal(const Eigen::Vector3d& normal, const Eigen::Vector3d& dir) {
  return normal.dot(dir) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

}  // namespace

SimTofCamera::SimTofCamera(const CameraConfig& config, std::shared_ptr<const Scene> scene,
                           const SimOptions& options)
    : config_(config),
      scene_(std::move(scene)),
      options_(options),
      integration_s_(config.integration_s),
      unambiguous_range_m_(UnambiguousRange(config.modulation_hz)),
      phase_per_m_(2.0 * M_PI / unambiguous_range_m_),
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

  const Eigen::Matrix3d base_from_body = config_.mount.Rotation();
  axis_ = base_from_body * Eigen::Vector3d::UnitX();

  // Direct, transmitted and mirrored returns of every sub-ray, on a stratified sub-pixel grid:
  // offsets (k + 1/2) / n - 1/2 of a pixel along each axis.
  const int n = options_.samples_per_pixel;
  const double gain = options_.signal_gain_per_s / sub_rays_per_pixel_;
  response_.assign(static_cast<size_t>(width_) * height_, Response{});
  std::vector<DirectHit> direct;
  direct.reserve(response_.size() * sub_rays_per_pixel_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const int pixel = v * width_ + u;
      for (int sv = 0; sv < n; ++sv) {
        for (int su = 0; su < n; ++su) {
          const double du = (su + 0.5) / n - 0.5;
          const double dv = (sv + 0.5) / n - 0.5;
          const Eigen::Vector3d ray =
              base_from_body * PixelRayBody(config_.intrinsics, u + du, v + dv);
          DirectHit hit{pixel, {}, {}, 0.0, 0.0};
          TraceSubRay(ray, gain, &response_[pixel], &hit);
          if (hit.weight > 0.0) direct.push_back(hit);
        }
      }
    }
  }
  if (options_.multipath_gain > 0.0) {
    AddMultipath(direct);
    if (!scene_->mirror_faces().empty()) AddMirrorImages(direct);
  }
  if (options_.scatter_fraction > 0.0) Scatter();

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

double SimTofCamera::Illumination(const Eigen::Vector3d& unit_dir) const {
  const double c = unit_dir.dot(axis_);
  if (c <= 0.0) return 0.0;
  return options_.illumination_cos_power == 0.0 ? 1.0
                                                : std::pow(c, options_.illumination_cos_power);
}

void SimTofCamera::AddReturn(double amplitude, double range_m, Response* r) const {
  const double phi = phase_per_m_ * range_m;
  r->re += amplitude * std::cos(phi);
  r->im += amplitude * std::sin(phi);
  r->signal += amplitude;
}

void SimTofCamera::TraceSubRay(const Eigen::Vector3d& dir, double gain, Response* r,
                               DirectHit* direct) const {
  const double lit_gain = gain * Illumination(dir);
  const double max_range_m = options_.max_range_m;
  Eigen::Vector3d origin = origin_m_;
  double offset_m = 0.0;    // range from the camera to `origin`
  double round_trip = 1.0;  // share of the light surviving the walls passed, there and back
  for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
    const RayHit hit = scene_->Cast(origin, dir, max_range_m - offset_m);
    if (!hit.hit) return;
    const Surface& f = hit.surface;
    const double range_m = offset_m + hit.range_m;
    if (f.reflectivity > 0.0) {
      const double cos_incidence = std::abs(hit.normal.dot(dir));
      AddReturn(lit_gain * round_trip * f.reflectivity * cos_incidence / (range_m * range_m),
                range_m, r);
      if (crossing == 0) {
        *direct = {direct->pixel, hit.point, FacingNormal(hit.normal, dir), gain * f.reflectivity,
                   range_m};
      }
    }
    if (f.specular()) {
      // The mirrored ray, from the mirror's side the light came from.
      const Eigen::Vector3d n = FacingNormal(hit.normal, dir);
      const Eigen::Vector3d mirrored = dir - 2.0 * dir.dot(n) * n;
      const RayHit far =
          scene_->Cast(hit.point + kSurfaceEpsilon_m * mirrored, mirrored, max_range_m - range_m);
      if (!far.hit || far.surface.reflectivity <= 0.0) return;
      const double rho = far.surface.reflectivity;
      const double spec = f.specular_reflectance;
      const double path_m = range_m + far.range_m;
      // Lit back through the mirror: the mirror image of the LED is path_m away.
      AddReturn(lit_gain * round_trip * spec * spec * rho * std::abs(far.normal.dot(mirrored)) /
                    (path_m * path_m),
                path_m, r);
      // Lit by the LED directly, if it sees the point.
      const Eigen::Vector3d to_far = far.point - origin_m_;
      const double led_m = to_far.norm();
      const Eigen::Vector3d led_dir = to_far / led_m;
      const RayHit shadow = scene_->Cast(origin_m_, led_dir, led_m + kShadowTolerance_m);
      if (shadow.hit && std::abs(shadow.range_m - led_m) < kShadowTolerance_m) {
        AddReturn(gain * Illumination(led_dir) * round_trip * spec * rho *
                      std::abs(far.normal.dot(led_dir)) / (led_m * led_m),
                  0.5 * (path_m + led_m), r);
      }
      return;
    }
    if (!f.transmissive()) return;
    // The inside of the back wall, then whatever lies behind it.
    const double tau = f.transmittance;
    const double exit_m = offset_m + hit.exit_range_m;
    if (f.reflectivity > 0.0 && hit.exit_range_m > hit.range_m) {
      AddReturn(lit_gain * round_trip * f.reflectivity * tau * tau *
                    std::abs(hit.exit_normal.dot(dir)) / (exit_m * exit_m),
                exit_m, r);
    }
    round_trip *= tau * tau * tau * tau;
    // An object's bottom rests on the ground: light leaving through it lands right there (a
    // ray continued from just below the ground would see nothing).
    const Eigen::Vector3d exit_point = origin_m_ + exit_m * dir;
    if (hit.exit_normal.z() < -0.5 &&
        std::abs(exit_point.z() - scene_->GroundHeightAt(exit_point.x(), exit_point.y())) <
            kShadowTolerance_m) {
      AddReturn(lit_gain * round_trip * scene_->spec().floor.reflectivity * std::abs(dir.z()) /
                    (exit_m * exit_m),
                exit_m, r);
      return;
    }
    offset_m = exit_m + kSurfaceEpsilon_m;
    origin = exit_point + kSurfaceEpsilon_m * dir;
  }
}

void SimTofCamera::AddMultipath(const std::vector<DirectHit>& direct) {
  // The bouncing surfaces: one patch per block of pixels, where the block's centre ray lands.
  struct Patch {
    Eigen::Vector3d point;
    Eigen::Vector3d normal;  // facing the camera
    double weight;           // gain * LED profile * rho * Omega / pi
    double area_over_pi;     // patch area on the surface / pi, m^2: the near-field limit
    double range_m;
  };
  const Eigen::Matrix3d base_from_body = config_.mount.Rotation();
  const double pixel_solid_angle =
      1.0 / (config_.intrinsics.fx() * config_.intrinsics.fy());  // on the axis, sr
  // The patch size is in pixels of the O3's 64 columns: at other resolutions it keeps its angle,
  // so the cost stays that of a 64-column image (a 640 x 480 camera would otherwise pair every
  // sub-ray with 77,000 patches).
  const int b =
      std::max(1, static_cast<int>(std::lround(options_.multipath_patch_px * width_ / 64.0)));
  std::vector<Patch> patches;
  // The LED lights more than the lens sees: the patches cover twice the image's width and
  // height (the beam profile weights them down towards the edges).
  for (int v0 = -height_ / 2; v0 < height_ + height_ / 2; v0 += b) {
    for (int u0 = -width_ / 2; u0 < width_ + width_ / 2; u0 += b) {
      const int bw = std::min(b, width_ + width_ / 2 - u0);
      const int bh = std::min(b, height_ + height_ / 2 - v0);
      const Eigen::Vector3d ray =
          base_from_body *
          PixelRayBody(config_.intrinsics, u0 + 0.5 * (bw - 1), v0 + 0.5 * (bh - 1));
      const RayHit hit = scene_->Cast(origin_m_, ray, options_.max_range_m);
      if (!hit.hit || hit.surface.reflectivity <= 0.0) continue;
      const double c = ray.dot(axis_);
      const double omega = bw * bh * pixel_solid_angle * c * c * c;
      const double cos_incidence = std::max(std::abs(hit.normal.dot(ray)), 1e-3);
      patches.push_back(
          {hit.point, FacingNormal(hit.normal, ray),
           options_.multipath_gain * Illumination(ray) * hit.surface.reflectivity * omega / M_PI,
           omega * hit.range_m * hit.range_m / cos_incidence / M_PI, hit.range_m});
    }
  }
  // Every direct point P, lit by every patch Q that faces it and that it faces.
  for (const DirectHit& p : direct) {
    double re = 0.0;
    double im = 0.0;
    double sum = 0.0;
    for (const Patch& q : patches) {
      const Eigen::Vector3d pq = q.point - p.point;
      const double cos_q = -q.normal.dot(pq);  // times |pq|
      if (cos_q <= 0.0) continue;
      const double cos_p = p.normal.dot(pq);
      if (cos_p <= 0.0) continue;
      const double d2 = pq.squaredNorm();
      const double d = std::sqrt(d2);
      const double f = q.weight * cos_q * cos_p / (d2 * (d2 + q.area_over_pi));
      const double phi = 0.5 * phase_per_m_ * (q.range_m + d + p.range_m);
      re += f * std::cos(phi);
      im += f * std::sin(phi);
      sum += f;
    }
    Response& r = response_[p.pixel];
    r.re += p.weight * re;
    r.im += p.weight * im;
    r.signal += p.weight * sum;
  }
}

void SimTofCamera::AddMirrorImages(const std::vector<DirectHit>& direct) {
  const Eigen::Vector3d& led = origin_m_;
  for (const MirrorFace& mirror : scene_->mirror_faces()) {
    const double led_side = mirror.normal.dot(led) - mirror.offset;
    if (led_side <= 0.0) continue;  // the LED is behind this face
    const Eigen::Vector3d image = led - 2.0 * led_side * mirror.normal;
    for (const DirectHit& p : direct) {
      const double p_side = mirror.normal.dot(p.point) - mirror.offset;
      if (p_side <= kShadowTolerance_m) continue;
      // Where the light from the image towards P meets the mirror, on the face?
      const Eigen::Vector3d to_p = p.point - image;
      const double t = (mirror.offset - mirror.normal.dot(image)) / mirror.normal.dot(to_p);
      const Eigen::Vector3d x = image + t * to_p;
      if (!mirror.Contains(x)) continue;
      const double cos_p = p.normal.dot(-to_p);  // times |to_p|
      if (cos_p <= 0.0) continue;
      // The LED must see x on this mirror, and x must see P.
      const Eigen::Vector3d led_to_x = x - led;
      const double led_m = led_to_x.norm();
      const Eigen::Vector3d led_dir = led_to_x / led_m;
      const RayHit first = scene_->Cast(led, led_dir, led_m + kShadowTolerance_m);
      if (!first.hit || first.object_id != mirror.object_id ||
          std::abs(first.range_m - led_m) > kShadowTolerance_m) {
        continue;
      }
      const Eigen::Vector3d x_to_p = p.point - x;
      const double leg_m = x_to_p.norm();
      const RayHit blocker = scene_->Cast(x + kSurfaceEpsilon_m * x_to_p / leg_m, x_to_p / leg_m,
                                          leg_m - 2.0 * kShadowTolerance_m);
      if (blocker.hit) continue;
      const double image_m = to_p.norm();
      AddReturn(options_.multipath_gain * p.weight * mirror.reflectance * Illumination(led_dir) *
                    cos_p / (image_m * image_m * image_m),
                0.5 * (image_m + p.range_m), &response_[p.pixel]);
    }
  }
}

void SimTofCamera::Scatter() {
  // Separable Gaussian, normalised over its full support: light the kernel carries past the
  // image edge is lost, none comes in from outside the field of view.
  // In pixels of the O3's 64 columns, like the multipath patches: the point-spread function has
  // an angular size.
  const double sigma = options_.scatter_sigma_px * width_ / 64.0;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  double total = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
    total += kernel[k + radius];
  }
  for (double& k : kernel) k /= total;

  const size_t count = response_.size();
  std::vector<Response> rows(count);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      Response& out = rows[v * width_ + u];
      for (int k = std::max(-radius, -u); k <= std::min(radius, width_ - 1 - u); ++k) {
        const Response& in = response_[v * width_ + u + k];
        const double w = kernel[k + radius];
        out.re += w * in.re;
        out.im += w * in.im;
        out.signal += w * in.signal;
      }
    }
  }
  const double s = options_.scatter_fraction;
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      Response spread;
      for (int k = std::max(-radius, -v); k <= std::min(radius, height_ - 1 - v); ++k) {
        const Response& in = rows[(v + k) * width_ + u];
        const double w = kernel[k + radius];
        spread.re += w * in.re;
        spread.im += w * in.im;
        spread.signal += w * in.signal;
      }
      Response& r = response_[v * width_ + u];
      r.re = (1.0 - s) * r.re + s * spread.re;
      r.im = (1.0 - s) * r.im + s * spread.im;
      r.signal = (1.0 - s) * r.signal + s * spread.signal;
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
  StampFrame(config_.sensor_id, cycle, timing, frame);
  frame->integration_s = integration_s_;
  frame->flags = timing.overlap ? kFrameExposureOverlap : 0u;

  const double L = unambiguous_range_m_;
  const double k = phase_per_m_;
  const double T = integration_s_;
  const double ambient = options_.ambient_per_s * T;
  const double saturation = options_.saturation_intensity;
  // Eq. 4.2 without the pixel's values: dL = dl_factor * sqrt(I) / A.
  const double dl_factor = L / std::sqrt(8.0) / 2.0;
  // The whole frame's common offset: latency plus this frame's jitter.
  const double frame_offset_m =
      options_.latency_offset_m +
      options_.frame_jitter_m * std::sqrt(kJitterReferenceIntegration_s / T) *
          CounterGaussian(config_.seed, NoiseStream::kFrameJitter, cycle, 0);
  // The other camera's light: phase images 0 and 2 make the real part, 1 and 3 the imaginary.
  const auto& lit = timing.overlap_fraction;
  const double ratio = options_.interference_ratio;
  const double lit_re = ratio * 0.5 * (lit[0] + lit[2]);
  const double lit_im = ratio * 0.5 * (lit[1] + lit[3]);
  const double lit_dc = ratio * 0.25 * (lit[0] + lit[1] + lit[2] + lit[3]);
  const bool interfered = lit_dc > 0.0;
  double cos_offset = 1.0;
  double sin_offset = 0.0;
  if (interfered) {
    const double offset =
        2.0 * M_PI * UnitInterval(CounterHash(config_.seed, NoiseStream::kInterference, cycle, 0));
    cos_offset = std::cos(offset);
    sin_offset = std::sin(offset);
  }

  bool any_saturated = false;
  const Response* response = response_.data();
  for (int v = 0; v < height_; ++v) {
    float* distance_row = frame->distance_m[v];
    float* amplitude_row = frame->amplitude[v];
    float* intensity_row = frame->intensity[v];
    for (int u = 0; u < width_; ++u, ++response) {
      double re = T * response->re;  // phasor sum S = re + i im
      double im = T * response->im;
      double signal = T * response->signal;
      if (interfered) {
        const double other_re = re * cos_offset - im * sin_offset;
        const double other_im = re * sin_offset + im * cos_offset;
        re += lit_re * other_re;
        im += lit_im * other_im;
        signal += lit_dc * signal;
      }
      const double intensity = signal + ambient;
      if (intensity > saturation) {
        any_saturated = true;
        distance_row[u] = kNaN;
        amplitude_row[u] = 0.0f;
        intensity_row[u] = static_cast<float>(saturation);
        continue;
      }
      intensity_row[u] = static_cast<float>(intensity);
      const double amplitude = std::hypot(re, im);
      if (!(amplitude > 0.0)) {
        distance_row[u] = kNaN;
        amplitude_row[u] = 0.0f;
        continue;
      }
      // The systematic error, from the noise-free signal.
      double phase = std::atan2(im, re);
      if (phase < 0.0) phase += 2.0 * M_PI;
      const double amplitude_log = std::clamp(std::log(options_.amplitude_reference / amplitude),
                                              -kMaxAmplitudeLog, kMaxAmplitudeLog);
      const double systematic_m =
          frame_offset_m + fixed_offset_m_(v, u) +
          options_.wiggling_amplitude_m * std::sin(4.0 * phase + options_.wiggling_phase_rad) +
          options_.amplitude_bias_m * amplitude_log;
      // I/Q noise of sd sigma moves the phase by sigma / A rad, the range by L / (2 pi) * that.
      const uint64_t pixel = static_cast<uint64_t>(v) * width_ + u;
      const double range_sd = options_.noise_scale * dl_factor * std::sqrt(intensity) / amplitude;
      const double sigma_iq = range_sd * k * amplitude;
      double g0 = 0.0;
      double g1 = 0.0;
      CounterGaussianPair(config_.seed, NoiseStream::kRangeNoise, cycle, pixel, &g0, &g1);
      re += sigma_iq * g0;
      im += sigma_iq * g1;
      phase = std::atan2(im, re);
      if (phase < 0.0) phase += 2.0 * M_PI;
      double distance = phase / k + systematic_m;
      distance -= L * std::floor(distance / L);  // the offsets may leave [0, L)
      distance_row[u] = static_cast<float>(distance);
      amplitude_row[u] = static_cast<float>(std::hypot(re, im));
    }
  }
  if (any_saturated) frame->flags |= kFrameSaturated;
  return true;
}

}  // namespace tofguard::hw
