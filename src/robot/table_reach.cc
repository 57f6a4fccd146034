#include "robot/table_reach.h"

#include <algorithm>
#include <cmath>

namespace singulate {
namespace {

// Linear interpolation of `values` over ascending `at`, clamped to the ends.
double interpolate(const std::vector<double>& at, const std::vector<double>& values, double x) {
  if (x <= at.front()) return values.front();
  if (x >= at.back()) return values.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), x) - at.begin());
  const std::size_t lo = hi - 1;
  const double u = (x - at[lo]) / (at[hi] - at[lo]);
  return values[lo] + u * (values[hi] - values[lo]);
}

}  // namespace

double TableReach::excess(const Eigen::Vector2d& p_B, double margin_m) const {
  if (!bounded()) return 0.0;
  const Eigen::Vector2d r = p_B - centre_B;
  const double bearing = std::atan2(r.y(), r.x());
  const double radius = r.norm();
  const double beyond = radius - (interpolate(bearing_rad, outer_m, bearing) - margin_m);
  const double short_of = (interpolate(bearing_rad, inner_m, bearing) + margin_m) - radius;
  return std::max({beyond, short_of, 0.0});
}

double TableReach::freeDistance(const Eigen::Vector2d& p_B, const Eigen::Vector2d& d, double margin_m,
                                double horizon_m, double step_m) const {
  if (!bounded() || !(step_m > 0)) return horizon_m;
  const double start = excess(p_B, margin_m);
  for (double t = step_m; t < horizon_m; t += step_m) {
    if (excess(p_B + t * d, margin_m) > start + 1e-9) return t - step_m;
  }
  return horizon_m;
}

}  // namespace singulate
