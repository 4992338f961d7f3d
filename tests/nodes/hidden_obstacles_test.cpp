#include "nodes/hidden_obstacles.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

using ::testing::HasSubstr;

constexpr uint8_t kFloor = static_cast<uint8_t>(PixelClass::kFloor);
constexpr uint8_t kUnreliable = static_cast<uint8_t>(PixelClass::kUnreliable);
constexpr uint8_t kObstacle = static_cast<uint8_t>(PixelClass::kObstacle);

constexpr float kReference = 0.55f;  // calibrated floor range, reads short of the geometry
constexpr float kGeometric = 0.60f;  // where every ray meets the floor plane
constexpr float kFloorAmplitude = 100.0f;
constexpr float kPitch = 0.01f;  // rad between the bearings of neighbouring rows

// A w x h camera over a flat, reliably calibrated floor: every pixel reads the floor with the
// floor's amplitude and is classified floor.
struct Scene {
  Scene(int w, int h)
      : raw(h, w, kReference),
        amplitude(h, w, kFloorAmplitude),
        classes(h, w, kFloor),
        projected(h, w, kReference),
        reference(h, w, kReference),
        geometric(h, w, kGeometric),
        floor_amplitude(h, w, kFloorAmplitude),
        reliable(h, w, 0.003f),
        azimuth(h, w) {
    // Each row one bearing, kPitch apart; along a row the rays look down, farther with u.
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        azimuth(v, u) = kPitch * static_cast<float>(v);
      }
    }
  }

  HiddenObstacleFloor Floor(float slope_m = 0.0f) const {
    HiddenObstacleFloor f;
    f.reference_m = &reference;
    f.geometric_m = &geometric;
    f.floor_amplitude = &floor_amplitude;
    f.reliable_floor = &reliable;
    f.slope_m = slope_m;
    f.azimuth_rad = &azimuth;
    f.pixel_pitch_rad = kPitch;
    return f;
  }
  int Mark(const HiddenObstacleOptions& options, float slope_m = 0.0f) {
    return MarkHiddenObstacles(raw, amplitude, Floor(slope_m), options, &scratch, &classes,
                               &projected);
  }
  // Obstacle pixels over w x h pixels from (u0, v0).
  void Obstacles(int u0, int v0, int w, int h) { classes(cv::Rect(u0, v0, w, h)).setTo(kObstacle); }
  // An unreliable patch of the given size at (u0, v0) reading `range` with `a`.
  void Unreliable(int u0, int v0, int size, float range, float a) {
    for (int v = v0; v < v0 + size; ++v) {
      for (int u = u0; u < u0 + size; ++u) {
        raw(v, u) = range;
        amplitude(v, u) = a;
        classes(v, u) = kUnreliable;
      }
    }
  }

  cv::Mat_<float> raw, amplitude;
  cv::Mat_<uint8_t> classes;
  cv::Mat_<float> projected;
  cv::Mat_<float> reference, geometric, floor_amplitude, reliable;
  cv::Mat_<float> azimuth;
  HiddenObstacleScratch scratch;
};

HiddenObstacleOptions AmplitudeOnly(double below) {
  HiddenObstacleOptions o;
  o.amplitude_below = below;
  return o;
}

HiddenObstacleOptions UnreliableOnly(double share) {
  HiddenObstacleOptions o;
  o.unreliable_short = share;
  return o;
}

TEST(HiddenObstaclesTest, OffChangesNothing) {
  Scene s(8, 3);
  s.amplitude(1, 3) = 0.5f * kFloorAmplitude;
  s.Obstacles(4, 0, 3, 3);
  EXPECT_EQ(s.Mark(HiddenObstacleOptions()), 0);
  EXPECT_EQ(s.classes(1, 3), kFloor);
}

TEST(HiddenObstaclesTest, AFloorReadingDimmedByASeeThroughWallBelowAnObstacleIsItsFoot) {
  // A cup: its top reads short (obstacle pixels at u = 4, 5); its wall below passes the floor's
  // range with 0.7 of its light (u = 2, 3); the floor in front is the floor (u = 0, 1).
  Scene s(6, 3);
  s.Obstacles(4, 0, 2, 3);
  s.amplitude(1, 2) = s.amplitude(1, 3) = 0.7f * kFloorAmplitude;
  s.amplitude(1, 1) = 0.9f * kFloorAmplitude;  // within the ratio: floor
  EXPECT_EQ(s.Mark(AmplitudeOnly(0.8)), 2);
  EXPECT_EQ(s.classes(1, 1), kFloor);
  EXPECT_EQ(s.classes(1, 2), kObstacle);
  EXPECT_EQ(s.classes(1, 3), kObstacle);
  // Placed where its ray meets the floor plane, not at the calibrated (short) reading.
  EXPECT_FLOAT_EQ(s.projected(1, 2), kGeometric);
  EXPECT_FLOAT_EQ(s.projected(1, 1), kReference);  // untouched
}

TEST(HiddenObstaclesTest, TheFloorBrightenedInFrontOfAWallStaysFloor) {
  // Multipath, scattered light and a glossy wall's mirror image of the LED only add light.
  Scene s(6, 3);
  s.Obstacles(3, 0, 3, 3);
  s.amplitude(2, 2) = 1.8f * kFloorAmplitude;
  EXPECT_EQ(s.Mark(AmplitudeOnly(0.8)), 0);
  EXPECT_EQ(s.classes(2, 2), kFloor);
}

TEST(HiddenObstaclesTest, AMatOfAnotherCoveringWithNoObstacleStaysFloor) {
  Scene s(9, 3);
  for (int u = 0; u < 4; ++u) s.amplitude(1, u) = 0.3f * kFloorAmplitude;
  s.Obstacles(6, 0, 3, 3);  // not touching: a floor pixel between
  EXPECT_EQ(s.Mark(AmplitudeOnly(0.8)), 0);
  for (int u = 0; u < 4; ++u) EXPECT_EQ(s.classes(1, u), kFloor);
}

TEST(HiddenObstaclesTest, ALoneObstaclePixelAtAMatsEdgeGrowsNothing) {
  // A mixed pixel at the edge of a dark mat reads short: one obstacle pixel, not an object.
  Scene s(6, 3);
  s.classes(1, 4) = kObstacle;
  s.classes(0, 4) = kObstacle;  // and one more: a thin line
  for (int u = 0; u < 4; ++u) s.amplitude(1, u) = 0.3f * kFloorAmplitude;
  EXPECT_EQ(s.Mark(AmplitudeOnly(0.8)), 0);
  EXPECT_EQ(s.classes(1, 3), kFloor);
}

TEST(HiddenObstaclesTest, TheFeetStayWithinTheBearingsOfTheObstacleAbove) {
  // A dark mat spreads beyond the bearings of an obstacle blob standing on it (rows 0-2): only
  // its rows within kBearingMarginPixels of the blob's grow.
  Scene s(6, 9);
  s.Obstacles(4, 0, 2, 3);
  for (int v = 0; v < 9; ++v) s.amplitude(v, 3) = 0.5f * kFloorAmplitude;
  EXPECT_GE(s.Mark(AmplitudeOnly(0.8)), 4);  // rows 0-2 and the margin
  EXPECT_EQ(s.classes(3, 3), kObstacle);     // a pitch beyond the blob
  EXPECT_EQ(s.classes(5, 3), kFloor);        // three pitches beyond
  EXPECT_EQ(s.classes(8, 3), kFloor);
}

TEST(HiddenObstaclesTest, OnlyFloorPixelsGrowAndTheGrowthStopsAtTheFloorsOwnAmplitude) {
  Scene s(7, 3);
  s.Obstacles(5, 0, 2, 3);
  s.amplitude(1, 4) = 0.5f * kFloorAmplitude;
  s.amplitude(1, 3) = kFloorAmplitude;  // the floor: the growth stops here
  s.amplitude(1, 2) = 0.5f * kFloorAmplitude;
  s.classes(0, 3) = kUnreliable;  // not floor: never grown into
  s.amplitude(0, 3) = 0.5f * kFloorAmplitude;
  EXPECT_EQ(s.Mark(AmplitudeOnly(0.8)), 1);
  EXPECT_EQ(s.classes(1, 4), kObstacle);
  EXPECT_EQ(s.classes(1, 2), kFloor);
  EXPECT_EQ(s.classes(0, 3), kUnreliable);
}

TEST(HiddenObstaclesTest, UnreliablePixelsReadingWellShortOfAReliableFloorAreAnObstacle) {
  // A mirroring lid 10 cm up sends the light away: dim, unreliable, single readings scattered,
  // but their mean 25 % short of the floor.
  Scene s(9, 9);
  s.Unreliable(2, 2, 5, 0.75f * kReference, 0.2f * kFloorAmplitude);
  EXPECT_EQ(s.Mark(UnreliableOnly(0.15)), 25);
  EXPECT_EQ(s.classes(4, 4), kObstacle);
  // At the mean reading with the calibrated floor's error (geometric - reference) taken out.
  EXPECT_NEAR(s.projected(4, 4), kGeometric - 0.25f * kReference, 1e-5);
}

TEST(HiddenObstaclesTest, UnreliablePixelsReadingTheFloorStayUnreliable) {
  Scene s(9, 9);
  s.Unreliable(2, 2, 5, 0.95f * kReference, 0.2f * kFloorAmplitude);
  EXPECT_EQ(s.Mark(UnreliableOnly(0.15)), 0);
  EXPECT_EQ(s.classes(4, 4), kUnreliable);
}

TEST(HiddenObstaclesTest, ADarkMatsShortReadingIsTheAmplitudeErrorNotHeight) {
  // A black mat at a tenth of the floor's light reads short by slope * ln 10 (2 cm per e-fold
  // over 0.55 m: 8 %, and more with a steeper slope); corrected to the floor's amplitude, it
  // reads the floor.
  const float slope = -0.05f;
  const float dark_reading = kReference + slope * std::log(10.0f);  // 11.5 cm short: 21 %
  Scene s(9, 9);
  s.Unreliable(2, 2, 5, dark_reading, 0.1f * kFloorAmplitude);
  EXPECT_EQ(s.Mark(UnreliableOnly(0.15)), 25);  // without the slope: taken for an obstacle
  Scene t(9, 9);
  t.Unreliable(2, 2, 5, dark_reading, 0.1f * kFloorAmplitude);
  EXPECT_EQ(t.Mark(UnreliableOnly(0.15), slope), 0);
}

TEST(HiddenObstaclesTest, UnreliableWhereTheCalibrationSawNoReliableFloorIsNotJudged) {
  // The dark far corners are unreliable on the bare floor too: nothing to compare with.
  Scene s(9, 9);
  s.Unreliable(2, 2, 5, 0.75f * kReference, 0.2f * kFloorAmplitude);
  s.reliable.setTo(kNaN);
  EXPECT_EQ(s.Mark(UnreliableOnly(0.15)), 0);
}

TEST(HiddenObstaclesTest, AFewUnreliablePixelsAreNoise) {
  Scene s(9, 9);
  s.Unreliable(3, 3, 2, 0.5f * kReference, 0.2f * kFloorAmplitude);  // 4 < kMinUnreliablePixels
  EXPECT_EQ(s.Mark(UnreliableOnly(0.15)), 0);
}

TEST(HiddenObstaclesTest, TheFeetOfAnUnreliableObstacleGrowFromIt) {
  // A dim lid unreliable and short, a see-through side below it at the floor's range.
  Scene s(9, 12);
  s.Unreliable(2, 2, 5, 0.7f * kReference, 0.2f * kFloorAmplitude);
  for (int u = 2; u < 7; ++u) s.amplitude(7, u) = s.amplitude(8, u) = 0.6f * kFloorAmplitude;
  HiddenObstacleOptions o;
  o.amplitude_below = 0.8;
  o.unreliable_short = 0.15;
  EXPECT_EQ(s.Mark(o), 35);
  EXPECT_EQ(s.classes(8, 4), kObstacle);
  EXPECT_FLOAT_EQ(s.projected(8, 4), kGeometric);
  EXPECT_EQ(s.classes(9, 4), kFloor);
}

TEST(HiddenObstaclesTest, OptionsRefuseAShareOfOneOrMore) {
  HiddenObstacleOptions o;
  o.amplitude_below = 1.0;
  EXPECT_THAT(o.Validate(), HasSubstr("amplitude_below"));
  o.amplitude_below = 0.8;
  EXPECT_EQ(o.Validate(), "");
}

}  // namespace
}  // namespace tofguard::nodes
