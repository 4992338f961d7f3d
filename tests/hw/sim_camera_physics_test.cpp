// The simulated camera's error sources, one at a time: materials, multipath, light scattering,
// saturation, interference and the systematic errors (hw/sim_camera.h). Each test starts from
// the ideal camera (IdealSimOptions) and switches on the effect it is about.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot_model.h"
#include "core/yaml_reader.h"
#include "hw/sim_camera.h"
#include "hw_test_util.h"

namespace tofguard::hw {
namespace {

using testing::DefaultCamera;
using testing::ForwardCamera;
using testing::SceneFile;
using testing::SceneFromYaml;

constexpr double kL = 7.49481145;  // c / (2 * 20 MHz)

// The ideal camera without noise.
SimOptions Ideal() {
  SimOptions o = IdealSimOptions();
  o.noise_scale = 0.0;
  return o;
}

TofFrame Render(const CameraConfig& config, std::shared_ptr<const Scene> scene,
                const SimOptions& options, uint64_t cycle = 0, const ExposureTiming& timing = {}) {
  SimTofCamera camera(config, std::move(scene), options);
  TofFrame frame;
  EXPECT_TRUE(camera.Acquire(cycle, timing, &frame));
  return frame;
}

std::shared_ptr<const Scene> SceneNamed(const std::string& file) {
  return std::make_shared<const Scene>(LoadSceneFile(SceneFile(file)));
}

// A wall across the forward camera's view with its near face at x = face_m.
std::string WallAt(double face_m, double reflectivity = 0.5) {
  return "walls:\n  - {x1_m: " + std::to_string(face_m + 0.05) +
         ", y1_m: -20, x2_m: " + std::to_string(face_m + 0.05) +
         ", y2_m: 20, height_m: 20, thickness_m: 0.1, " +
         "reflectivity: " + std::to_string(reflectivity) + "}\n";
}

// A 10 cm thick pane across the forward camera's view, its near face at x = face_m.
std::string PaneAt(double face_m, const std::string& surface) {
  return "boxes:\n  - {x_m: " + std::to_string(face_m + 0.05) +
         ", y_m: 0, size_x_m: 0.1, size_y_m: 40, height_m: 20, " + surface + "}\n";
}

// What a pixel reads for returns (amplitude, range), summed as phasors.
double PhasorRange(const std::vector<std::pair<double, double>>& returns) {
  std::complex<double> sum;
  for (const auto& [a, r] : returns) sum += std::polar(a, 2 * M_PI * r / kL);
  return std::arg(sum) * kL / (2 * M_PI);
}

// Object the centre ray of pixel (v, u) meets.
int ObjectSeen(const Scene& scene, const PixelGeometry& g, int v, int u) {
  const cv::Vec3f r = g.ray(v, u);
  return scene.Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0).object_id;
}

// ---- Materials ----

TEST(SimMaterialTest, SemiTransparentPaneMixesItsRangeWithTheWallBehind) {
  const auto scene = SceneFromYaml("floor: {reflectivity: 0}\n" +
                                   PaneAt(0.95,
                                          "reflectivity: 0.2, material: semi_transparent, "
                                          "transmittance: 0.7") +
                                   WallAt(2.0));
  const TofFrame frame = Render(ForwardCamera(1.0), scene, Ideal());
  // The pane's front (0.2), the inside of its back (0.2 * 0.7^2), the wall (0.5 * 0.7^4).
  const double expected = PhasorRange(
      {{0.2 / (0.95 * 0.95), 0.95}, {0.2 * 0.49 / (1.05 * 1.05), 1.05}, {0.5 * 0.2401 / 4.0, 2.0}});
  EXPECT_NEAR(frame.distance_m(23, 31), expected, 0.003);
  EXPECT_GT(frame.distance_m(23, 31), 1.0);
  EXPECT_LT(frame.distance_m(23, 31), 1.9);
}

TEST(SimMaterialTest, TransparentPaneReadsCloseToTheWallBehind) {
  const auto scene = SceneFromYaml(
      "floor: {reflectivity: 0}\n" +
      PaneAt(0.95, "reflectivity: 0.02, material: transparent, transmittance: 0.9") + WallAt(1.5));
  const TofFrame frame = Render(ForwardCamera(1.0), scene, Ideal());
  const double expected = PhasorRange({{0.02 / (0.95 * 0.95), 0.95},
                                       {0.02 * 0.81 / (1.05 * 1.05), 1.05},
                                       {0.5 * 0.6561 / 2.25, 1.5}});
  EXPECT_NEAR(frame.distance_m(23, 31), expected, 0.003);
  EXPECT_GT(frame.distance_m(23, 31), 1.35);  // much nearer the wall than the pane
}

TEST(SimMaterialTest, MirrorReadsTheRangeOfWhatItReflects) {
  // A mirror 1 m ahead, a matt wall 0.5 m behind the camera: the camera sees the wall in the
  // mirror, 1 + 1.5 m away. The LED cannot light the wall directly (it is behind it).
  const auto scene = SceneFromYaml(
      "floor: {reflectivity: 0}\n"
      "walls:\n"
      "  - {x1_m: 1.05, y1_m: -20, x2_m: 1.05, y2_m: 20, height_m: 20, reflectivity: 0,\n"
      "     material: specular, specular_reflectance: 0.9}\n"
      "  - {x1_m: -0.55, y1_m: -20, x2_m: -0.55, y2_m: 20, height_m: 20, reflectivity: 0.5}\n");
  const TofFrame frame = Render(ForwardCamera(1.0), scene, Ideal());
  EXPECT_NEAR(frame.distance_m(23, 31), 2.5, 0.003);
}

TEST(SimMaterialTest, CookieTinSideReadsWhatItMirrorsAndItsLidIsTooWeakToTrust) {
  const auto scene = SceneNamed("tin.yaml");
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  const TofFrame frame = Render(config, scene, Ideal());
  int side = 0;
  int side_long = 0;
  int lid = 0;
  int lid_weak = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const cv::Vec3f r = g.ray(v, u);
      const RayHit hit = scene->Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0);
      if (scene->ObjectName(hit.object_id) != "cookie_tin") continue;
      if (hit.normal.z() > 0.5) {
        // The lid mirrors the rays up into the empty room: only its weak diffuse part returns.
        ++lid;
        const double dl =
            kL / std::sqrt(8.0) * std::sqrt(frame.intensity(v, u)) / (2.0 * frame.amplitude(v, u));
        lid_weak += dl > 0.4;
      } else {
        // The side mirrors them down onto the floor beside it: farther than the tin.
        ++side;
        side_long += frame.distance_m(v, u) > hit.range_m + 0.01;
      }
    }
  }
  ASSERT_GT(side, 50);
  ASSERT_GT(lid, 50);
  EXPECT_GT(side_long, 0.7 * side);
  EXPECT_GT(lid_weak, 0.9 * lid);
}

TEST(SimMaterialTest, BottleReadsTheFloorBehindItAndOnlyItsCapIsSeen) {
  const auto scene = SceneNamed("bottle.yaml");
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  const TofFrame frame = Render(config, scene, Ideal());
  int body = 0;
  int body_near_floor = 0;
  int cap = 0;
  int cap_seen = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const cv::Vec3f r = g.ray(v, u);
      const RayHit hit = scene->Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0);
      const std::string name = scene->ObjectName(hit.object_id);
      const float d = frame.distance_m(v, u);
      if (name == "bottle") {
        ++body;
        // Nearer the floor behind than the bottle's surface.
        if (std::abs(d - g.floor_range_m(v, u)) < std::abs(d - hit.range_m)) ++body_near_floor;
      }
      if (name == "cap") {
        ++cap;
        if (std::abs(d - hit.range_m) < 0.02) ++cap_seen;
      }
    }
  }
  ASSERT_GT(body, 30);
  EXPECT_GT(body_near_floor, 0.9 * body);
  ASSERT_GT(cap, 0);
  EXPECT_GE(cap_seen, cap / 2);  // the rest are mixed with the floor behind the cap
}

TEST(SimMaterialTest, CupReadsBetweenItsFrontAndTheFloorBehind) {
  const auto scene = SceneNamed("cup.yaml");
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  const TofFrame frame = Render(config, scene, Ideal());
  int cup = 0;
  int between = 0;
  for (int v = 1; v < 47; ++v) {
    for (int u = 1; u < 63; ++u) {
      const cv::Vec3f r = g.ray(v, u);
      const RayHit hit = scene->Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0);
      if (scene->ObjectName(hit.object_id) != "cup") continue;
      // Only pixels inside the cup's outline, not mixed with the floor beside it.
      bool inside = true;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) inside &= ObjectSeen(*scene, g, v + dv, u + du) == 1;
      }
      if (!inside) continue;
      ++cup;
      const float d = frame.distance_m(v, u);
      if (d > hit.range_m + 0.005 && d < g.floor_range_m(v, u)) ++between;
    }
  }
  ASSERT_GT(cup, 10);
  EXPECT_EQ(between, cup);
}

// The cup's wall is calibrated to the thesis's cup (5.1.2, 5.1.3): its readings lay inside set
// A's window (7 % of the floor's range: read as floor), and enough of them beyond set B's 3 %
// for B to detect it. On the ideal camera none of its pixels reads more than 7 % short of the
// floor, and about half more than 3 %.
TEST(SimMaterialTest, CupReadsInsideSetAsWindowAndPartlyBeyondSetBs) {
  const auto scene = SceneNamed("cup.yaml");
  int cup = 0, beyond_3 = 0, beyond_7 = 0;
  for (const bool left : {true, false}) {
    const CameraConfig config = DefaultCamera(left);
    const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
    const TofFrame frame = Render(config, scene, Ideal());
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 64; ++u) {
        if (scene->ObjectName(ObjectSeen(*scene, g, v, u)) != "cup") continue;
        ++cup;
        const double shortfall = 1.0 - frame.distance_m(v, u) / g.floor_range_m(v, u);
        beyond_3 += shortfall > 0.03;
        beyond_7 += shortfall > 0.07;
      }
    }
  }
  ASSERT_GT(cup, 100);
  EXPECT_LE(beyond_7, cup / 50);
  EXPECT_GE(beyond_3, cup * 2 / 5);
  EXPECT_LE(beyond_3, cup * 3 / 4);
}

// ---- Multipath ----

TEST(SimMultipathTest, FlatFloorHasNone) {
  SimOptions with = Ideal();
  with.multipath_gain = 1.0;
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(DefaultCamera(true), scene, with);
  const TofFrame b = Render(DefaultCamera(true), scene, Ideal());
  EXPECT_EQ(std::memcmp(a.distance_m.data, b.distance_m.data, 64 * 48 * sizeof(float)), 0);
}

// Per pixel, what multipath adds to the corner scene's readings, metres.
cv::Mat_<float> CornerLengthening(const std::string& scene_yaml) {
  const auto scene = std::make_shared<const Scene>(ParseScene(scene_yaml, "corner"));
  SimOptions with = Ideal();
  with.multipath_gain = 1.0;
  const TofFrame a = Render(DefaultCamera(true), scene, with);
  const TofFrame b = Render(DefaultCamera(true), scene, Ideal());
  return a.distance_m - b.distance_m;
}

TEST(SimMultipathTest, CornerReadsLongerNeverShorterMostAtTheFootOfTheWalls) {
  const std::string yaml = ReadTextFile(SceneFile("corner.yaml"));
  const auto scene = std::make_shared<const Scene>(ParseScene(yaml, "corner"));
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  const cv::Mat_<float> longer = CornerLengthening(yaml);
  double floor_max = 0.0;
  double wall_max = 0.0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      EXPECT_GE(longer(v, u), -1e-4f) << v << " " << u;
      const cv::Vec3f r = g.ray(v, u);
      const RayHit hit = scene->Cast(g.origin_m, Eigen::Vector3d(r[0], r[1], r[2]), 30.0);
      if (hit.object_id == kGroundId) {
        const double relative = longer(v, u) / hit.range_m;
        floor_max = std::max(floor_max, relative);
        // Floor that reads more than 1.5 % long (beyond a 1 cm RANSAC inlier band) lies
        // within 15 cm of the corner's walls (thesis set C: false obstacles 7 cm in front).
        const double to_wall = (0.65 - hit.point.x() - std::abs(hit.point.y())) / std::sqrt(2.0);
        if (relative > 0.015) {
          EXPECT_LT(to_wall, 0.15) << v << " " << u;
        }
      } else {
        wall_max = std::max<double>(wall_max, longer(v, u));
      }
    }
  }
  EXPECT_GT(floor_max, 0.015);
  EXPECT_LT(floor_max, 0.04);
  EXPECT_GT(wall_max, 0.01);
}

TEST(SimMultipathTest, GlossyWallsLightTheFloorMoreThanMattOnes) {
  std::string matt = ReadTextFile(SceneFile("corner.yaml"));
  for (size_t at; (at = matt.find(", material: specular,\n     specular_reflectance: 0.15")) !=
                  std::string::npos;) {
    matt.erase(at, std::strlen(", material: specular,\n     specular_reflectance: 0.15"));
  }
  const auto scene = SceneNamed("corner.yaml");
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  const cv::Mat_<float> glossy_longer = CornerLengthening(ReadTextFile(SceneFile("corner.yaml")));
  const cv::Mat_<float> matt_longer = CornerLengthening(matt);
  float glossy_max = 0.0f;
  float matt_max = 0.0f;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      if (ObjectSeen(*scene, g, v, u) != kGroundId) continue;
      glossy_max = std::max(glossy_max, glossy_longer(v, u));
      matt_max = std::max(matt_max, matt_longer(v, u));
    }
  }
  EXPECT_GT(matt_max, 0.005f);
  EXPECT_GT(glossy_max, matt_max + 0.002f);
}

// ---- Light scattering ----

TEST(SimScatteringTest, FloorBehindABrightNearCubeReadsNearer) {
  const auto scene = SceneNamed("cube.yaml");
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  SimOptions with = Ideal();
  with.scatter_fraction = 0.03;
  const TofFrame a = Render(config, scene, with);
  const TofFrame b = Render(config, scene, Ideal());
  double sum = 0.0;
  int n = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      if (ObjectSeen(*scene, g, v, u) != kGroundId || g.floor_range_m(v, u) < 0.7f) continue;
      sum += a.distance_m(v, u) - b.distance_m(v, u);
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_LT(sum / n, -0.005);  // the far floor is pulled towards the cube by > 5 mm
}

TEST(SimScatteringTest, ShareIsTheSameAtEveryIntegrationTimeButLongOnesMakeItReliable) {
  const auto scene = SceneNamed("cube.yaml");
  CameraConfig config = DefaultCamera(true);
  SimOptions with = Ideal();
  with.scatter_fraction = 0.03;
  const TofFrame short_exposure = Render(config, scene, with);
  config.integration_s = 1500e-6;
  const TofFrame long_exposure = Render(config, scene, with);
  double max_difference = 0.0;
  cv::minMaxLoc(cv::abs(short_exposure.distance_m - long_exposure.distance_m), nullptr,
                &max_difference);
  EXPECT_LT(max_difference, 1e-5);
  // Eq. 4.2's dL falls as the signal grows: at 1500 us the corrupted far pixels pass a filter
  // that rejected them at 450 us.
  const float dl_short =
      std::sqrt(short_exposure.intensity(40, 40)) / short_exposure.amplitude(40, 40);
  const float dl_long =
      std::sqrt(long_exposure.intensity(40, 40)) / long_exposure.amplitude(40, 40);
  EXPECT_LT(dl_long, dl_short / 1.5f);
}

// ---- Saturation ----

TEST(SimSaturationTest, WhiteWallAt25cmSaturatesAt1500usButNotAt450us) {
  const auto scene = SceneFromYaml("floor: {reflectivity: 0}\n" + WallAt(0.25, 0.9));
  CameraConfig config = ForwardCamera(1.0);
  const SimOptions options;  // the default full well
  const TofFrame at450 = Render(config, scene, options);
  EXPECT_EQ(at450.flags & kFrameSaturated, 0u);
  EXPECT_TRUE(std::isfinite(at450.distance_m(23, 31)));
  config.integration_s = 1500e-6;
  const TofFrame at1500 = Render(config, scene, options);
  EXPECT_NE(at1500.flags & kFrameSaturated, 0u);
  EXPECT_TRUE(std::isnan(at1500.distance_m(23, 31)));
  EXPECT_EQ(at1500.amplitude(23, 31), 0.0f);  // eq. 4.2: dL = inf, unreliable
  EXPECT_FLOAT_EQ(at1500.intensity(23, 31), options.saturation_intensity);
}

TEST(SimSaturationTest, FlatFloorAt450usDoesNotSaturate) {
  const TofFrame frame = Render(DefaultCamera(true), std::make_shared<const Scene>(), SimOptions{});
  EXPECT_EQ(frame.flags & kFrameSaturated, 0u);
}

// ---- Interference ----

ExposureTiming Overlapped(double fraction) {
  ExposureTiming t;
  t.overlap = fraction > 0.0;
  t.overlap_fraction = {fraction, fraction, fraction, fraction};
  return t;
}

TEST(SimInterferenceTest, OverlapAddsTheOtherCamerasLightAtAPhaseThatChangesEveryFrame) {
  SimOptions options = Ideal();
  options.interference_ratio = 0.5;
  const CameraConfig config = DefaultCamera(true);
  SimTofCamera camera(config, std::make_shared<const Scene>(), options);
  TofFrame frame;
  double sum = 0.0;
  double sum2 = 0.0;
  double max_error = 0.0;
  constexpr int kFrames = 40;
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  for (int cycle = 0; cycle < kFrames; ++cycle) {
    ASSERT_TRUE(camera.Acquire(cycle, Overlapped(1.0), &frame));
    EXPECT_NE(frame.flags & kFrameExposureOverlap, 0u);
    const double error = frame.distance_m(24, 32) - g.floor_range_m(24, 32);
    sum += error;
    sum2 += error * error;
    max_error = std::max(max_error, std::abs(error));
  }
  const double sd = std::sqrt(sum2 / kFrames - (sum / kFrames) * (sum / kFrames));
  EXPECT_GT(sd, 0.05);        // errors fan out over frames (SPEC §2) ...
  EXPECT_GT(max_error, 0.2);  // ... by decimetres at half the other camera's light
}

TEST(SimInterferenceTest, NoOverlapNoInterference) {
  SimOptions options = Ideal();
  options.interference_ratio = 0.5;
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(DefaultCamera(true), scene, options, 3, Overlapped(0.0));
  const TofFrame b = Render(DefaultCamera(true), scene, Ideal(), 3);
  EXPECT_EQ(std::memcmp(a.distance_m.data, b.distance_m.data, 64 * 48 * sizeof(float)), 0);
}

TEST(SimInterferenceTest, OnePhaseImageLitDistortsThePhasorUnevenly) {
  SimOptions options = Ideal();
  options.interference_ratio = 0.5;
  const auto scene = std::make_shared<const Scene>();
  ExposureTiming first_image;
  first_image.overlap = true;
  first_image.overlap_fraction = {1.0, 0.0, 0.0, 0.0};
  const CameraConfig config = DefaultCamera(true);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  double max_error = 0.0;
  for (int cycle = 0; cycle < 10; ++cycle) {
    const TofFrame f = Render(config, scene, options, cycle, first_image);
    max_error =
        std::max<double>(max_error, std::abs(f.distance_m(24, 32) - g.floor_range_m(24, 32)));
  }
  EXPECT_GT(max_error, 0.02);
}

// ---- Systematic errors ----

TEST(SimSystematicTest, WigglingIsMinusSinOfFourTimesThePhase) {
  SimOptions options = Ideal();
  options.wiggling_amplitude_m = 0.02;
  for (double d : {0.5, 0.8, 1.1, 1.4, 1.9}) {
    const auto scene = SceneFromYaml("floor: {reflectivity: 0}\n" + WallAt(d));
    const TofFrame frame = Render(ForwardCamera(1.0), scene, options);
    const TofFrame ideal = Render(ForwardCamera(1.0), scene, Ideal());
    const double phase = 2 * M_PI * ideal.distance_m(23, 31) / kL;
    EXPECT_NEAR(frame.distance_m(23, 31) - ideal.distance_m(23, 31), -0.02 * std::sin(4 * phase),
                2e-5)
        << d;
  }
}

TEST(SimSystematicTest, WeakPixelsReadShorterThanBrightOnes) {
  SimOptions options = Ideal();
  options.amplitude_bias_m = -0.02;
  const TofFrame bright = Render(
      ForwardCamera(1.0), SceneFromYaml("floor: {reflectivity: 0}\n" + WallAt(1.0, 0.9)), options);
  const TofFrame dark = Render(
      ForwardCamera(1.0), SceneFromYaml("floor: {reflectivity: 0}\n" + WallAt(1.0, 0.1)), options);
  // -0.02 m per e-fold of amplitude: 9 times weaker reads 0.02 * ln 9 = 4.4 cm shorter.
  EXPECT_NEAR(dark.distance_m(23, 31) - bright.distance_m(23, 31), -0.02 * std::log(9.0), 1e-4);
}

TEST(SimSystematicTest, DefaultSystematicErrorIsTheSameEveryFrameAndMakesTheFloorShort) {
  SimOptions options;
  options.noise_scale = 0.0;
  options.frame_jitter_m = 0.0;
  const CameraConfig config = DefaultCamera(true);
  const auto scene = std::make_shared<const Scene>();
  const TofFrame a = Render(config, scene, options, 1);
  const TofFrame b = Render(config, scene, options, 2);
  EXPECT_EQ(std::memcmp(a.distance_m.data, b.distance_m.data, 64 * 48 * sizeof(float)), 0);
  const PixelGeometry g = ComputePixelGeometry(config.intrinsics, config.mount);
  int short_pixels = 0;
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) short_pixels += a.distance_m(v, u) < g.floor_range_m(v, u);
  }
  EXPECT_GT(short_pixels, 0.95 * 3072);
}

TEST(SimSystematicTest, FrameJitterIsCommonToThePixelsAndAveragesWithIntegrationTime) {
  SimOptions options = Ideal();
  options.frame_jitter_m = 0.008;
  const auto scene = std::make_shared<const Scene>();
  for (double integration_s : {450e-6, 1500e-6}) {
    CameraConfig config = DefaultCamera(true);
    config.integration_s = integration_s;
    SimTofCamera camera(config, scene, options);
    const TofFrame ideal = Render(config, scene, Ideal());
    TofFrame frame;
    double sum2 = 0.0;
    constexpr int kFrames = 400;
    for (int cycle = 0; cycle < kFrames; ++cycle) {
      ASSERT_TRUE(camera.Acquire(cycle, ExposureTiming{}, &frame));
      const cv::Mat_<float> offset = frame.distance_m - ideal.distance_m;
      double lo = 0.0;
      double hi = 0.0;
      cv::minMaxLoc(offset, &lo, &hi);
      EXPECT_LT(hi - lo, 1e-5);  // one offset for the whole frame
      sum2 += offset(0, 0) * offset(0, 0);
    }
    EXPECT_NEAR(std::sqrt(sum2 / kFrames), 0.008 * std::sqrt(450e-6 / integration_s),
                0.001 * std::sqrt(450e-6 / integration_s));
  }
}

}  // namespace
}  // namespace tofguard::hw
