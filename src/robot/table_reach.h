#pragma once
// Where on the table the arm can act top-down: a band about a centre point (the shoulder),
// given as inner and outer radii at a few bearings and interpolated between them. The push
// planner treats the band's edges like the workspace's: a push that carries the target
// towards them has less room ahead, so items are not pushed, a little at a time, out of the
// arm's reach.
//
// Frames: base frame B, metres, table-plane (x, y); bearings in radians about +z from +x.

#include <Eigen/Core>
#include <vector>

namespace singulate {

struct TableReach {
  Eigen::Vector2d centre_B = Eigen::Vector2d::Zero();
  /// Ascending bearings from centre_B, radians; empty: the reach is not bounded.
  std::vector<double> bearing_rad;
  std::vector<double> inner_m;  ///< nearest reachable radius at each bearing
  std::vector<double> outer_m;  ///< farthest reachable radius at each bearing

  bool bounded() const { return !bearing_rad.empty(); }
  /// How far p lies outside the band shrunk by `margin_m` (0 inside): radially, beyond the
  /// outer radius or short of the inner one at p's bearing (clamped to the bearings given).
  double excess(const Eigen::Vector2d& p_B, double margin_m) const;
  /// How far p can move along unit direction d before its excess grows past where it
  /// started: inside the shrunk band, the distance to its edge; outside it, 0 moving further
  /// out, and more moving back in. Marched in steps of `step_m` up to `horizon_m`; an
  /// unbounded reach gives horizon_m.
  double freeDistance(const Eigen::Vector2d& p_B, const Eigen::Vector2d& d, double margin_m, double horizon_m,
                      double step_m = 0.005) const;
};

}  // namespace singulate
