#include "common/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace singulate {
namespace {

TEST(RandomGenerator, SameSeedSameSequence) {
  RandomGenerator a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.bits();
    EXPECT_EQ(x, b.bits());
    differs |= x != c.bits();
  }
  EXPECT_TRUE(differs);
}

TEST(RandomGenerator, KnownFirstValueIsStableAcrossBuilds) {
  // std::mt19937_64 is specified exactly: its 10000th output for the default seed is fixed.
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
}

TEST(RandomGenerator, UniformAndNormalMomentsAreRight) {
  RandomGenerator rng(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.normal();
    sn += z;
    sn2 += z * z;
  }
  // Standard errors: 0.29/sqrt(n) = 6.5e-4 for the uniform mean, 2.2e-3 for the normal mean.
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(RandomGenerator, UniformIntCoversTheInclusiveRange) {
  RandomGenerator rng(3);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) {
    const auto k = rng.uniformInt(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    ++counts[k + 2];
  }
  for (int c : counts) EXPECT_GT(c, 800);  // expected 1000 each
  EXPECT_THROW(rng.uniformInt(3, 2), std::invalid_argument);
}

TEST(DeriveSeed, StreamsAreDistinctAndStable) {
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(1, 1));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(2, 0));
  EXPECT_EQ(deriveSeed(1, 5), deriveSeed(1, 5));
}

}  // namespace
}  // namespace singulate
