#include "common/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace singulate {
namespace {
// Below this an edge is degenerate, metres.
constexpr double kEps = 1e-9;
}  // namespace

double orientation(const Polygon2d& poly) {
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) area2 += cross2(poly[i], poly[(i + 1) % poly.size()]);
  return area2 < 0 ? -1.0 : 1.0;
}

bool insideConvex(const Polygon2d& poly, const Eigen::Vector2d& p, double tol) {
  if (poly.size() < 3) return false;
  const double s = orientation(poly);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - a;
    const double len = e.norm();
    if (len < kEps) continue;
    // Signed distance to the left of the edge (inside for a counter-clockwise polygon).
    if (s * cross2(e, p - a) / len < -tol) return false;
  }
  return true;
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double len2 = e.squaredNorm();
  const double u = len2 < kEps * kEps ? 0.0 : std::clamp((p - a).dot(e) / len2, 0.0, 1.0);
  return (a + u * e - p).norm();
}

double distanceToConvexPolygon(const Eigen::Vector2d& p, const Polygon2d& poly) {
  if (poly.empty()) return std::numeric_limits<double>::infinity();
  if (insideConvex(poly, p, 0.0)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, pointSegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

}  // namespace singulate
