#pragma once
// Convex polygons on the table plane (a spatial unit's footprint): containment and distance.
// Footprints may wind either way; one of 1 or 2 vertices is a point or a segment.
//
// Frames: any 2-D frame, metres (the footprints are in the base frame B's x, y).

#include <Eigen/Core>
#include <vector>

namespace singulate {

using Polygon2d = std::vector<Eigen::Vector2d>;

/// The z component of a x b.
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// +1 for a counter-clockwise polygon, -1 for a clockwise one.
double orientation(const Polygon2d& poly);

/// Whether p lies inside the convex polygon or within `tol` outside it (a negative tol: at
/// least -tol inside). False for fewer than 3 vertices.
bool insideConvex(const Polygon2d& poly, const Eigen::Vector2d& p, double tol);

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// Distance from p to the convex polygon, 0 inside; infinity for an empty polygon.
double distanceToConvexPolygon(const Eigen::Vector2d& p, const Polygon2d& poly);

}  // namespace singulate
