#include "hw/trigger_chain.h"

#include <gtest/gtest.h>

namespace tofguard::hw {
namespace {

bool AnyOverlap(const TriggerChain& chain, int cycles) {
  for (int c = 0; c < cycles; ++c) {
    const CycleTiming t = chain.Timing(c);
    if (t.camera[0].overlap || t.camera[1].overlap) return true;
  }
  return false;
}

TriggerOptions Mode(TriggerMode mode) {
  TriggerOptions o;
  o.mode = mode;
  return o;
}

TEST(TriggerChainTest, ChainedAt10HzNeverOverlapsOver100CyclesAt450us) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 10.0, {450e-6, 450e-6});
  EXPECT_FALSE(AnyOverlap(chain, 100));
}

TEST(TriggerChainTest, ChainedAt10HzNeverOverlapsOver100CyclesAt1500us) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 10.0, {1500e-6, 1500e-6});
  EXPECT_FALSE(AnyOverlap(chain, 100));
}

TEST(TriggerChainTest, FreeRunningAt20HzOverlaps) {
  const TriggerChain chain(Mode(TriggerMode::kFreeRunning), 20.0, {450e-6, 450e-6});
  EXPECT_TRUE(chain.Timing(5).camera[0].overlap);
  EXPECT_TRUE(chain.Timing(5).camera[1].overlap);
}

TEST(TriggerChainTest, ChainedAt20HzOverlapsEvenThoughChained) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 20.0, {1500e-6, 1500e-6});
  EXPECT_TRUE(chain.Timing(5).camera[0].overlap);
}

TEST(TriggerChainTest, MaxInterferenceFreeRateAt1500usIsAbout12Hz) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 10.0, {1500e-6, 1500e-6});
  EXPECT_NEAR(chain.MaxInterferenceFreeRate(), 12.0, 0.3);
}

TEST(TriggerChainTest, ChainedCameraBIsTriggeredByAsReady) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 10.0, {450e-6, 450e-6});
  const CycleTiming t = chain.Timing(3);
  EXPECT_EQ(t.camera[1].trigger_ns, t.camera[0].ready_ns);
  EXPECT_EQ(t.start_ns, 300'000'000);
}

TEST(TriggerChainTest, FreeRunningCamerasLightEachOthersWholeExposure) {
  const TriggerChain chain(Mode(TriggerMode::kFreeRunning), 10.0, {450e-6, 450e-6});
  const CycleTiming t = chain.Timing(4);
  for (int i = 0; i < 2; ++i) {
    for (double f : t.camera[i].overlap_fraction) EXPECT_DOUBLE_EQ(f, 1.0);
  }
}

TEST(TriggerChainTest, ChainedAt10HzLightsNoPhaseImage) {
  const TriggerChain chain(Mode(TriggerMode::kChained), 10.0, {1500e-6, 1500e-6});
  for (int c = 0; c < 20; ++c) {
    const CycleTiming t = chain.Timing(c);
    for (int i = 0; i < 2; ++i) {
      for (double f : t.camera[i].overlap_fraction) EXPECT_EQ(f, 0.0);
    }
  }
}

TEST(TriggerChainTest, LitShareIsThePhaseImagesOverlap) {
  // Free running with 450 and 900 us: B's first phase image covers all of A's first one, and
  // A's covers half of B's.
  const TriggerChain chain(Mode(TriggerMode::kFreeRunning), 10.0, {450e-6, 900e-6});
  const CycleTiming t = chain.Timing(2);
  EXPECT_DOUBLE_EQ(t.camera[0].overlap_fraction[0], 1.0);
  EXPECT_NEAR(t.camera[1].overlap_fraction[0], 0.5, 1e-9);
}

}  // namespace
}  // namespace tofguard::hw
