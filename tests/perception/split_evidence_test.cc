// Tests for perception/split_evidence: what the best motion leaves unexplained.
#include "perception/split_evidence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::movedBox;
using testing::SyntheticBox;

// The one unit of a rendered scene.
SpatialUnit unitOf(const std::vector<SyntheticBox>& boxes) {
  testing::SyntheticScene scene;
  scene.boxes = boxes;
  const SceneState s = testing::segmentOrDie(testing::renderScene(scene));
  EXPECT_EQ(s.units.size(), 1u);
  return s.units.at(0);
}

Eigen::Isometry3d truthOf(const SyntheticBox& before, const SyntheticBox& after) {
  return after.X_BO * before.X_BO.inverse();
}

TEST(SplitEvidenceConfig, DefaultsValidateAndRangesAreNamed) {
  Problems p;
  SplitEvidenceConfig{}.validate(&p, "f", "split");
  EXPECT_TRUE(p.empty());
  SplitEvidenceConfig bad;
  bad.tight_radius = 0;
  bad.min_residual_points = 2;
  bad.validate(&p, "f", "split");
  ASSERT_EQ(p.list().size(), 2u);
  EXPECT_EQ(p.list()[0].field, "split.tight_radius");
  EXPECT_EQ(p.list()[1].field, "split.min_residual_points");
}

TEST(SplitEvidence, OneItemUnderItsOwnMotionLeavesNothingForASecond) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.3, {0.08, 0.06, 0.05}, 2);
  const SyntheticBox pushed = movedBox(box, 0.03, 0.01, 8 * M_PI / 180);
  const SpatialUnit before = unitOf({box}), after = unitOf({pushed});
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const SplitEvidence e =
      splitEvidence(before, after, checker, truthOf(box, pushed), {}, MotionRefinementConfig{}, SplitEvidenceConfig{});
  EXPECT_LT(e.split_gain, 0.02);
  EXPECT_GT(e.tight_score, 0.9);
}

TEST(SplitEvidence, TwoItemsThatMovedApartLeaveAPartForASecondMotion) {
  // Two touching boxes, one unit before and after: one slid 2 cm, the other 8 mm and a turn.
  const SyntheticBox a = boxOnTable(0.74, -0.04, 0.0, {0.08, 0.08, 0.05}, 1);
  const SyntheticBox b = boxOnTable(0.74, 0.04, 0.0, {0.08, 0.08, 0.05}, 2);
  const SyntheticBox a2 = movedBox(a, 0.02, 0.0, 0.0), b2 = movedBox(b, 0.008, 0.0, 6 * M_PI / 180);
  const SpatialUnit before = unitOf({a, b}), after = unitOf({a2, b2});
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const Eigen::Isometry3d best = truthOf(a, a2);
  const SplitEvidence e = splitEvidence(before, after, checker, best, {}, MotionRefinementConfig{}, SplitEvidenceConfig{});
  // The second motion, found by ICP on the unmatched points alone, explains a good part of b.
  EXPECT_GT(e.split_gain, 0.15);
  EXPECT_GE(e.residual_points, SplitEvidenceConfig{}.min_residual_points);
  // The tight check sees the best motion miss b, as the 6 mm one does.
  EXPECT_LT(e.tight_score, checker.score(best));
  // A candidate that is b's own motion is taken as the second when it explains more.
  RigidCandidate b_motion;
  b_motion.motion_B = truthOf(b, b2);
  const SplitEvidence with_candidate =
      splitEvidence(before, after, checker, best, {b_motion}, MotionRefinementConfig{}, SplitEvidenceConfig{});
  EXPECT_GE(with_candidate.split_gain, e.split_gain);
  EXPECT_GT(with_candidate.split_gain, 0.3);
}

}  // namespace
}  // namespace singulate::perception
