#include "nodes/temporal_confirm.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TemporalOptions Confirm(int cycles) {
  TemporalOptions o;
  o.confirm_cycles = cycles;
  return o;
}

TEST(TemporalConfirmTest, AnObstacleSeenInOneCycleOnlyIsDropped) {
  BeamConfirmer confirmer(5);
  std::vector<float> first = {kInf, kInf, 0.6f, kInf, kInf};
  confirmer.Process(Confirm(2), false, &first);
  EXPECT_EQ(first[2], kInf);  // nothing before it to confirm it
  std::vector<float> second = {kInf, kInf, kInf, kInf, kInf};
  confirmer.Process(Confirm(2), false, &second);
  std::vector<float> third = {kInf, kInf, kInf, kInf, 0.5f};
  confirmer.Process(Confirm(2), false, &third);
  EXPECT_EQ(third[4], kInf);  // a new one-cycle burst
}

TEST(TemporalConfirmTest, AnObstacleSeenAgainNearbyIsKept) {
  BeamConfirmer confirmer(8);
  std::vector<float> first = {kInf, 0.60f, kInf, kInf, kInf, kInf, kInf, kInf};
  confirmer.Process(Confirm(2), false, &first);
  // The robot drove 4 cm closer and the nearest point moved two beams over.
  std::vector<float> second = {kInf, kInf, kInf, 0.56f, kInf, kInf, kInf, 0.60f};
  confirmer.Process(Confirm(2), false, &second);
  EXPECT_EQ(second[3], 0.56f);
  EXPECT_EQ(second[7], kInf);  // five beams away: not the same obstacle
}

TEST(TemporalConfirmTest, OffPassesEverythingAndAFailedSourcePassesItsPlaceholder) {
  BeamConfirmer confirmer(3);
  std::vector<float> beams = {0.3f, kInf, 0.4f};
  confirmer.Process(Confirm(1), false, &beams);
  EXPECT_EQ(beams, (std::vector<float>{0.3f, kInf, 0.4f}));
  std::vector<float> blocked = {0.2f, 0.2f, 0.2f};
  confirmer.Process(Confirm(2), true, &blocked);
  EXPECT_EQ(blocked, (std::vector<float>{0.2f, 0.2f, 0.2f}));
  // The placeholder confirms nothing.
  std::vector<float> next = {0.2f, kInf, kInf};
  confirmer.Process(Confirm(2), false, &next);
  EXPECT_EQ(next[0], kInf);
}

TEST(TemporalConfirmTest, ThreeCyclesNeedTwoEarlierSightings) {
  BeamConfirmer confirmer(1);
  std::vector<float> a = {0.5f}, b = {0.5f}, c = {0.5f};
  confirmer.Process(Confirm(3), false, &a);
  confirmer.Process(Confirm(3), false, &b);
  confirmer.Process(Confirm(3), false, &c);
  EXPECT_EQ(a[0], kInf);
  EXPECT_EQ(b[0], kInf);
  EXPECT_EQ(c[0], 0.5f);
}

TEST(TemporalConfirmTest, AnObjectWideEnoughPassesInTheFirstCycleANarrowBurstDoesNot) {
  TemporalOptions o = Confirm(2);
  o.beam_tolerance = 3;
  o.spatial_support = 4;
  BeamConfirmer confirmer(12);
  // An object on beams 1-5 (within 10 cm of each other), a burst of noise on beams 9-10.
  std::vector<float> first = {kInf, 0.60f, 0.58f, 0.57f, 0.58f, 0.61f,
                              kInf, kInf,  kInf,  0.90f, 0.92f, kInf};
  confirmer.Process(o, false, &first);
  // Beams 2, 3 and 4 each have the other four within 3 beams; beams 1 and 5 only three.
  EXPECT_EQ(first[1], kInf);
  EXPECT_EQ(first[2], 0.58f);
  EXPECT_EQ(first[3], 0.57f);
  EXPECT_EQ(first[4], 0.58f);
  EXPECT_EQ(first[5], kInf);
  EXPECT_EQ(first[9], kInf);
  EXPECT_EQ(first[10], kInf);
  // In the next cycle the object's edges are confirmed by the first cycle's (unfiltered) beams.
  std::vector<float> second = first;
  second[1] = 0.60f;
  second[5] = 0.61f;
  confirmer.Process(o, false, &second);
  EXPECT_EQ(second[1], 0.60f);
  EXPECT_EQ(second[5], 0.61f);
}

TEST(TemporalConfirmTest, NeighboursAtAnotherRangeGiveNoSupport) {
  TemporalOptions o = Confirm(2);
  o.beam_tolerance = 3;
  o.spatial_support = 2;
  BeamConfirmer confirmer(5);
  // Beam 2 at 0.5 m between beams at 0.8 m: a different surface, not its support.
  std::vector<float> beams = {0.8f, 0.8f, 0.5f, 0.8f, kInf};
  confirmer.Process(o, false, &beams);
  EXPECT_EQ(beams[2], kInf);
  EXPECT_EQ(beams[0], 0.8f);
}

TEST(TemporalConfirmTest, ABeamBackedByABlobOfPixelsPassesInTheFirstCycle) {
  TemporalOptions o = Confirm(2);
  o.pixel_support = 4;
  BeamConfirmer confirmer(4);
  std::vector<float> beams = {0.60f, 0.90f, kInf, 0.70f};
  // The supported pixels' beams: beam 0's nearest point is theirs, beam 1 only has a supported
  // pixel farther away (its nearest is a lone pixel), beam 3 none.
  const std::vector<float> supported = {0.62f, 1.20f, kInf, kInf};
  confirmer.Process(o, false, &beams, &supported);
  EXPECT_EQ(beams, (std::vector<float>{0.60f, kInf, kInf, kInf}));
  const std::vector<float> wrong_size(3, kInf);
  EXPECT_THROW(confirmer.Process(o, false, &beams, &wrong_size), std::invalid_argument);
}

TEST(TemporalConfirmTest, KeepsOnlyObstaclePixelsWithEnoughObstacleNeighbours) {
  constexpr uint8_t F = static_cast<uint8_t>(PixelClass::kFloor);
  constexpr uint8_t O = static_cast<uint8_t>(PixelClass::kObstacle);
  constexpr uint8_t N = static_cast<uint8_t>(PixelClass::kNegative);
  constexpr uint8_t U = static_cast<uint8_t>(PixelClass::kUnreliable);
  // A 3 x 3 blob (one of its pixels a drop) on the left, a lone obstacle and an unreliable pixel
  // on the right, all away from the border.
  const cv::Mat_<uint8_t> classes = (cv::Mat_<uint8_t>(5, 8) << F, F, F, F, F, F, F, F,  //
                                     F, O, O, O, F, F, F, F,                             //
                                     F, O, N, O, F, O, F, F,                             //
                                     F, O, O, O, F, F, U, F,                             //
                                     F, F, F, F, F, F, F, F);
  cv::Mat_<uint8_t> supported;
  KeepSupportedPixels(classes, 4, &supported);
  // Corners of the blob have 3 neighbours in it, edges 5, the centre 8.
  const cv::Mat_<uint8_t> expected = (cv::Mat_<uint8_t>(5, 8) << F, F, F, F, F, F, F, F,  //
                                      F, F, O, F, F, F, F, F,                             //
                                      F, O, N, O, F, F, F, F,                             //
                                      F, F, O, F, F, F, U, F,                             //
                                      F, F, F, F, F, F, F, F);
  EXPECT_EQ(cv::countNonZero(supported != expected), 0);
}

TEST(TemporalConfirmTest, AnObjectCutByTheImageBorderIsSupportedALonePixelThereIsNot) {
  constexpr uint8_t F = static_cast<uint8_t>(PixelClass::kFloor);
  constexpr uint8_t O = static_cast<uint8_t>(PixelClass::kObstacle);
  // The right border column holds the only column of an object the border cuts (as the cube
  // at the far edge of the view, in the image's last column); the left border a lone pixel, the
  // bottom-left corner a pair: noise. Beyond the border the neighbours are the border pixels
  // next to it, so the strip's inner pixels have 4 (2 along it, 2 beyond it), its ends 2, the
  // lone pixel none and the pair's pixels 2 each: a pixel does not support itself.
  const cv::Mat_<uint8_t> classes = (cv::Mat_<uint8_t>(6, 5) << F, F, F, F, F,  //
                                     F, F, F, F, O,                             //
                                     O, F, F, F, O,                             //
                                     F, F, F, F, O,                             //
                                     F, F, F, F, O,                             //
                                     O, O, F, F, F);
  cv::Mat_<uint8_t> supported;
  KeepSupportedPixels(classes, 4, &supported);
  const cv::Mat_<uint8_t> expected = (cv::Mat_<uint8_t>(6, 5) << F, F, F, F, F,  //
                                      F, F, F, F, F,                             //
                                      F, F, F, F, O,                             //
                                      F, F, F, F, O,                             //
                                      F, F, F, F, F,                             //
                                      F, F, F, F, F);
  EXPECT_EQ(cv::countNonZero(supported != expected), 0);
}

TEST(TemporalConfirmTest, ValidatesItsOptionsByName) {
  EXPECT_EQ(TemporalOptions{}.Validate(), "");
  EXPECT_NE(Confirm(0).Validate().find("temporal.confirm_cycles"), std::string::npos);
  TemporalOptions o;
  o.beam_tolerance = -1;
  EXPECT_NE(o.Validate().find("temporal.beam_tolerance"), std::string::npos);
  o = {};
  o.spatial_support = -1;
  EXPECT_NE(o.Validate().find("temporal.spatial_support"), std::string::npos);
  o = {};
  o.pixel_support = 9;
  EXPECT_NE(o.Validate().find("temporal.pixel_support"), std::string::npos);
}

}  // namespace
}  // namespace tofguard::nodes
