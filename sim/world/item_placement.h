#pragma once
// Geometry for placing items by hand in tests, trials and benchmarks: an item type's
// vertices, how far a posed item reaches along a direction, its narrowest horizontal
// axis, and the pose of a box set down beside it at a chosen gap.
//
// Frames: base frame B, mesh frame M of an item (its body frame), metres, radians.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/objects/item_type.h"

namespace singulate::sim {

/// Every vertex of an item type's parts, mesh frame M.
std::vector<Eigen::Vector3d> meshVertices(const ItemType& type);

/// Farthest extent of the vertices v_M, posed at X_BM, along the unit direction d_B.
double maxAlong(const std::vector<Eigen::Vector3d>& v_M, const Eigen::Isometry3d& X_BM, const Eigen::Vector3d& d_B);

/// The horizontal unit direction across which the posed vertices are narrowest (1 degree
/// steps), with +x_B's half-plane chosen so the result is deterministic.
Eigen::Vector3d narrowestHorizontalAxis(const std::vector<Eigen::Vector3d>& v_M, const Eigen::Isometry3d& X_BM);

/// The neighbour type the trials set beside an item: box_checker, or box_stripes beside a
/// box_checker (so the two never look alike).
std::string defaultNeighbourType(const std::string& item_type);

/// A box-like `neighbour` lying flat on its largest face on the table top (height
/// `table_top`), its longest side across the bearing d_B (broad side to the item), centred
/// on `centre_B` across d_B, with its nearest point `gap` beyond `reach` along d_B (reach:
/// the item's farthest extent along d_B, from maxAlong).
Eigen::Isometry3d besidePose(const ItemType& neighbour, double reach, const Eigen::Vector3d& centre_B,
                             const Eigen::Vector3d& d_B, double gap, double table_top);

}  // namespace singulate::sim
