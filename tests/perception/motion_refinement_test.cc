// Tests for perception/motion_refinement: the motion model of an item on the table and ICP.
#include "perception/motion_refinement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "perception/dense_check.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::movedBox;
using testing::onlyUnit;
using testing::SyntheticBox;

constexpr double kDeg = M_PI / 180.0;

// The motion that takes box `before` to box `after` (both poses in B).
Eigen::Isometry3d truthOf(const SyntheticBox& before, const SyntheticBox& after) {
  return after.X_BO * before.X_BO.inverse();
}

double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() / kDeg;
}

Eigen::Isometry3d tiltedAbout(const Eigen::Vector3d& pivot, const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::Translation3d(pivot) * Eigen::AngleAxisd(angle_rad, axis.normalized()) * Eigen::Translation3d(-pivot);
}

TEST(MotionRefinementConfig, DefaultsValidateRangesBoundTheWorkAndYamlLoads) {
  Problems p;
  MotionRefinementConfig{}.validate(&p, "f", "refinement");
  EXPECT_TRUE(p.empty());
  MotionRefinementConfig bad;
  bad.icp_iterations = 100000;
  bad.refine_top = 21;
  bad.max_tilt_deg = -1;
  bad.voxel_m = 1e-9;
  bad.validate(&p, "f", "refinement");
  ASSERT_EQ(p.list().size(), 4u);
  EXPECT_EQ(p.list()[0].field, "refinement.max_tilt_deg");
  EXPECT_EQ(p.list()[1].field, "refinement.icp_iterations");
  EXPECT_NE(p.list()[1].message.find("[0, 200]"), std::string::npos);
  const YAML::Node node = parseYaml("max_tilt_deg: 2\nicp_iterations: 7\nrefine_top: 1\n", "mem");
  Problems q;
  MotionRefinementConfig c;
  YamlFields y(node, "mem", "refinement", &q);
  readConfig(y, &c);
  y.finish();
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(c.max_tilt_deg, 2.0);
  EXPECT_EQ(c.icp_iterations, 7);
  EXPECT_EQ(c.refine_top, 1);
}

TEST(MotionModel, TiltYawAndPlanarPart) {
  const Eigen::Vector3d pivot(0.7, 0.1, 0.8);
  const Eigen::Isometry3d turn = tiltedAbout(pivot, Eigen::Vector3d::UnitZ(), 30 * kDeg);
  EXPECT_NEAR(tiltDeg(turn), 0.0, 1e-9);
  EXPECT_NEAR(yawOf(turn.linear()), 30 * kDeg, 1e-9);
  const Eigen::Isometry3d tilted = tiltedAbout(pivot, Eigen::Vector3d::UnitX(), 12 * kDeg) * turn;
  EXPECT_NEAR(tiltDeg(tilted), 12.0, 1e-9);
  EXPECT_NEAR(yawOf(tilted.linear()), 30 * kDeg, 1e-6);
  // The planar part keeps the turn and where the pivot goes, and drops the tilt.
  const Eigen::Isometry3d planar = planarPart(tilted, pivot);
  EXPECT_NEAR(tiltDeg(planar), 0.0, 1e-9);
  EXPECT_NEAR(yawOf(planar.linear()), 30 * kDeg, 1e-6);
  EXPECT_LT((planar * pivot - tilted * pivot).norm(), 1e-12);
  // Within the limit a motion is kept as it is; beyond it, only its planar part.
  EXPECT_TRUE(withinTilt(tilted, pivot, 15.0).isApprox(tilted));
  EXPECT_TRUE(withinTilt(tilted, pivot, 5.0).isApprox(planar));
  EXPECT_NEAR(yawOf(Eigen::AngleAxisd(-179 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix()), -179 * kDeg, 1e-9);
}

TEST(MotionRefiner, RefinesAStartThatIsOffAndTiltedOntoTheTruth) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.3, {0.08, 0.06, 0.05}, 4);
  const SyntheticBox pushed = movedBox(box, 0.03, 0.01, 8 * kDeg);
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(pushed);
  const Eigen::Isometry3d truth = truthOf(box, pushed);
  const Eigen::Vector3d c = before.centroid_B;
  // 5 mm and 4 degrees off, the turn partly a tilt, as a wrong corner fit gives.
  const Eigen::Isometry3d start =
      tiltedAbout(truth * c, Eigen::Vector3d(0.3, 0.2, 1.0), 4 * kDeg) * Eigen::Translation3d(0.004, -0.003, 0) * truth;
  const MotionRefiner refiner(before, after, MotionRefinementConfig{});
  const Eigen::Isometry3d refined = refiner.refine(start);
  EXPECT_LT((refined * c - truth * c).norm(), 0.001);
  EXPECT_LT(rotationErrorDeg(refined, truth), 0.5);
  EXPECT_LT(tiltDeg(refined), 1.0);
  const DenseChecker checker(before, after, DenseCheckConfig{});
  EXPECT_GT(checker.score(refined), checker.score(start));
  EXPECT_GT(checker.score(refined), 0.95);
}

TEST(MotionRefiner, PlanarOnlyWhenNoTiltIsAllowed) {
  const SyntheticBox box = boxOnTable(0.72, 0.05, -0.2, {0.07, 0.05, 0.06}, 5);
  const SyntheticBox pushed = movedBox(box, -0.02, 0.02, -12 * kDeg);
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(pushed);
  MotionRefinementConfig config;
  config.max_tilt_deg = 0.0;
  const MotionRefiner refiner(before, after, config);
  const Eigen::Isometry3d truth = truthOf(box, pushed);
  const Eigen::Isometry3d start = tiltedAbout(truth * before.centroid_B, Eigen::Vector3d::UnitY(), 20 * kDeg) * truth;
  EXPECT_NEAR(tiltDeg(refiner.constrain(start)), 0.0, 1e-9);
  const Eigen::Isometry3d refined = refiner.refine(start);
  EXPECT_NEAR(tiltDeg(refined), 0.0, 1e-6);
  EXPECT_LT((refined * before.centroid_B - truth * before.centroid_B).norm(), 0.002);
}

TEST(MotionRefiner, TooFewPointsReturnTheConstrainedStart) {
  const MotionRefiner refiner(SpatialUnit{}, SpatialUnit{}, MotionRefinementConfig{});
  const Eigen::Isometry3d start = tiltedAbout(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 30 * kDeg);
  EXPECT_NEAR(tiltDeg(refiner.refine(start)), 0.0, 1e-9);
}

TEST(MotionRefiner, SameInputsSameResult) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.1, {0.08, 0.06, 0.05}, 6);
  const SpatialUnit before = onlyUnit(box), after = onlyUnit(movedBox(box, 0.02, 0.0, 0.1));
  const MotionRefiner a(before, after, MotionRefinementConfig{}), b(before, after, MotionRefinementConfig{});
  EXPECT_EQ(a.refine(Eigen::Isometry3d::Identity()).matrix(), b.refine(Eigen::Isometry3d::Identity()).matrix());
}

}  // namespace
}  // namespace singulate::perception
