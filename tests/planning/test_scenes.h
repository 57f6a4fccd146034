#pragma once
// Hand-built scene states for the planner tests: box-shaped units on a table at
// z = 0.75 m (the TablePlane default), base frame B, metres.

#include <algorithm>
#include <cmath>
#include <vector>

#include "perception/segmentation.h"

namespace singulate::planning::testing {

/// A unit whose footprint is an sx x sy rectangle centred at (cx, cy), turned by yaw_rad about +z,
/// vertices CCW starting at the (-sx/2, -sy/2) corner; height_m above the table.
inline perception::SpatialUnit makeBox(int id, double cx, double cy, double sx, double sy, double height_m,
                                       double yaw_rad = 0.0, double table_z = 0.75) {
  perception::SpatialUnit u;
  u.id = id;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double corners[4][2] = {{-sx / 2, -sy / 2}, {sx / 2, -sy / 2}, {sx / 2, sy / 2}, {-sx / 2, sy / 2}};
  for (const auto& k : corners) {
    u.footprint_B.emplace_back(cx + c * k[0] - s * k[1], cy + s * k[0] + c * k[1]);
  }
  u.footprint_area_m2 = sx * sy;
  u.height_m = height_m;
  u.centroid_B = Eigen::Vector3d(cx, cy, table_z + height_m / 2);
  return u;
}

/// The (x, y) bounding box of a unit's footprint.
struct FootprintBounds {
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
};
inline FootprintBounds footprintBounds(const perception::SpatialUnit& u) {
  FootprintBounds b;
  for (const auto& v : u.footprint_B) {
    b.lo_x = std::min(b.lo_x, v.x());
    b.hi_x = std::max(b.hi_x, v.x());
    b.lo_y = std::min(b.lo_y, v.y());
    b.hi_y = std::max(b.hi_y, v.y());
  }
  return b;
}

/// Distance from p to an axis-aligned box unit (yaw 0), 0 inside: an independent check of clearances.
inline double distanceToAxisAlignedBox(const Eigen::Vector2d& p, const perception::SpatialUnit& u) {
  const FootprintBounds b = footprintBounds(u);
  const double dx = std::max({b.lo_x - p.x(), 0.0, p.x() - b.hi_x});
  const double dy = std::max({b.lo_y - p.y(), 0.0, p.y() - b.hi_y});
  return std::hypot(dx, dy);
}

/// A scene of the given units (ids as given), default table.
inline perception::SceneState makeScene(std::vector<perception::SpatialUnit> units) {
  perception::SceneState scene;
  scene.units = std::move(units);
  return scene;
}

}  // namespace singulate::planning::testing
