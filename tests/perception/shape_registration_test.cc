// Tests for perception/shape_registration: motions of untextured boxes from shape alone.
#include "perception/shape_registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::movedBox;
using testing::onlyUnit;

// Error of a motion against the truth for a box, modulo the box's 180-degree symmetry
// about its vertical axis: distance of the predicted box centre, and yaw difference.
void motionError(const Eigen::Isometry3d& motion, const testing::SyntheticBox& before,
                 const testing::SyntheticBox& after, double* centre_m, double* yaw_deg) {
  const Eigen::Isometry3d predicted = motion * before.X_BO;
  *centre_m = (predicted.translation() - after.X_BO.translation()).norm();
  const Eigen::Matrix3d d = after.X_BO.linear().transpose() * predicted.linear();
  double yaw = std::abs(std::atan2(d(1, 0), d(0, 0))) * 180 / M_PI;
  *yaw_deg = std::min(yaw, 180 - yaw);
}

TEST(ShapeRegistrationConfig, DefaultsValidate) {
  Problems p;
  ShapeRegistrationConfig{}.validate(&p, "f", "shape");
  EXPECT_TRUE(p.empty());
  ShapeRegistrationConfig bad;
  bad.max_perturbation_deg = 120;
  bad.validate(&p, "f", "shape");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "shape.max_perturbation_deg");
}

TEST(ShapeRegistration, RecoversTheMotionOfAnUntexturedBox) {
  testing::SyntheticBox box = boxOnTable(0.72, -0.02, 0.2, {0.10, 0.06, 0.05}, 1);
  box.textured = false;
  const testing::SyntheticBox after_box = movedBox(box, 0.04, 0.02, 15 * M_PI / 180);
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(after_box);
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const MotionRefiner refiner(before, after, MotionRefinementConfig{});
  RandomGenerator rng(2);
  const std::vector<RigidCandidate> cands = shapeCandidates(before, after, checker, refiner, ShapeRegistrationConfig{}, rng);
  ASSERT_FALSE(cands.empty());
  EXPECT_EQ(cands[0].source, CandidateSource::kShape);
  for (std::size_t i = 1; i < cands.size(); ++i) EXPECT_GE(cands[0].dense_score, cands[i].dense_score);
  double centre = 0, yaw = 0;
  motionError(cands[0].motion_B, box, after_box, &centre, &yaw);
  // Observed 1.0 mm and 0.96 deg; tolerance 1 cm and 5 deg.
  EXPECT_LT(centre, 0.01);
  EXPECT_LT(yaw, 5.0);
  EXPECT_GT(cands[0].dense_score, 0.8);
}

// A square box has no in-plane principal axes: its principal-axis alignment is arbitrary in
// yaw (so a 4-fold symmetric item such as the toy_cross, registered by shape alone, often scores
// low as a single item). The yaw candidates find the turn, modulo the square's 90 degrees.
TEST(ShapeRegistration, RecoversTheTurnOfASquareBoxWithoutPrincipalAxes) {
  testing::SyntheticBox box = boxOnTable(0.70, 0.0, 0.1, {0.07, 0.07, 0.04}, 1);
  box.textured = false;
  const testing::SyntheticBox after_box = movedBox(box, 0.03, 0.01, 35 * M_PI / 180);
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(after_box);
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const MotionRefiner refiner(before, after, MotionRefinementConfig{});
  std::map<int, double> score, yaw_error_deg;
  for (const int yaw_candidates : {0, 36}) {
    ShapeRegistrationConfig config;
    config.yaw_candidates = yaw_candidates;
    RandomGenerator rng(2);
    const std::vector<RigidCandidate> cands = shapeCandidates(before, after, checker, refiner, config, rng);
    ASSERT_FALSE(cands.empty());
    score[yaw_candidates] = cands[0].dense_score;
    const Eigen::Matrix3d d = after_box.X_BO.linear().transpose() * (cands[0].motion_B * box.X_BO).linear();
    const double yaw = std::fmod(std::abs(std::atan2(d(1, 0), d(0, 0))) * 180 / M_PI, 90.0);
    yaw_error_deg[yaw_candidates] = std::min(yaw, 90 - yaw);
  }
  // Observed: 0.79 and 27.9 deg without the yaw candidates, 1.00 and 1.1 deg with them.
  EXPECT_LT(yaw_error_deg[36], 3.0);
  EXPECT_GT(score[36], 0.9);
  EXPECT_GT(score[36], score[0] + 0.1);  // what the alignment alone misses
}

TEST(ShapeRegistration, SameSeedSameCandidates) {
  testing::SyntheticBox box = boxOnTable(0.72, 0.0, 0.0, {0.08, 0.05, 0.05}, 1);
  box.textured = false;
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(movedBox(box, 0.03, 0.0, 0.1));
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const MotionRefiner refiner(before, after, MotionRefinementConfig{});
  RandomGenerator r1(5), r2(5);
  const auto c1 = shapeCandidates(before, after, checker, refiner, ShapeRegistrationConfig{}, r1);
  const auto c2 = shapeCandidates(before, after, checker, refiner, ShapeRegistrationConfig{}, r2);
  ASSERT_EQ(c1.size(), c2.size());
  for (std::size_t i = 0; i < c1.size(); ++i) EXPECT_EQ(c1[i].motion_B.matrix(), c2[i].motion_B.matrix());
}

TEST(ShapeRegistration, TooFewPointsGiveNoCandidate) {
  const DenseChecker checker(SpatialUnit{}, SpatialUnit{}, DenseCheckConfig{});
  const MotionRefiner refiner(SpatialUnit{}, SpatialUnit{}, MotionRefinementConfig{});
  RandomGenerator rng(1);
  EXPECT_TRUE(shapeCandidates(SpatialUnit{}, SpatialUnit{}, checker, refiner, ShapeRegistrationConfig{}, rng).empty());
}

}  // namespace
}  // namespace singulate::perception
