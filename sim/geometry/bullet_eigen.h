#pragma once
// Conversions between Eigen and Bullet (double-precision build) types.

#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>

namespace singulate::sim {

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

inline btQuaternion toBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
inline Eigen::Quaterniond toEigen(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }

inline btTransform toBt(const Eigen::Isometry3d& X) {
  btMatrix3x3 R;
  const Eigen::Matrix3d& m = X.linear();
  R.setValue(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
  return btTransform(R, toBt(Eigen::Vector3d(X.translation())));
}

inline Eigen::Isometry3d toEigen(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = t.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = R[r][c];
  X.translation() = toEigen(t.getOrigin());
  return X;
}

}  // namespace singulate::sim
