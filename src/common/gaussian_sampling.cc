#include "common/gaussian_sampling.h"

#include <algorithm>
#include <numbers>

namespace singulate {
namespace {

// Standard normal CDF.
double phi(double t) { return 0.5 * std::erfc(-t / std::numbers::sqrt2); }

}  // namespace

std::vector<std::int16_t> roundedGaussianTable(double sigma) {
  const int k_max = std::min(1000, static_cast<int>(std::ceil(8.0 * sigma)) + 1);
  std::vector<double> upper;  // upper[j]: P(round(N) <= j - k_max)
  for (int k = -k_max; k <= k_max; ++k) upper.push_back(phi((k + 0.5) / sigma));
  std::vector<std::int16_t> table(65536, 0);
  std::size_t j = 0;
  for (int i = 0; i < 65536; ++i) {
    const double x = (i + 0.5) / 65536.0;
    while (j + 1 < upper.size() && x > upper[j]) ++j;
    table[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(static_cast<int>(j) - k_max);
  }
  return table;
}

const ZigguratNormal& zigguratNormal() {
  static const ZigguratNormal z;
  return z;
}

}  // namespace singulate
