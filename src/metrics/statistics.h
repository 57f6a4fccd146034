#pragma once
// Interval estimates for batch reports: Student t intervals for means
// and paired differences, Wilson score intervals for pooled rates, and a ratio-of-
// sums estimate with a linearised (delta-method) t interval.
//
// Everything is closed-form and deterministic: no resampling, no random numbers, so
// a report is a pure function of its results lines and can be checked by hand.
// Undefined values (an interval from fewer than two samples, a rate of 0 trials)
// are NaN; writers print them as empty cells or "—".

#include <cstdint>
#include <vector>

namespace singulate::metrics {

/// Default confidence level of every interval in a report.
inline constexpr double kConfidence = 0.95;

/// Quantile of the standard normal distribution: Phi^-1(p), 0 < p < 1.
/// E.g. normalQuantile(0.975) = 1.959964. Throws std::invalid_argument outside (0, 1).
double normalQuantile(double p);

/// Student t cumulative distribution function with `df` > 0 degrees of freedom.
double studentTCdf(double t, double df);

/// Quantile of Student's t: t(p, df), 0 < p < 1, df > 0. E.g. t(0.975, 9) = 2.2622.
/// Throws std::invalid_argument for p outside (0, 1) or df <= 0.
double studentTQuantile(double p, double df);

/// Mean of a sample with a two-sided t interval:
///   mean +- t(1 - (1 - confidence) / 2, n - 1) * s / sqrt(n),  s the sample standard deviation (n - 1).
/// n = 0: mean, sd, lo, hi are NaN. n = 1: sd, lo, hi are NaN.
struct MeanEstimate {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  ///< sample standard deviation (divisor n - 1)
  double lo = 0.0;
  double hi = 0.0;
};
MeanEstimate tInterval(const std::vector<double>& x, double confidence = kConfidence);

/// A pooled rate k / n with its Wilson score interval (z = Phi^-1(1 - (1 - confidence) / 2)):
///   centre = (p + z^2 / 2n) / (1 + z^2 / n),  half = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / 4n^2).
/// n = 0: rate, lo, hi are NaN. Requires 0 <= k <= n (std::invalid_argument otherwise).
struct RateEstimate {
  std::int64_t successes = 0;
  std::int64_t trials = 0;
  double rate = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};
RateEstimate wilsonInterval(std::int64_t successes, std::int64_t trials, double confidence = kConfidence);

/// A pooled ratio R = sum(y) / sum(x) over n units (episodes), with the linearised
/// (delta-method, "ratio estimator") t interval:
///   d_i = y_i - R x_i,  se = sqrt(sum(d_i^2) / (n - 1) / n) / mean(x),  R +- t(.., n - 1) * se.
/// sum(x) = 0: ratio, lo, hi are NaN; n = 1: lo, hi are NaN. y and x must have equal sizes
/// (std::invalid_argument otherwise).
struct RatioEstimate {
  int n = 0;
  double numerator = 0.0;    ///< sum(y)
  double denominator = 0.0;  ///< sum(x)
  double ratio = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};
RatioEstimate ratioInterval(const std::vector<double>& y, const std::vector<double>& x,
                            double confidence = kConfidence);

}  // namespace singulate::metrics
