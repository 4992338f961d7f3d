#include "robot/floor_calibration_job.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/yaml_reader.h"
#include "engine/steps.h"
#include "hw/trigger_chain.h"
#include "nodes/plane_fit.h"

namespace tofguard::robot {

namespace {

constexpr double kJudgeDeg = 180.0 / 3.14159265358979323846;

// The plane fit (nodes/plane_fit.h, every valid pixel) and the valid share of `model` for a
// camera with `geometry` and heading yaw: pitch and roll in the camera's heading, the height at
// the points' centre and the RMS distance of the points from the plane.
void MeasurePlane(const nodes::FloorModel& model, const PixelGeometry& geometry, double yaw_rad,
                  CameraCalibrationResult* r) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  std::vector<float> x, y, z;
  x.reserve(model.range_m.total());
  y.reserve(model.range_m.total());
  z.reserve(model.range_m.total());
  for (int v = 0; v < model.range_m.rows; ++v) {
    for (int u = 0; u < model.range_m.cols; ++u) {
      const float range = model.range_m(v, u);
      if (!std::isfinite(range)) continue;
      const cv::Vec3f& ray = geometry.ray(v, u);
      const Eigen::Vector3d p = geometry.origin_m + range * Eigen::Vector3d(ray[0], ray[1], ray[2]);
      x.push_back(static_cast<float>(c * p.x() + s * p.y()));
      y.push_back(static_cast<float>(-s * p.x() + c * p.y()));
      z.push_back(static_cast<float>(p.z()));
    }
  }
  const int n = static_cast<int>(x.size());
  const int pixels = static_cast<int>(model.range_m.total());
  r->valid_share = pixels > 0 ? static_cast<double>(n) / pixels : 0.0;
  nodes::plane_fit::Plane plane{0.0f, 0.0f, 1.0f, 0.0f};
  std::vector<float> weight(n);
  if (n < 3 || !nodes::plane_fit::RefitPlane(x.data(), y.data(), z.data(), n,
                                             std::numeric_limits<float>::infinity(), weight.data(),
                                             &plane)) {
    r->residual_rms_m = kInf;
    return;
  }
  double sum_sq = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  for (int k = 0; k < n; ++k) {
    const double e = plane.a * x[k] + plane.b * y[k] + plane.c * z[k] + plane.d;
    sum_sq += e * e;
    cx += x[k];
    cy += y[k];
  }
  cx /= n;
  cy /= n;
  r->residual_rms_m = std::sqrt(sum_sq / n);
  // z = -(a x + b y + d) / c: the floor's slope along and across the heading.
  r->pitch_deg = std::atan(-plane.a / plane.c) * kJudgeDeg;
  r->roll_deg = std::atan(-plane.b / plane.c) * kJudgeDeg;
  r->height_m = -(plane.a * cx + plane.b * cy + plane.d) / plane.c;
}

std::string Verdict(const CameraCalibrationResult& r, const FloorVerdictLimits& l) {
  char text[160];
  if (r.valid_share < l.min_valid_share) {
    std::snprintf(text, sizeof(text), "valid pixels %.1f %% < %.1f %%", 100.0 * r.valid_share,
                  100.0 * l.min_valid_share);
  } else if (!(r.residual_rms_m <= l.max_residual_rms_m)) {
    std::snprintf(text, sizeof(text), "residual RMS %.1f mm > %.1f mm", 1e3 * r.residual_rms_m,
                  1e3 * l.max_residual_rms_m);
  } else if (std::abs(r.pitch_deg) > l.max_tilt_deg) {
    std::snprintf(text, sizeof(text), "floor pitch %+.1f deg beyond +/-%.1f deg", r.pitch_deg,
                  l.max_tilt_deg);
  } else if (std::abs(r.roll_deg) > l.max_tilt_deg) {
    std::snprintf(text, sizeof(text), "floor roll %+.1f deg beyond +/-%.1f deg", r.roll_deg,
                  l.max_tilt_deg);
  } else if (std::abs(r.height_m) > l.max_height_m) {
    std::snprintf(text, sizeof(text), "floor height %+.1f cm beyond +/-%.1f cm", 1e2 * r.height_m,
                  1e2 * l.max_height_m);
  } else {
    return "pass";
  }
  return text;
}

}  // namespace

void JudgeFloorModel(const nodes::FloorModel& model, const CameraConfig& camera,
                     const FloorVerdictLimits& limits, CameraCalibrationResult* r) {
  r->frames = model.frames;
  MeasurePlane(model, ComputePixelGeometry(camera.intrinsics, camera.mount), camera.mount.yaw_rad,
               r);
  r->verdict = Verdict(*r, limits);
  r->pass = r->verdict == "pass";
}

namespace {

// n frames of one camera through the engine's preprocessing into a model.
nodes::FloorModel CalibrateCamera(const engine::RobotConfig& config, int i, hw::TofCamera* camera,
                                  int n, uint64_t first_cycle, const hw::TriggerChain& chain,
                                  const std::function<void()>& on_frame) {
  const CameraConfig& cam = config.cameras[i];
  const engine::ProcessingOptions& p = config.processing;
  if (camera == nullptr) throw ConfigError("calibrate-floor: camera " + cam.name + " missing");
  try {
    camera->SetIntegrationTime(cam.integration_s);
    camera->SetFrameRate(config.rate_hz);
    camera->SetTriggerMode(config.trigger.mode);
  } catch (const std::exception& e) {
    throw ConfigError(config.source + ": cameras[" + std::to_string(i) + "] (" + cam.name +
                      "): " + e.what());
  }
  nodes::FloorCalibrator calibrator(nodes::FloorModelKey::Of(cam));
  TofFrame frame;
  CameraResult result;
  engine::PreprocessScratch scratch;
  const double unambiguous_m = UnambiguousRange(cam.modulation_hz);
  for (int k = 0; k < n; ++k) {
    const uint64_t cycle = first_cycle + k;
    if (!camera->Acquire(cycle, chain.Timing(cycle).camera[i], &frame) ||
        frame.distance_m.rows != cam.intrinsics.height ||
        frame.distance_m.cols != cam.intrinsics.width) {
      throw ConfigError("calibrate-floor: camera " + cam.name + " delivered no frame");
    }
    // The engine's own preprocessing (no floor model yet: no amplitude correction).
    engine::Preprocess(frame, unambiguous_m, p, nullptr, &scratch, &result);
    calibrator.Add(result.distance_m, result.dl_m, p.uncertainty.threshold_m);
    calibrator.AddAmplitude(frame.amplitude);
    on_frame();
  }
  return calibrator.Finish();
}

}  // namespace

engine::FloorModels CalibrateFloor(const engine::RobotConfig& config,
                                   const std::vector<hw::TofCamera*>& cameras, int frames,
                                   FloorCalibrationReport* report, uint64_t first_cycle,
                                   const std::vector<hw::TofCamera*>* card_cameras,
                                   const FrameProgress& on_frame) {
  const int n = frames > 0 ? frames : config.floor_calibration.frames;
  const hw::TriggerChain chain(config.trigger, config.rate_hz, engine::IntegrationTimes(config));
  const int count = static_cast<int>(config.cameras.size());
  const int total = n * count * (card_cameras != nullptr ? 2 : 1);
  int done = 0;
  const std::function<void()> frame_done = [&] {
    if (on_frame) on_frame(++done, total);
  };
  engine::FloorModels models(count);
  if (report != nullptr) report->cameras.assign(count, {});
  for (int i = 0; i < count; ++i) {
    const CameraConfig& cam = config.cameras[i];
    models[i] = CalibrateCamera(config, i, cameras[i], n, first_cycle, chain, frame_done);
    nodes::AmplitudeSlopeEstimate amplitude;
    if (card_cameras != nullptr) {
      const nodes::FloorModel card =
          CalibrateCamera(config, i, (*card_cameras)[i], n, first_cycle + n, chain, frame_done);
      amplitude = nodes::EstimateAmplitudeSlope(models[i], card);
      models[i].amplitude_slope_m = amplitude.slope_m;
    }
    if (report != nullptr) {
      FloorCalibrationReport::Camera& r = report->cameras[i];
      r.name = cam.name;
      r.frames = n;
      r.pixels = cam.intrinsics.width * cam.intrinsics.height;
      r.invalid_pixels = models[i].InvalidPixels();
      r.card = card_cameras != nullptr;
      r.amplitude = amplitude;
      const PixelGeometry geometry = ComputePixelGeometry(cam.intrinsics, cam.mount);
      r.model_vs_geometry =
          nodes::MeasureRelativeFloorError(models[i].range_m, geometry.floor_range_m);
      double sum = 0.0;
      int count = 0;
      for (int v = 0; v < models[i].sd_m.rows; ++v) {
        for (int u = 0; u < models[i].sd_m.cols; ++u) {
          if (std::isfinite(models[i].sd_m(v, u))) {
            sum += models[i].sd_m(v, u);
            ++count;
          }
        }
      }
      r.mean_sd_m = count > 0 ? sum / count : 0.0;
    }
  }
  return models;
}

std::string FormatFloorCalibrationReport(const FloorCalibrationReport& report) {
  std::string out;
  char line[320];
  for (const FloorCalibrationReport::Camera& c : report.cameras) {
    std::snprintf(line, sizeof(line),
                  "  camera %s: %d frames, %d of %d pixels never valid (%.1f %%), floor reads "
                  "%+.1f %% vs the mount geometry (mean |dev| %.1f %%, max %.1f %%), mean "
                  "per-pixel sd %.1f mm\n",
                  c.name.c_str(), c.frames, c.invalid_pixels, c.pixels,
                  c.pixels > 0 ? 100.0 * c.invalid_pixels / c.pixels : 0.0,
                  100.0 * c.model_vs_geometry.mean_signed, 100.0 * c.model_vs_geometry.mean_abs,
                  100.0 * c.model_vs_geometry.max_abs, 1e3 * c.mean_sd_m);
    out += line;
    if (c.card) {
      if (c.amplitude.slope_m != 0.0f) {
        std::snprintf(line, sizeof(line),
                      "  camera %s: under the card (amplitude %.2f of the floor's, %d pixels) "
                      "the floor reads %+.1f mm per e-fold of amplitude\n",
                      c.name.c_str(), std::exp(-c.amplitude.log_ratio), c.amplitude.pixels,
                      1e3 * c.amplitude.slope_m);
      } else {
        std::snprintf(line, sizeof(line),
                      "  camera %s: the card gave too few reliable pixels (%d) for the amplitude "
                      "slope: no amplitude correction\n",
                      c.name.c_str(), c.amplitude.pixels);
      }
      out += line;
    }
  }
  return out;
}

}  // namespace tofguard::robot
