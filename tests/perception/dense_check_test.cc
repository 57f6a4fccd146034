// Tests for perception/dense_check: the fraction of before points a motion explains.
#include "perception/dense_check.h"

#include <gtest/gtest.h>

#include "common/random.h"

namespace singulate::perception {
namespace {

// A unit made of points on the faces of a box (a dense surface sampling) with a
// random colour per 1 cm cell.
SpatialUnit boxSurface(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, std::uint64_t seed) {
  RandomGenerator rng(seed);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> rgb;
  const double step = 0.003;
  for (double x = -size.x() / 2; x <= size.x() / 2; x += step) {
    for (double y = -size.y() / 2; y <= size.y() / 2; y += step) {
      pts.push_back(centre + Eigen::Vector3d(x, y, size.z() / 2));  // top
    }
    for (double z = -size.z() / 2; z <= size.z() / 2; z += step) {
      pts.push_back(centre + Eigen::Vector3d(x, -size.y() / 2, z));  // front side
    }
  }
  SpatialUnit u;
  u.points_B.resize(static_cast<Eigen::Index>(pts.size()), 3);
  u.colors_rgb.resize(u.points_B.rows(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    u.points_B.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
    // Colour from the cell in the object's own coordinates, so it moves with the object.
    const Eigen::Vector3d local = pts[i] - centre;
    const auto cell = (static_cast<std::uint64_t>(std::floor(local.x() / 0.01) + 50) * 131 +
                       static_cast<std::uint64_t>(std::floor(local.y() / 0.01) + 50) * 17 +
                       static_cast<std::uint64_t>(std::floor(local.z() / 0.01) + 50)) ^ seed;
    RandomGenerator c(cell);
    u.colors_rgb.row(static_cast<Eigen::Index>(i)) << static_cast<std::uint8_t>(c.uniformInt(0, 255)),
        static_cast<std::uint8_t>(c.uniformInt(0, 255)), static_cast<std::uint8_t>(c.uniformInt(0, 255));
  }
  u.pixel_indices.resize(pts.size());
  return u;
}

SpatialUnit moved(const SpatialUnit& u, const Eigen::Isometry3d& X) {
  SpatialUnit out = u;
  for (Eigen::Index i = 0; i < u.points_B.rows(); ++i) {
    out.points_B.row(i) = (X * Eigen::Vector3d(u.points_B.row(i).transpose())).transpose();
  }
  return out;
}

SpatialUnit concat(const SpatialUnit& a, const SpatialUnit& b) {
  SpatialUnit out;
  out.points_B.resize(a.size() + b.size(), 3);
  out.points_B << a.points_B, b.points_B;
  out.colors_rgb.resize(a.size() + b.size(), 3);
  out.colors_rgb << a.colors_rgb, b.colors_rgb;
  out.pixel_indices.resize(static_cast<std::size_t>(a.size() + b.size()));
  return out;
}

Eigen::Isometry3d planar(double dx, double dy, double yaw_deg, const Eigen::Vector3d& about) {
  return Eigen::Translation3d(about + Eigen::Vector3d(dx, dy, 0)) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-about);
}

TEST(DenseCheckConfig, DefaultsValidate) {
  Problems p;
  DenseCheckConfig{}.validate(&p, "f", "dense");
  EXPECT_TRUE(p.empty());
  DenseCheckConfig bad;
  bad.match_radius = 0;
  EXPECT_THROW(DenseChecker(SpatialUnit{}, SpatialUnit{}, bad), InputError);
}

TEST(DenseCheck, OneRigidObjectScoresHigh) {
  const Eigen::Vector3d c(0.75, 0.0, 0.8);
  const SpatialUnit before = boxSurface(c, {0.08, 0.06, 0.05}, 1);
  const Eigen::Isometry3d motion = planar(0.04, 0.01, 10, c);
  const SpatialUnit after = moved(before, motion);
  const DenseChecker checker(before, after, DenseCheckConfig{});
  EXPECT_GE(checker.score(motion), 0.95);
  // No motion at all explains few points.
  EXPECT_LT(checker.score(Eigen::Isometry3d::Identity()), 0.4);
}

TEST(DenseCheck, ColourMustAgree) {
  const Eigen::Vector3d c(0.75, 0.0, 0.8);
  const SpatialUnit before = boxSurface(c, {0.08, 0.06, 0.05}, 1);
  SpatialUnit repainted = before;
  repainted.colors_rgb = boxSurface(c, {0.08, 0.06, 0.05}, 99).colors_rgb;
  const DenseChecker checker(before, repainted, DenseCheckConfig{});
  // Same geometry, different paint: only chance colour matches remain.
  EXPECT_LT(checker.score(Eigen::Isometry3d::Identity()), 0.6);
}

TEST(DenseCheck, TwoObjectsMovingDifferentlyScoreClearlyLower) {
  const Eigen::Vector3d c1(0.75, -0.045, 0.8), c2(0.75, 0.045, 0.8);
  const SpatialUnit a = boxSurface(c1, {0.08, 0.08, 0.05}, 1), b = boxSurface(c2, {0.08, 0.08, 0.05}, 2);
  const Eigen::Isometry3d m1 = planar(0.05, 0.0, 0, c1), m2 = planar(0.01, 0.02, 20, c2);
  const SpatialUnit before = concat(a, b), after = concat(moved(a, m1), moved(b, m2));
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const double s1 = checker.score(m1), s2 = checker.score(m2);
  // Each motion explains its own object only: about half of the unit.
  EXPECT_LT(s1, 0.65);
  EXPECT_LT(s2, 0.65);
  EXPECT_GT(s1, 0.4);
}

TEST(DenseCheck, EmptyUnitsScoreZero) {
  const DenseChecker checker(SpatialUnit{}, SpatialUnit{}, DenseCheckConfig{});
  EXPECT_EQ(checker.score(Eigen::Isometry3d::Identity()), 0.0);
}

}  // namespace
}  // namespace singulate::perception
