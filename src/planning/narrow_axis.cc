#include "planning/narrow_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace singulate::planning {

// Exact minimum width of a convex polygon: the minimum-width strip is flush with one of the
// hull's edges (rotating-calipers argument), so for each edge take the extent of the
// vertices along its normal and keep the smallest. O(n^2), fine for hull sizes.
NarrowAxis narrowAxis(const std::vector<Eigen::Vector2d>& hull) {
  NarrowAxis best;
  if (hull.size() < 2) return best;  // a point: zero width, any direction
  best.width_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-12) continue;
    const Eigen::Vector2d n = Eigen::Vector2d(-e.y(), e.x()).normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : hull) {
      lo = std::min(lo, n.dot(v));
      hi = std::max(hi, n.dot(v));
    }
    // Strictly smaller: ties (e.g. a square) keep the first edge, so the result is deterministic.
    if (hi - lo < best.width_m - 1e-12) {
      best.width_m = hi - lo;
      best.direction = n;
    }
  }
  if (!std::isfinite(best.width_m)) best = NarrowAxis{};  // every vertex coincides
  return best;
}

}  // namespace singulate::planning
