#include "metrics/statistics.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace singulate::metrics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void requireProbability(double p, const char* what) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument(fmt::format("{}: p must be in (0, 1), got {}", what, p));
}

// Continued fraction of the regularised incomplete beta function (modified Lentz
// evaluation); converges fast for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 10000; ++m) {
    // Even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m)).
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    f *= d * c;
    // Odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)).
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return f;
}

// I_x(a, b), the regularised incomplete beta function, 0 <= x <= 1.
double regularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  // Prefactor x^a (1 - x)^b / (a B(a, b)), in logs.
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // Use the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges faster.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaContinuedFraction(a, b, x) / a;
  return 1.0 - front * betaContinuedFraction(b, a, 1.0 - x) / b;
}

// Sum of a vector.
double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

double normalQuantile(double p) {
  requireProbability(p, "normalQuantile");
  // Bisection on Phi(x) = erfc(-x / sqrt 2) / 2, which is monotone; 200 halvings of
  // [-40, 40] reach the resolution of double.
  double lo = -40.0;
  double hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double studentTCdf(double t, double df) {
  if (!(df > 0.0)) throw std::invalid_argument(fmt::format("studentTCdf: df must be > 0, got {}", df));
  // P(|T| > |t|) = I_{df / (df + t^2)}(df / 2, 1 / 2).
  const double tail = 0.5 * regularizedIncompleteBeta(df / 2.0, 0.5, df / (df + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double studentTQuantile(double p, double df) {
  requireProbability(p, "studentTQuantile");
  if (!(df > 0.0)) throw std::invalid_argument(fmt::format("studentTQuantile: df must be > 0, got {}", df));
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -studentTQuantile(1.0 - p, df);
  // Bracket the quantile, then bisect the monotone CDF.
  double lo = 0.0;
  double hi = 1.0;
  while (studentTCdf(hi, df) < p) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (studentTCdf(mid, df) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

MeanEstimate tInterval(const std::vector<double>& x, double confidence) {
  requireProbability(confidence, "tInterval confidence");
  MeanEstimate e;
  e.n = static_cast<int>(x.size());
  e.mean = e.sd = e.lo = e.hi = kNaN;
  if (e.n == 0) return e;
  e.mean = sum(x) / e.n;
  if (e.n == 1) return e;
  // Sample variance about the mean (divisor n - 1).
  double ss = 0.0;
  for (double v : x) ss += (v - e.mean) * (v - e.mean);
  e.sd = std::sqrt(ss / (e.n - 1));
  const double half = studentTQuantile(1.0 - (1.0 - confidence) / 2.0, e.n - 1) * e.sd / std::sqrt(e.n);
  e.lo = e.mean - half;
  e.hi = e.mean + half;
  return e;
}

RateEstimate wilsonInterval(std::int64_t successes, std::int64_t trials, double confidence) {
  requireProbability(confidence, "wilsonInterval confidence");
  if (successes < 0 || trials < 0 || successes > trials)
    throw std::invalid_argument(fmt::format("wilsonInterval: need 0 <= k <= n, got k={} n={}", successes, trials));
  RateEstimate e;
  e.successes = successes;
  e.trials = trials;
  if (trials == 0) {
    e.rate = e.lo = e.hi = kNaN;
    return e;
  }
  const double n = static_cast<double>(trials);
  const double p = successes / n;
  const double z = normalQuantile(1.0 - (1.0 - confidence) / 2.0);
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  e.rate = p;
  // The exact bounds at k = 0 and k = n are 0 and 1; clamp rounding just past them.
  e.lo = std::max(0.0, centre - half);
  e.hi = std::min(1.0, centre + half);
  return e;
}

RatioEstimate ratioInterval(const std::vector<double>& y, const std::vector<double>& x, double confidence) {
  requireProbability(confidence, "ratioInterval confidence");
  if (y.size() != x.size())
    throw std::invalid_argument(fmt::format("ratioInterval: {} numerators vs {} denominators", y.size(), x.size()));
  RatioEstimate e;
  e.n = static_cast<int>(x.size());
  e.numerator = sum(y);
  e.denominator = sum(x);
  e.ratio = e.lo = e.hi = kNaN;
  if (e.denominator == 0.0) return e;
  e.ratio = e.numerator / e.denominator;
  if (e.n < 2) return e;
  // Linearised residuals of the ratio estimator and their standard error.
  double ss = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = y[i] - e.ratio * x[i];
    ss += d * d;
  }
  const double mean_x = e.denominator / e.n;
  const double se = std::sqrt(ss / (e.n - 1) / e.n) / mean_x;
  const double half = studentTQuantile(1.0 - (1.0 - confidence) / 2.0, e.n - 1) * se;
  e.lo = e.ratio - half;
  e.hi = e.ratio + half;
  return e;
}

}  // namespace singulate::metrics
