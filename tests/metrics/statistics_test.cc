// Interval maths of batch reports against hand-computed values and printed tables.
#include "metrics/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace singulate::metrics {
namespace {

// Printed tables give 3-4 decimals; our values are exact to ~1e-10, so 1e-3 (5e-4
// where the table has 4 decimals) is the table's rounding, not slack in the code.
constexpr double kTableTol = 1e-3;
constexpr double kHandTol = 1e-4;  // hand computations below carry 5-6 significant digits

TEST(Statistics, NormalQuantileMatchesTheTable) {
  EXPECT_NEAR(normalQuantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normalQuantile(0.95), 1.644854, 1e-6);
  EXPECT_NEAR(normalQuantile(0.025), -1.959964, 1e-6);
  EXPECT_THROW(normalQuantile(1.0), std::invalid_argument);
}

TEST(Statistics, StudentTQuantileMatchesTheTable) {
  // t(0.975, df) from a printed t table.
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.706, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.975, 2), 4.303, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.975, 4), 2.776, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.975, 9), 2.262, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.975, 29), 2.045, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.975, 120), 1.980, kTableTol);
  EXPECT_NEAR(studentTQuantile(0.95, 5), 2.015, kTableTol);
  // Symmetry and the normal limit.
  EXPECT_NEAR(studentTQuantile(0.025, 9), -studentTQuantile(0.975, 9), 1e-12);
  EXPECT_NEAR(studentTQuantile(0.975, 1e7), 1.959964, 1e-5);
  EXPECT_THROW(studentTQuantile(0.975, 0), std::invalid_argument);
}

TEST(Statistics, StudentTCdfIsTheInverseOfTheQuantile) {
  for (double df : {1.0, 3.0, 10.0, 50.0})
    for (double p : {0.6, 0.9, 0.975, 0.999}) EXPECT_NEAR(studentTCdf(studentTQuantile(p, df), df), p, 1e-10);
  // df = 1 is the Cauchy distribution: F(1) = 3/4.
  EXPECT_NEAR(studentTCdf(1.0, 1.0), 0.75, 1e-12);
}

TEST(Statistics, WilsonSevenOfTen) {
  // p = 0.7, n = 10, z = 1.959964, z^2 = 3.841459:
  //   denom = 1 + z^2/n = 1.384146; centre = (0.7 + 0.192073) / 1.384146 = 0.644494
  //   half = z / denom * sqrt(0.21/10 + 3.841459/400) = 1.416009 * 0.174939 = 0.247716
  //   -> [0.3968, 0.8922]
  const RateEstimate e = wilsonInterval(7, 10);
  EXPECT_DOUBLE_EQ(e.rate, 0.7);
  EXPECT_NEAR(e.lo, 0.3968, kHandTol);
  EXPECT_NEAR(e.hi, 0.8922, kHandTol);
  EXPECT_EQ(e.successes, 7);
  EXPECT_EQ(e.trials, 10);
}

TEST(Statistics, WilsonAtTheEdges) {
  // k = 0: centre = half = (z^2/2n) / (1 + z^2/n) = 0.192073 / 1.384146 = 0.138766 -> [0, 0.2775].
  RateEstimate e = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(e.lo, 0.0);
  EXPECT_NEAR(e.hi, 0.2775, kHandTol);
  // k = n mirrors it: [1 - 0.2775, 1].
  e = wilsonInterval(10, 10);
  EXPECT_NEAR(e.lo, 0.7225, kHandTol);
  EXPECT_DOUBLE_EQ(e.hi, 1.0);
  // n = 0: undefined.
  e = wilsonInterval(0, 0);
  EXPECT_TRUE(std::isnan(e.rate) && std::isnan(e.lo) && std::isnan(e.hi));
  EXPECT_THROW(wilsonInterval(11, 10), std::invalid_argument);
}

TEST(Statistics, TIntervalOfOneToFive) {
  // x = 1..5: mean 3; sum of squares 4+1+0+1+4 = 10; s^2 = 10/4 = 2.5, s = 1.581139;
  // se = s / sqrt 5 = 0.707107; t(0.975, 4) = 2.776445; half = 1.963243 -> [1.036757, 4.963243].
  const MeanEstimate e = tInterval({1, 2, 3, 4, 5});
  EXPECT_EQ(e.n, 5);
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  EXPECT_NEAR(e.sd, 1.581139, 1e-6);
  EXPECT_NEAR(e.lo, 1.036757, 1e-6);
  EXPECT_NEAR(e.hi, 4.963243, 1e-6);
}

TEST(Statistics, TIntervalOfTooFewSamplesIsUndefined) {
  MeanEstimate e = tInterval({});
  EXPECT_EQ(e.n, 0);
  EXPECT_TRUE(std::isnan(e.mean));
  e = tInterval({4.5});
  EXPECT_DOUBLE_EQ(e.mean, 4.5);
  EXPECT_TRUE(std::isnan(e.sd) && std::isnan(e.lo) && std::isnan(e.hi));
  // A constant sample has a zero-width interval.
  e = tInterval({2, 2, 2});
  EXPECT_DOUBLE_EQ(e.lo, 2.0);
  EXPECT_DOUBLE_EQ(e.hi, 2.0);
}

TEST(Statistics, RatioIntervalByLinearisation) {
  // y = {2, 3, 7}, x = {1, 2, 3}: R = 12 / 6 = 2; d = y - R x = {0, -1, 1}; sum d^2 = 2;
  // se = sqrt(2 / 2 / 3) / mean(x) = 0.577350 / 2 = 0.288675; t(0.975, 2) = 4.302653;
  // half = 1.242069 -> [0.757931, 3.242069].
  const RatioEstimate e = ratioInterval({2, 3, 7}, {1, 2, 3});
  EXPECT_EQ(e.n, 3);
  EXPECT_DOUBLE_EQ(e.numerator, 12.0);
  EXPECT_DOUBLE_EQ(e.denominator, 6.0);
  EXPECT_DOUBLE_EQ(e.ratio, 2.0);
  EXPECT_NEAR(e.lo, 0.757931, 1e-6);
  EXPECT_NEAR(e.hi, 3.242069, 1e-6);
}

TEST(Statistics, RatioIntervalEdgeCases) {
  RatioEstimate e = ratioInterval({1, 2}, {0, 0});
  EXPECT_TRUE(std::isnan(e.ratio));
  e = ratioInterval({3}, {2});
  EXPECT_DOUBLE_EQ(e.ratio, 1.5);
  EXPECT_TRUE(std::isnan(e.lo));
  EXPECT_THROW(ratioInterval({1, 2}, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace singulate::metrics
