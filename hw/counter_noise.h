// Counter-based random numbers for the simulator: every value is a pure function of
// (seed, stream, counter, index), so a simulated frame is the same whatever the call order or
// thread, and any cycle can be regenerated alone. No generator state is shared or stored.
#pragma once

#include <cmath>
#include <cstdint>

namespace tofguard::hw {

// Streams keep independent uses of one seed apart.
enum class NoiseStream : uint64_t {
  kRangeNoise = 1,    // per cycle, per pixel: the phasor's I/Q noise
  kFixedPattern = 2,  // per pixel, constant over cycles
  kLaserNoise = 3,    // per cycle, per beam
  kFrameJitter = 4,   // per cycle: the common range jitter of a camera's frame
  kInterference = 5,  // per cycle: the other camera's modulation phase offset
  kOdometry = 6,      // per step of the closed-loop drive: wheel odometry's heading error
};

// The splitmix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix with full
// avalanche, the usual way to turn a counter into a pseudo-random word.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

constexpr uint64_t CounterHash(uint64_t seed, NoiseStream stream, uint64_t counter,
                               uint64_t index) {
  uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ static_cast<uint64_t>(stream));
  h = SplitMix64(h ^ counter);
  return SplitMix64(h ^ index);
}

// Uniform in (0, 1], from the top 53 bits (never 0, so log() is safe).
constexpr double UnitInterval(uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

// Two independent standard normal deviates (Box-Muller) for (seed, stream, counter, index).
inline void CounterGaussianPair(uint64_t seed, NoiseStream stream, uint64_t counter, uint64_t index,
                                double* g0, double* g1) {
  const uint64_t h = CounterHash(seed, stream, counter, index);
  const double radius = std::sqrt(-2.0 * std::log(UnitInterval(h)));
  const double angle = 2.0 * M_PI * UnitInterval(SplitMix64(h));
  *g0 = radius * std::cos(angle);
  *g1 = radius * std::sin(angle);
}

inline double CounterGaussian(uint64_t seed, NoiseStream stream, uint64_t counter, uint64_t index) {
  double g0 = 0.0;
  double g1 = 0.0;
  CounterGaussianPair(seed, stream, counter, index, &g0, &g1);
  return g0;
}

}  // namespace tofguard::hw
