// Tests for common/gaussian_sampling: the ziggurat's moments and the rounded table's masses.
#include "common/gaussian_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace singulate {
namespace {

TEST(GaussianSampling, ZigguratDeviatesHaveUnitNormalMomentsAndTails) {
  RandomGenerator rng(11);
  std::uint64_t spare = 0;
  bool has_spare = false;
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond_2 = 0, beyond_35 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = zigguratNormal()(rng, &spare, &has_spare);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_2 += std::abs(x) > 2.0;
    beyond_35 += std::abs(x) > 3.5;  // beyond the ziggurat's base layer: the tail method
  }
  EXPECT_NEAR(sum / n, 0.0, 0.006);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);
  EXPECT_NEAR(static_cast<double>(beyond_2) / n, 0.0455, 0.002);
  EXPECT_NEAR(static_cast<double>(beyond_35) / n, 4.65e-4, 1.5e-4);
}

TEST(GaussianSampling, TheSameSeedGivesTheSameDeviates) {
  RandomGenerator a(5), b(5);
  std::uint64_t sa = 0, sb = 0;
  bool ha = false, hb = false;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(zigguratNormal()(a, &sa, &ha), zigguratNormal()(b, &sb, &hb)) << i;
}

TEST(GaussianSampling, TheRoundedTableHoldsEachIntegersProbability) {
  const double sigma = 0.8;
  const std::vector<std::int16_t> table = roundedGaussianTable(sigma);
  ASSERT_EQ(table.size(), 65536u);
  std::map<int, int> count;
  for (std::int16_t k : table) ++count[k];
  const auto phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
  for (int k = -2; k <= 2; ++k) {
    const double p = phi((k + 0.5) / sigma) - phi((k - 0.5) / sigma);
    EXPECT_NEAR(count[k] / 65536.0, p, 1.0 / 65536.0) << k;
  }
  EXPECT_TRUE(std::is_sorted(table.begin(), table.end()));
}

}  // namespace
}  // namespace singulate
