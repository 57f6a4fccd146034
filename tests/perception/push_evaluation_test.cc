// Tests for perception/push_evaluation: the whole chain on synthetic pushes.
#include "perception/push_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config_fields.h"
#include "common/paths.h"
#include "common/yaml_fields.h"
#include "perception/perception_json.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::movedBox;
using testing::renderScene;
using testing::segmentOrDie;
using testing::SyntheticBox;
using testing::SyntheticScene;
using testing::unitIdNear;

const LikelihoodModel& defaultModel() {
  static const LikelihoodModel model =
      LikelihoodModel::load(dataPath("assets/models/likelihood_default.yaml").string());
  return model;
}

struct Push {
  Frame before_frame, after_frame;
  SceneState before, after;
  int target = 0;
};

Push makePush(const SyntheticScene& a, const SyntheticScene& b, double target_x, double target_y) {
  Push p{renderScene(a), renderScene(b), {}, {}, 0};
  p.before = segmentOrDie(p.before_frame);
  p.after = segmentOrDie(p.after_frame);
  p.target = unitIdNear(p.before, target_x, target_y);
  return p;
}

PushEvaluation evaluate(const Push& p, const PushEvaluationConfig& config = {}, std::uint64_t seed = 3) {
  RandomGenerator rng(seed);
  return evaluatePush(p.before_frame, p.before, p.after_frame, p.after, p.target, config, defaultModel(), rng);
}

SyntheticScene scene(const std::vector<SyntheticBox>& boxes) {
  SyntheticScene s;
  s.boxes = boxes;
  return s;
}

// Distance of the box centre predicted by `motion` from the true after centre, and the rotation error.
void error(const Eigen::Isometry3d& motion, const SyntheticBox& before, const SyntheticBox& after, double* m,
           double* deg) {
  const Eigen::Isometry3d predicted = motion * before.X_BO;
  *m = (predicted.translation() - after.X_BO.translation()).norm();
  *deg = rotationAngleDeg(Eigen::Isometry3d(after.X_BO.linear().transpose() * predicted.linear()));
}

TEST(PushEvaluationConfig, DefaultsValidateAndYamlLoads) {
  Problems p;
  PushEvaluationConfig{}.validate(&p, "f", "push_evaluation");
  EXPECT_TRUE(p.empty());
  const YAML::Node node =
      parseYaml("registration: shape\nransac: {iterations: 50}\ndense: {match_radius: 0.01}\n", "mem");
  PushEvaluationConfig c;
  YamlFields y(node, "mem", "push_evaluation", &p);
  readConfig(y, &c);
  y.finish();
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(c.registration, RegistrationMethod::kShape);
  EXPECT_EQ(c.ransac.iterations, 50);
  EXPECT_EQ(c.dense.match_radius, 0.01);
  const YAML::Node bad = parseYaml("registration: magic\nransac: {iteration: 50}\n", "mem");
  Problems q;
  YamlFields z(bad, "mem", "push_evaluation", &q);
  readConfig(z, &c);
  z.finish();
  ASSERT_EQ(q.list().size(), 2u);
  EXPECT_EQ(q.list()[0].field, "push_evaluation.ransac.iteration");
  EXPECT_EQ(q.list()[1].field, "push_evaluation.registration");
}

TEST(PushEvaluation, SingleTexturedBoxIsEvidenceForOneItem) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.3, {0.08, 0.06, 0.06}, 2);
  const SyntheticBox pushed = movedBox(box, 0.04, 0.01, 10 * M_PI / 180);
  const SyntheticBox other = boxOnTable(0.70, -0.18, 0.0, {0.08, 0.06, 0.05}, 1);
  const Push p = makePush(scene({other, box}), scene({other, pushed}), 0.72, 0.0);
  const PushEvaluation e = evaluate(p);
  ASSERT_EQ(e.outcome, PushOutcome::kEvaluated) << e.reason;
  EXPECT_FALSE(e.topology_change);
  EXPECT_EQ(e.registration_used, "sparse");
  EXPECT_GE(e.num_sparse_pairs, 30);
  EXPECT_GE(e.candidates.size(), 1u);
  double m = 0, deg = 0;
  error(e.best_motion_B, box, pushed, &m, &deg);
  // Observed 0.25 mm and 0.24 deg; required tolerance 2 mm and 1 deg.
  EXPECT_LT(m, 0.002);
  EXPECT_LT(deg, 1.0);
  EXPECT_GE(e.best_score, 0.9);
  EXPECT_EQ(e.motion_class, MotionClass::kLarge);
  ASSERT_TRUE(e.likelihood_ratio.has_value());
  EXPECT_GT(*e.likelihood_ratio, 3.0);
  // Translation is measured at the unit's centroid: close to the box centre's 4.1 cm.
  EXPECT_NEAR(e.translation_m, (e.best_motion_B * e.target_centroid_B - e.target_centroid_B).norm(), 1e-12);
  EXPECT_NEAR(e.translation_m, std::hypot(0.04, 0.01), 0.01);
}

// Three boxes, the middle one with a regular checker of 7.5 mm cells: a 1.5 cm push moves
// the texture by exactly one period, so inside the box every corner looks as if nothing
// moved, and only the outline and the motion model tell the true motion. Frames ray cast
// here, not by the project's renderer.
struct CheckerPush {
  SyntheticBox left, checker, right;
};

CheckerPush checkerScene() {
  CheckerPush s{boxOnTable(0.70, 0.17, 0.2, {0.07, 0.06, 0.05}, 11), boxOnTable(0.72, 0.0, 0.0, {0.09, 0.07, 0.05}, 12),
                boxOnTable(0.70, -0.17, -0.3, {0.06, 0.06, 0.06}, 13)};
  s.checker.checker_cell_m = 0.0075;
  s.checker.color_bgr = cv::Vec3b(30, 30, 30);
  return s;
}

void expectRecovered(const SyntheticBox& before, const SyntheticBox& after, double dx, double dy, double dyaw_deg) {
  const CheckerPush s = checkerScene();
  const Push p = makePush(scene({s.left, before, s.right}), scene({s.left, after, s.right}), 0.72, 0.0);
  const PushEvaluation e = evaluate(p);
  ASSERT_EQ(e.outcome, PushOutcome::kEvaluated) << e.reason;
  EXPECT_EQ(e.registration_used, "sparse");
  double m = 0, deg = 0;
  error(e.best_motion_B, before, after, &m, &deg);
  EXPECT_LT(m, 0.002) << "push " << dx << ", " << dy << " m, " << dyaw_deg << " deg";
  EXPECT_LT(deg, 1.0);
  EXPECT_LT(tiltDeg(e.best_motion_B), 1.0);
  EXPECT_NEAR(e.rotation_deg, dyaw_deg, 1.0);
  EXPECT_GE(e.best_score, 0.95);
  ASSERT_TRUE(e.likelihood_ratio.has_value());
  EXPECT_GT(*e.likelihood_ratio, 1.0);
}

TEST(PushEvaluation, ACheckerBoxPushedStraightIsNotAliased) {
  const SyntheticBox box = checkerScene().checker;
  expectRecovered(box, movedBox(box, 0.015, 0.0, 0.0), 0.015, 0.0, 0.0);
}

TEST(PushEvaluation, ACheckerBoxPushedAndTurnedStaysFlat) {
  const SyntheticBox box = checkerScene().checker;
  expectRecovered(box, movedBox(box, 0.03, 0.0, 10 * M_PI / 180), 0.03, 0.0, 10.0);
}

TEST(PushEvaluation, TwoItemsMovingDifferentlyScoreLower) {
  // Two touching boxes, one unit; the push slides one and turns the other; they still touch.
  const SyntheticBox a = boxOnTable(0.74, -0.04, 0.0, {0.08, 0.08, 0.05}, 1);
  const SyntheticBox b = boxOnTable(0.74, 0.04, 0.0, {0.08, 0.08, 0.05}, 2);
  const SyntheticBox a2 = movedBox(a, 0.05, 0.0, 0.0), b2 = movedBox(b, 0.01, 0.0, 12 * M_PI / 180);
  const Push p = makePush(scene({a, b}), scene({a2, b2}), 0.74, 0.0);
  ASSERT_EQ(p.before.units.size(), 1u);
  ASSERT_EQ(p.after.units.size(), 1u);
  const PushEvaluation e = evaluate(p);
  ASSERT_EQ(e.outcome, PushOutcome::kEvaluated) << e.reason;
  // The cascade finds both motions; neither explains the whole unit.
  EXPECT_GE(e.candidates.size(), 2u);
  EXPECT_LT(e.best_score, 0.7);
  ASSERT_TRUE(e.likelihood_ratio.has_value());
  EXPECT_LT(*e.likelihood_ratio, 1.0);
}

TEST(PushEvaluation, UntexturedBoxFallsBackToShape) {
  SyntheticBox box = boxOnTable(0.72, 0.0, 0.2, {0.10, 0.06, 0.05}, 3);
  box.textured = false;
  const SyntheticBox pushed = movedBox(box, 0.04, 0.0, 8 * M_PI / 180);
  const Push p = makePush(scene({box}), scene({pushed}), 0.72, 0.0);
  const PushEvaluation e = evaluate(p);
  ASSERT_EQ(e.outcome, PushOutcome::kEvaluated) << e.reason;
  EXPECT_EQ(e.registration_used, "shape");
  EXPECT_LT(e.num_sparse_pairs, PushEvaluationConfig{}.min_sparse_pairs);
  EXPECT_GT(e.best_score, 0.8);
  double m = 0, deg = 0;
  error(e.best_motion_B, box, pushed, &m, &deg);
  // Shape alone is less precise than corners (partial views bias the centroid); observed
  // 0.8 mm and 0.4 deg, tolerance 1 cm and 3 deg.
  EXPECT_LT(m, 0.01);
  EXPECT_LT(deg, 3.0);
}

TEST(PushEvaluation, ShapeCanBeTheOnlyMethod) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.2, {0.10, 0.06, 0.05}, 4);
  const Push p = makePush(scene({box}), scene({movedBox(box, 0.03, 0.0, 0.0)}), 0.72, 0.0);
  PushEvaluationConfig c;
  c.registration = RegistrationMethod::kShape;
  const PushEvaluation e = evaluate(p, c);
  ASSERT_EQ(e.outcome, PushOutcome::kEvaluated) << e.reason;
  EXPECT_EQ(e.registration_used, "shape");
  EXPECT_EQ(e.num_sparse_pairs, 0);
  for (const RigidCandidate& cand : e.candidates) EXPECT_EQ(cand.source, CandidateSource::kShape);
}

TEST(PushEvaluation, NoMotionGivesNoRatio) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.2, {0.10, 0.06, 0.05}, 5);
  const Push p = makePush(scene({box}), scene({box}), 0.72, 0.0);
  const PushEvaluation e = evaluate(p);
  EXPECT_EQ(e.outcome, PushOutcome::kNoMotion);
  EXPECT_FALSE(e.likelihood_ratio.has_value());
  EXPECT_FALSE(e.topology_change);
}

TEST(PushEvaluation, TopologyChangeIsReported) {
  const SyntheticBox a = boxOnTable(0.74, -0.04, 0.0, {0.08, 0.08, 0.05}, 1);
  const SyntheticBox b = boxOnTable(0.74, 0.04, 0.0, {0.08, 0.08, 0.05}, 2);
  const Push p = makePush(scene({a, b}), scene({movedBox(a, 0.0, -0.05, 0.0), movedBox(b, 0.01, 0.0, 0.0)}), 0.74, 0.0);
  const PushEvaluation e = evaluate(p);
  EXPECT_EQ(e.outcome, PushOutcome::kTopologyChange);
  EXPECT_TRUE(e.topology_change);
  EXPECT_FALSE(e.topology_reason.empty());
  EXPECT_FALSE(e.likelihood_ratio.has_value());
}

TEST(PushEvaluation, AccumulateAddsEvaluatedPushesAndResetsOnTopologyChange) {
  LikelihoodAccumulator acc;
  PushEvaluation e;
  e.outcome = PushOutcome::kEvaluated;
  e.likelihood_ratio = 4.0;
  accumulate(e, &acc);
  accumulate(e, &acc);
  EXPECT_DOUBLE_EQ(acc.ratio(), 16.0);
  PushEvaluation none;  // no motion: no evidence
  accumulate(none, &acc);
  EXPECT_EQ(acc.numPushes(), 2);
  PushEvaluation topology;
  topology.outcome = PushOutcome::kTopologyChange;
  accumulate(topology, &acc);
  EXPECT_EQ(acc.numPushes(), 0);
  EXPECT_EQ(acc.ratio(), 1.0);
}

TEST(PushEvaluation, TheLevelsRatioCountsOnceForEachTarget) {
  LikelihoodAccumulator acc;
  PushEvaluation e;
  e.outcome = PushOutcome::kEvaluated;
  e.likelihood_ratio = 2.0;
  e.levels_ratio = 3.0;
  accumulate(e, &acc);
  EXPECT_DOUBLE_EQ(acc.ratio(), 6.0);
  accumulate(e, &acc);
  EXPECT_DOUBLE_EQ(acc.ratio(), 12.0);  // the second push on the target: motion only
  EXPECT_EQ(acc.numPushes(), 2);
  PushEvaluation topology;
  topology.outcome = PushOutcome::kTopologyChange;
  accumulate(topology, &acc);
  accumulate(e, &acc);
  EXPECT_DOUBLE_EQ(acc.ratio(), 6.0);  // a new target: its levels count again
}

TEST(PushEvaluation, UnknownTargetThrows) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.2, {0.10, 0.06, 0.05}, 5);
  Push p = makePush(scene({box}), scene({box}), 0.72, 0.0);
  p.target = 7;
  EXPECT_THROW(evaluate(p), InputError);
}

TEST(PushEvaluation, SameSeedGivesIdenticalJson) {
  const SyntheticBox box = boxOnTable(0.72, 0.0, 0.3, {0.08, 0.06, 0.06}, 2);
  const Push p = makePush(scene({box}), scene({movedBox(box, 0.03, 0.02, 0.1)}), 0.72, 0.0);
  const std::string a = toJson(evaluate(p, {}, 9)).dump(2), b = toJson(evaluate(p, {}, 9)).dump(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("\"likelihood_ratio\""), std::string::npos);
}

}  // namespace
}  // namespace singulate::perception
