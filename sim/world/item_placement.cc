#include "sim/world/item_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace singulate::sim {

std::vector<Eigen::Vector3d> meshVertices(const ItemType& type) {
  std::vector<Eigen::Vector3d> out;
  for (const TriMesh& part : type.parts)
    for (const auto& p : part.positions) out.push_back(p.cast<double>());
  return out;
}

double maxAlong(const std::vector<Eigen::Vector3d>& v_M, const Eigen::Isometry3d& X_BM, const Eigen::Vector3d& d_B) {
  double out = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : v_M) out = std::max(out, d_B.dot(X_BM * v));
  return out;
}

Eigen::Vector3d narrowestHorizontalAxis(const std::vector<Eigen::Vector3d>& v_M, const Eigen::Isometry3d& X_BM) {
  std::vector<Eigen::Vector2d> p;
  p.reserve(v_M.size());
  for (const Eigen::Vector3d& v : v_M) p.push_back((X_BM * v).head<2>());
  double best_width = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best = Eigen::Vector2d::UnitX();
  for (int deg = -89; deg <= 90; ++deg) {  // directions with x >= 0: the sign does not matter
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector2d& q : p) {
      lo = std::min(lo, d.dot(q));
      hi = std::max(hi, d.dot(q));
    }
    if (hi - lo < best_width - 1e-9) best_width = hi - lo, best = d;
  }
  return Eigen::Vector3d(best.x(), best.y(), 0.0);
}

std::string defaultNeighbourType(const std::string& item_type) {
  return item_type == "box_checker" ? "box_stripes" : "box_checker";
}

Eigen::Isometry3d besidePose(const ItemType& neighbour, double reach, const Eigen::Vector3d& centre_B,
                             const Eigen::Vector3d& d_B, double gap, double table_top) {
  const std::vector<Eigen::Vector3d> v_M = meshVertices(neighbour);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : v_M) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d extent = hi - lo;

  // The mesh axes by extent: the smallest goes up, the longest across the bearing.
  int axes[3] = {0, 1, 2};
  std::sort(axes, axes + 3, [&](int a, int b) { return extent[a] < extent[b]; });
  const Eigen::Vector3d z_B = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d across_B = z_B.cross(d_B);
  Eigen::Matrix3d R_BN;
  R_BN.col(axes[0]) = z_B;
  R_BN.col(axes[1]) = d_B;
  R_BN.col(axes[2]) = across_B;
  if (R_BN.determinant() < 0) R_BN.col(axes[1]) = -d_B;

  // The position along the bearing, across it and up, each from the rotated vertices' span.
  double min_d = std::numeric_limits<double>::infinity(), min_z = min_d, min_a = min_d, max_a = -min_d;
  for (const Eigen::Vector3d& v : v_M) {
    const Eigen::Vector3d r = R_BN * v;
    min_d = std::min(min_d, d_B.dot(r));
    min_z = std::min(min_z, r.z());
    min_a = std::min(min_a, across_B.dot(r));
    max_a = std::max(max_a, across_B.dot(r));
  }
  Eigen::Isometry3d X_BN = Eigen::Isometry3d::Identity();
  X_BN.linear() = R_BN;
  X_BN.translation() = (reach + gap - min_d) * d_B + (across_B.dot(centre_B) - 0.5 * (min_a + max_a)) * across_B +
                       (table_top - min_z) * z_B;
  return X_BN;
}

}  // namespace singulate::sim
