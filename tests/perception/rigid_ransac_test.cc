// Tests for perception/rigid_ransac: Umeyama fits and the cascaded RANSAC.
#include "perception/rigid_ransac.h"

#include <gtest/gtest.h>

namespace singulate::perception {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

Points randomPoints(int n, const Eigen::Vector3d& centre, double half, RandomGenerator& rng) {
  Points p(n, 3);
  for (int i = 0; i < n; ++i) {
    p.row(i) = (centre + Eigen::Vector3d(rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(-half, half)))
                   .transpose();
  }
  return p;
}

Points apply(const Eigen::Isometry3d& X, const Points& p) {
  Points out(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) out.row(i) = (X * Eigen::Vector3d(p.row(i).transpose())).transpose();
  return out;
}

Eigen::Isometry3d planarMotion(double dx, double dy, double yaw_deg, const Eigen::Vector3d& about) {
  return Eigen::Translation3d(about + Eigen::Vector3d(dx, dy, 0)) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-about);
}

double angleBetweenDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotationAngleDeg(Eigen::Isometry3d(a.linear().transpose() * b.linear()));
}

TEST(RigidRansacConfig, DefaultsValidate) {
  Problems p;
  RigidRansacConfig{}.validate(&p, "f", "ransac");
  EXPECT_TRUE(p.empty());
  RigidRansacConfig bad;
  bad.inlier_threshold = 0;
  bad.validate(&p, "f", "ransac");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "ransac.inlier_threshold");
}

TEST(RigidRansac, FitRigidIsExactOnNoiselessPoints) {
  RandomGenerator rng(1);
  const Points a = randomPoints(20, {0.7, 0, 0.8}, 0.05, rng);
  const Eigen::Isometry3d truth = planarMotion(0.03, -0.01, 12, {0.7, 0, 0.8});
  const Eigen::Isometry3d X = fitRigid(a, apply(truth, a));
  EXPECT_LT((X.translation() - truth.translation()).norm(), 1e-9);
  EXPECT_LT(angleBetweenDeg(X, truth), 1e-6);
}

TEST(RigidRansac, RecoversKnownMotionWithOutliers) {
  // 60 noisy pairs (1 mm) of one rigid motion plus 20 random outliers.
  RandomGenerator rng(2);
  const Eigen::Vector3d c(0.75, 0.05, 0.8);
  const Eigen::Isometry3d truth = planarMotion(0.04, 0.02, 15, c);
  Points a = randomPoints(80, c, 0.04, rng);
  Points b = apply(truth, a);
  for (int i = 0; i < 60; ++i) b.row(i) += Eigen::RowVector3d(rng.normal(0, 0.001), rng.normal(0, 0.001), rng.normal(0, 0.001));
  for (int i = 60; i < 80; ++i) b.row(i) = randomPoints(1, c, 0.1, rng).row(0);
  RandomGenerator ransac_rng(3);
  const std::vector<RigidCandidate> cands = cascadedRansac(a, b, RigidRansacConfig{}, ransac_rng);
  ASSERT_FALSE(cands.empty());
  // Required: 2 mm and 1 deg.
  // Compared where the object is: the translation of a motion about the base origin mixes in its rotation.
  EXPECT_LT((cands[0].motion_B * c - truth * c).norm(), 0.002);
  EXPECT_LT(angleBetweenDeg(cands[0].motion_B, truth), 1.0);
  EXPECT_GE(cands[0].num_inliers, 55);
  EXPECT_LE(cands[0].num_inliers, 62);
}

TEST(RigidRansac, CascadeFindsBothMotions) {
  // Two objects side by side moving differently: the cascade must return both motions.
  RandomGenerator rng(4);
  const Eigen::Vector3d c1(0.7, -0.05, 0.8), c2(0.7, 0.05, 0.8);
  const Eigen::Isometry3d m1 = planarMotion(0.05, 0.0, 0, c1), m2 = planarMotion(0.0, 0.03, 25, c2);
  const Points a1 = randomPoints(50, c1, 0.03, rng), a2 = randomPoints(35, c2, 0.03, rng);
  Points a(85, 3), b(85, 3);
  a << a1, a2;
  b << apply(m1, a1), apply(m2, a2);
  RandomGenerator ransac_rng(5);
  const std::vector<RigidCandidate> cands = cascadedRansac(a, b, RigidRansacConfig{}, ransac_rng);
  ASSERT_GE(cands.size(), 2u);
  EXPECT_LT((cands[0].motion_B * c1 - m1 * c1).norm(), 0.002);
  EXPECT_LT(angleBetweenDeg(cands[0].motion_B, m1), 1.0);
  EXPECT_EQ(cands[0].num_inliers, 50);
  EXPECT_LT((cands[1].motion_B * c2 - m2 * c2).norm(), 0.002);
  EXPECT_LT(angleBetweenDeg(cands[1].motion_B, m2), 1.0);
  EXPECT_EQ(cands[1].num_inliers, 35);
}

TEST(RigidRansac, StopsAtMaxCandidatesAndOnTooFewPairs) {
  RandomGenerator rng(6);
  const Points a = randomPoints(4, {0.7, 0, 0.8}, 0.05, rng);
  RandomGenerator r2(7);
  EXPECT_TRUE(cascadedRansac(a, a, RigidRansacConfig{}, r2).empty());  // 4 < min_inliers
  RigidRansacConfig one;
  one.max_candidates = 1;
  const Points many = randomPoints(40, {0.7, 0, 0.8}, 0.05, rng);
  Points shuffled = many;
  shuffled.bottomRows(20) = randomPoints(20, {0.7, 0, 0.8}, 0.05, rng);
  EXPECT_EQ(cascadedRansac(many, shuffled, one, r2).size(), 1u);
}

TEST(RigidRansac, MismatchedArraysThrow) {
  RandomGenerator rng(8);
  EXPECT_THROW(cascadedRansac(Points(5, 3), Points(4, 3), RigidRansacConfig{}, rng), InputError);
}

TEST(RigidRansac, SameSeedSameCandidates) {
  RandomGenerator rng(9);
  const Points a = randomPoints(50, {0.7, 0, 0.8}, 0.05, rng);
  Points b = apply(planarMotion(0.02, 0.01, 5, {0.7, 0, 0.8}), a);
  b.bottomRows(15) = randomPoints(15, {0.7, 0, 0.8}, 0.05, rng);
  RandomGenerator r1(10), r2(10);
  const auto c1 = cascadedRansac(a, b, RigidRansacConfig{}, r1), c2 = cascadedRansac(a, b, RigidRansacConfig{}, r2);
  ASSERT_EQ(c1.size(), c2.size());
  for (std::size_t i = 0; i < c1.size(); ++i) EXPECT_EQ(c1[i].motion_B.matrix(), c2[i].motion_B.matrix());
}

}  // namespace
}  // namespace singulate::perception
