#pragma once
// Counter-based random numbers: each draw is a hash of (seed, frame, pixel, stream), so a
// pixel's noise is the same whichever thread computes it and in whatever order.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace vkloco::sensor {

// SplitMix64's finalizer: a bijective mix whose outputs pass BigCrush for counters.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

class CounterRandom {
 public:
  CounterRandom(std::uint64_t seed, std::uint64_t frame)
      : key_(mix64(mix64(seed + 0x9e3779b97f4a7c15ull) ^ (frame * 0xd1b54a32d192ed03ull))) {}

  static constexpr std::uint64_t kStreamsPerPixel = 8;

  // Uniform in [0, 1) for draw `stream` (< kStreamsPerPixel) of pixel `pixel`.
  double uniform(std::uint64_t pixel, std::uint32_t stream) const {
    const std::uint64_t bits = mix64(key_ ^ mix64(pixel * kStreamsPerPixel + stream + 1));
    return double(bits >> 11) * 0x1.0p-53;
  }

  // Standard normal by Box-Muller from draws `stream` and `stream + 1`.
  double normal(std::uint64_t pixel, std::uint32_t stream) const {
    const double u1 = 1.0 - uniform(pixel, stream);  // (0, 1]: log stays finite
    const double u2 = uniform(pixel, stream + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t key_;
};

}  // namespace vkloco::sensor
