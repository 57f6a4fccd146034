#pragma once
// Gaussian deviates fast enough for per-pixel noise, drawn from a RandomGenerator.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/random.h"

namespace singulate {

/// Inverse-CDF table of round(N(0, sigma)), sigma > 0: entry i is the integer k whose
/// probability interval holds (i + 1/2) / 65536. A 16-bit uniform indexes it, so one
/// 64-bit draw gives up to four samples of a Gaussian rounded to integers.
std::vector<std::int16_t> roundedGaussianTable(double sigma);

/// Standard normal deviates by Marsaglia & Tsang's ziggurat (128 layers, in Doornik's 2005
/// "ZIGNOR" form): exact up to the 25-bit resolution of its uniforms, and several times
/// cheaper than the polar method. In 99% of cases a deviate costs 32 random bits: the low 7
/// pick the layer, the next 25 the value; one 64-bit draw serves two deviates.
class ZigguratNormal {
 public:
  ZigguratNormal() {
    constexpr double r = 3.442619855899, v = 9.91256303526217e-3;  // tail start, layer area
    double f = std::exp(-0.5 * r * r);
    x_[0] = v / f;
    x_[1] = r;
    x_[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x_[i] = std::sqrt(-2.0 * std::log(v / x_[i - 1] + f));
      f = std::exp(-0.5 * x_[i] * x_[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
  }

  /// One deviate; `spare` holds 32 unused random bits between calls (has_spare says whether).
  double operator()(RandomGenerator& rng, std::uint64_t* spare, bool* has_spare) const {
    for (;;) {
      std::uint32_t bits = 0;
      if (*has_spare) {
        bits = static_cast<std::uint32_t>(*spare);
        *has_spare = false;
      } else {
        const std::uint64_t draw = rng.bits();
        bits = static_cast<std::uint32_t>(draw);
        *spare = draw >> 32;
        *has_spare = true;
      }
      const int i = static_cast<int>(bits & (kLayers - 1));
      const double u = (static_cast<double>(bits >> 7) + 0.5) * 0x1.0p-24 - 1.0;  // (-1, 1)
      if (std::abs(u) < ratio_[i]) return u * x_[i];                              // inside a layer's rectangle
      if (i == 0) return tail(rng, u < 0);
      // A wedge: accept under the density.
      const double x = u * x_[i];
      const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
      const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
      if (f1 + rng.uniform01() * (f0 - f1) < 1.0) return x;
    }
  }

 private:
  static constexpr int kLayers = 128;
  // Marsaglia's tail method beyond x_[1] = r.
  double tail(RandomGenerator& rng, bool negative) const {
    const double r = x_[1];
    double x = 0.0, y = 0.0;
    do {
      x = std::log(1.0 - rng.uniform01()) / r;  // 1 - U is in (0, 1]
      y = std::log(1.0 - rng.uniform01());
    } while (-2.0 * y < x * x);
    return negative ? x - r : r - x;
  }
  std::array<double, kLayers + 1> x_{};
  std::array<double, kLayers> ratio_{};
};

/// The one ZigguratNormal (its tables are built once).
const ZigguratNormal& zigguratNormal();

}  // namespace singulate
