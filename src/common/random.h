#pragma once
// The one source of randomness. Every random choice in the project goes through a
// RandomGenerator passed in explicitly, seeded from the scenario; nothing reads
// the clock. The distributions are our own so results do not depend on the
// standard library's implementation of std::*_distribution.

#include <cstdint>
#include <random>

namespace singulate {

/// Mixes a seed with a stream number into an independent sub-seed (SplitMix64).
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

class RandomGenerator {
 public:
  explicit RandomGenerator(std::uint64_t seed) : engine_(seed) {}

  /// Raw 64 random bits (std::mt19937_64 is specified bit-exactly by the standard).
  std::uint64_t bits() { return engine_(); }
  /// Uniform in [0, 1), 53 bits of resolution.
  double uniform01();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [lo, hi], inclusive; requires lo <= hi.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal (Marsaglia polar method).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace singulate
