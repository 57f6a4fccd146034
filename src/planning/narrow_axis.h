#pragma once
// The narrowest extent of a footprint: the direction the grasp planners close across first.
//
// Frames: base frame B (x, y), metres.

#include <Eigen/Core>
#include <vector>

namespace singulate::planning {

struct NarrowAxis {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit, across the footprint's narrowest extent
  double width_m = 0.0;                                   ///< extent of the footprint along `direction`
};

/// Exact minimum width of a convex polygon (its vertices in order): the minimum-width strip is
/// flush with one of the hull's edges (rotating calipers). Ties keep the first edge, so the
/// result is deterministic; fewer than two distinct vertices give width 0 along +x.
NarrowAxis narrowAxis(const std::vector<Eigen::Vector2d>& hull);

}  // namespace singulate::planning
