// Tests for decision/pile_interaction: the Fig. 3 control flow of each strategy
// against a scripted fake robot (synthetic frames, real perception and planning).
#include "decision/pile_interaction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "tests/decision/scripted_robot.h"

namespace singulate::decision {
namespace {

using testing::boxOnTable;
using testing::ScriptedRobot;
using testing::SyntheticScene;

// A model whose ratio is the same for every well-matched push (dense score >= 0.5,
// which a rigid textured box always reaches): 1.98 when `favours_single`, else 0.505.
perception::LikelihoodModel constantModel(bool favours_single) {
  perception::LikelihoodModel m(2);
  const std::vector<double> peaked = {0.0, 98.0}, flat = {48.0, 48.0};
  for (perception::MotionClass motion : {perception::MotionClass::kSmall, perception::MotionClass::kLarge}) {
    m.setCounts(motion, perception::PileLabel::kSingle, favours_single ? peaked : flat);
    m.setCounts(motion, perception::PileLabel::kMultiple, favours_single ? flat : peaked);
  }
  return m;
}

SyntheticScene scene(const std::vector<testing::SyntheticBox>& boxes) {
  SyntheticScene s;
  s.boxes = boxes;
  return s;
}

// One textured box in the middle of the view.
SyntheticScene oneBox(double x = 0.75) { return scene({boxOnTable(x, 0.0, 0.0, {0.06, 0.05, 0.04}, 1)}); }

InteractionConfig config(const std::string& strategy) {
  InteractionConfig c;
  c.strategy = strategy;
  return c;
}

struct Outcome {
  EpisodeResult result;
  std::string kinds;  // "P" per push, "G" per grasp
};

Outcome runEpisode(const InteractionConfig& c, ScriptedRobot& robot, const perception::LikelihoodModel& model,
                   EpisodeObserver* observer = nullptr, std::uint64_t seed = 7) {
  RandomGenerator rng(seed);
  const auto strategy = makeStrategy(c);
  PileInteraction loop(c, *strategy, model, robot, rng, observer);
  Outcome r{loop.run(), ""};
  for (const ActionRecord& a : r.result.actions) r.kinds += a.kind == ActionKind::kPush ? "P" : "G";
  return r;
}

TEST(PileInteraction, GraspOnlyGraspsEveryTimeSmallestFirst) {
  ScriptedRobot robot(
      scene({boxOnTable(0.70, -0.15, 0.0, {0.08, 0.07, 0.04}, 1), boxOnTable(0.75, 0.0, 0.0, {0.04, 0.04, 0.04}, 2),
             boxOnTable(0.80, 0.15, 0.0, {0.06, 0.05, 0.04}, 3)}));
  robot.grasp_succeeds = {true, false, true, true};
  const Outcome r = runEpisode(config("grasp-only"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "GGGG");
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete) << r.result.reason;
  EXPECT_EQ(r.result.items_counted, 3);
  EXPECT_EQ(r.result.grasp_attempts, 4);
  EXPECT_EQ(r.result.pushes, 0);
  EXPECT_EQ(robot.boxesOnTable(), 0);
  // Always a fresh selection of the smallest unit: 16, then 30 (twice, one empty grasp), then 56 cm^2.
  const std::vector<double> areas_cm2 = {16, 30, 30, 56};
  for (std::size_t i = 0; i < r.result.actions.size(); ++i) {
    const ActionRecord& a = r.result.actions[i];
    EXPECT_EQ(a.selection, "highest_utility") << i;
    EXPECT_NEAR(a.target_footprint_area_m2 * 1e4, areas_cm2[i], 0.2 * areas_cm2[i]) << i;  // seen from above, ~10 %
  }
  EXPECT_FALSE(r.result.actions[1].counted);
  EXPECT_EQ(r.result.actions[1].target_fate, TargetFate::kKept);
}

TEST(PileInteraction, FixedPushesKTimesBeforeTheFirstGrasp) {
  for (int k : {2, 5}) {
    ScriptedRobot robot(oneBox());
    robot.push_scale = 0.3;
    InteractionConfig c = config("fixed");
    c.pushes_before_grasp = k;
    const Outcome r = runEpisode(c, robot, constantModel(true));
    EXPECT_EQ(r.kinds, std::string(static_cast<std::size_t>(k), 'P') + "G") << "K = " << k;
    EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
    EXPECT_EQ(r.result.pushes, k);
    EXPECT_EQ(r.result.items_counted, 1);
    for (int i = 1; i <= k; ++i) EXPECT_EQ(r.result.actions[static_cast<std::size_t>(i)].selection, "continue") << i;
  }
}

TEST(PileInteraction, FixedPushesOnceBetweenFailedGrasps) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  robot.grasp_succeeds = {false, false, true};
  const Outcome r = runEpisode(config("fixed"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "PPGPGPG");
  EXPECT_EQ(r.result.items_counted, 1);
  EXPECT_EQ(r.result.grasp_attempts, 3);
  const ActionRecord& failed = r.result.actions[2];
  EXPECT_FALSE(failed.counted);
  EXPECT_EQ(failed.target_fate, TargetFate::kKept);
  EXPECT_EQ(failed.target_after.grasps_on_target, 1);
  EXPECT_EQ(failed.target_after.pushes_since_last_grasp, 0);
  EXPECT_EQ(r.result.actions[3].selection, "continue");
}

TEST(PileInteraction, AdaptiveNeverGraspsBeforeTwoPushes) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  InteractionConfig c = config("adaptive");
  c.ratio_threshold = 1.0;  // passed after the first push already
  const Outcome r = runEpisode(c, robot, constantModel(true));
  EXPECT_EQ(r.kinds, "PPG");
  ASSERT_TRUE(r.result.actions[0].push_ratio.has_value()) << r.result.actions[0].fate_reason;
  EXPECT_GT(r.result.actions[0].target_after.ratio, 1.0);
}

TEST(PileInteraction, AdaptiveGraspsOnceTheRatioPassesAndAgainAfterAFurtherPush) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  robot.grasp_succeeds = {false, true};
  const perception::LikelihoodModel model = constantModel(true);
  InteractionConfig c = config("adaptive");
  c.ratio_threshold = 6.0;
  const Outcome r = runEpisode(c, robot, model);
  // 1.98^2 = 3.9 < 6 <= 1.98^3 = 7.8: the third push makes it; after the empty grasp
  // the ratio is still above r, so one push and grasp again.
  EXPECT_EQ(r.kinds, "PPPGPG");
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  const double per_push = model.ratio(0.99, perception::MotionClass::kSmall);
  for (int i : {0, 1, 2, 4}) {
    const ActionRecord& a = r.result.actions[static_cast<std::size_t>(i)];
    ASSERT_TRUE(a.push_ratio.has_value()) << i << ": " << a.fate_reason;
    EXPECT_NEAR(*a.push_ratio, per_push, 1e-12);
  }
  EXPECT_LT(r.result.actions[1].target_after.ratio, 6.0);
  EXPECT_GE(r.result.actions[2].target_after.ratio, 6.0);
  EXPECT_NEAR(r.result.actions[4].target_after.ratio, std::pow(per_push, 4), 1e-9);
}

TEST(PileInteraction, AdaptiveNeverGraspsBelowTheThresholdAndResetsAfterTenPushes) {
  // 10 cm further from the robot than the other tests' box: its 14 pushes drift it ~9 cm
  // towards -x, and it must stay more than the planner's clearance horizon from the
  // workspace edge so that every push keeps the same geometry and is evaluated.
  ScriptedRobot robot(oneBox(0.85));
  robot.push_scale = 0.2;
  InteractionConfig c = config("adaptive");
  c.max_actions = 14;
  c.grasp_at_push_cap = false;  // the paper's rule
  const Outcome r = runEpisode(c, robot, constantModel(false));
  EXPECT_EQ(r.kinds, std::string(14, 'P'));
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(r.result.reason.find("action cap of 14"), std::string::npos) << r.result.reason;
  EXPECT_EQ(r.result.units_remaining, 1);
  // "More than 10 pushes": the target keeps its 11 pushes, then the same (smallest)
  // unit is selected afresh with new counters and evidence.
  for (int i = 0; i < 14; ++i) {
    const ActionRecord& a = r.result.actions[static_cast<std::size_t>(i)];
    EXPECT_EQ(a.selection, i == 0 || i == 11 ? "highest_utility" : "continue") << i;
    EXPECT_EQ(a.target_after.pushes_on_target, i < 11 ? i + 1 : i - 10) << i;
    EXPECT_LT(a.target_after.ratio, 1.0) << i;
  }
}

TEST(PileInteraction, AdaptiveGraspsOnceAtThePushCapThenResets) {
  ScriptedRobot robot(oneBox(0.85));
  robot.push_scale = 0.2;
  robot.grasp_succeeds = {false};
  InteractionConfig c = config("adaptive");
  c.max_actions = 14;
  const Outcome r = runEpisode(c, robot, constantModel(false));
  // 11 pushes never reach the ratio; the 12th action grasps (empty here), then the unit is
  // selected afresh and pushed again.
  EXPECT_EQ(r.kinds, std::string(11, 'P') + "G" + "PP");
  const ActionRecord& grasp = r.result.actions[11];
  EXPECT_EQ(grasp.selection, "continue");
  EXPECT_NE(grasp.reason.find("more than 10 pushes"), std::string::npos) << grasp.reason;
  EXPECT_LT(grasp.target_after.ratio, 1.0);
  EXPECT_EQ(r.result.actions[12].selection, "highest_utility");
  EXPECT_EQ(r.result.actions[12].target_after.pushes_on_target, 1);
}

TEST(PileInteraction, TopologyChangeResetsTheTarget) {
  // Two small touching boxes (one unit, 32 cm^2) and a large single box (80 cm^2).
  ScriptedRobot robot(
      scene({boxOnTable(0.75, -0.07, 0.0, {0.04, 0.04, 0.04}, 1), boxOnTable(0.75, -0.03, 0.0, {0.04, 0.04, 0.04}, 2),
             boxOnTable(0.75, 0.15, 0.0, {0.10, 0.08, 0.04}, 3)}),
      {0, 0, 1});
  robot.split_at_push[0] = 1;
  robot.push_scale = 0.3;
  InteractionConfig c = config("fixed");
  c.max_actions = 2;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.result.actions.size(), 2u);
  const ActionRecord& split = r.result.actions[0];
  EXPECT_NEAR(split.target_footprint_area_m2 * 1e4, 32, 6);
  EXPECT_EQ(split.target_fate, TargetFate::kTopologyChange) << split.fate_reason;
  EXPECT_EQ(split.target_after.unit_id, 0);
  EXPECT_EQ(split.target_after.pushes_on_target, 0);
  // A new target: the smallest unit again, now one of the small boxes; counting restarts.
  const ActionRecord& next = r.result.actions[1];
  EXPECT_EQ(next.selection, "highest_utility");
  EXPECT_NEAR(next.target_footprint_area_m2 * 1e4, 16, 4);
  EXPECT_EQ(next.kind, ActionKind::kPush);
  EXPECT_EQ(next.target_after.pushes_on_target, 1);
}

// A 4 cm tall box touching an 8 cm tall one: one unit whose top has two levels.
SyntheticScene lowBoxBesideTallBox() {
  return scene(
      {boxOnTable(0.75, -0.03, 0.0, {0.06, 0.06, 0.04}, 1), boxOnTable(0.75, 0.03, 0.0, {0.06, 0.06, 0.08}, 2)});
}

TEST(PileInteraction, TheUpperPartIsPushedUntilAPushOfItMovesTheUnitAsOne) {
  InteractionConfig c = config("adaptive");
  c.max_actions = 3;
  // Evidence of several items after every push: the upper part is pushed each time.
  ScriptedRobot several(lowBoxBesideTallBox(), {0, 0});
  several.push_scale = 0.3;
  const Outcome s = runEpisode(c, several, constantModel(false));
  ASSERT_EQ(s.kinds, "PPP");
  for (const ActionRecord& a : s.result.actions) {
    ASSERT_TRUE(a.push_plan.has_value());
    EXPECT_TRUE(a.push_plan->upper_part) << a.step;
    ASSERT_TRUE(a.push_ratio.has_value()) << a.step << ": " << a.fate_reason;
  }
  // Evidence of one item: after the first push of the upper part moved the unit as one, the
  // pushes meet its near side.
  ScriptedRobot one(lowBoxBesideTallBox(), {0, 0});
  one.push_scale = 0.3;
  const Outcome o = runEpisode(c, one, constantModel(true));
  ASSERT_EQ(o.kinds, "PPP");
  ASSERT_TRUE(o.result.actions[0].push_ratio.has_value()) << o.result.actions[0].fate_reason;
  EXPECT_GT(*o.result.actions[0].push_ratio, 1.0);
  EXPECT_TRUE(o.result.actions[0].push_plan->upper_part);
  EXPECT_FALSE(o.result.actions[1].push_plan->upper_part);
  EXPECT_FALSE(o.result.actions[2].push_plan->upper_part);
}

TEST(PileInteraction, GraspRemovesTheTargetAndTheTaskEndsWhenNoUnitsRemain) {
  ScriptedRobot robot(
      scene({boxOnTable(0.72, -0.1, 0.0, {0.05, 0.05, 0.04}, 1), boxOnTable(0.78, 0.1, 0.0, {0.06, 0.06, 0.04}, 2)}));
  robot.push_scale = 0.3;
  const Outcome r = runEpisode(config("fixed"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "PPGPPG");
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  EXPECT_EQ(r.result.items_counted, 2);
  EXPECT_EQ(r.result.units_remaining, 0);
  EXPECT_EQ(r.result.actions[2].target_fate, TargetFate::kRemoved);
  EXPECT_EQ(r.result.actions[3].selection, "highest_utility");
  EXPECT_EQ(r.result.observations, 7);
  EXPECT_EQ(robot.calls,
            (std::vector<std::string>{"observe", "push", "observe", "push", "observe", "grasp", "place", "observe",
                                      "push", "observe", "push", "observe", "grasp", "place", "observe"}));
  // Robot clock plus 2 s of perception per observation.
  EXPECT_DOUBLE_EQ(r.result.robot_clock_s, 7 * 1.0 + 4 * 10.0 + 2 * 12.0 + 2 * 8.0);
  EXPECT_DOUBLE_EQ(r.result.robot_time_s, r.result.robot_clock_s + 7 * 2.0);
}

TEST(PileInteraction, AnItemThatSlipsOutBeforeThePlaceIsNotCounted) {
  // The grasp held the box, but it slipped out on the way to the arrangement area and fell
  // back onto the table: not counted, and grasped again later (counted once in all).
  ScriptedRobot robot(scene({boxOnTable(0.72, -0.1, 0.0, {0.05, 0.05, 0.04}, 1)}));
  robot.slips_before_place = {true};
  const Outcome r = runEpisode(config("grasp-only"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "GG");
  ASSERT_EQ(r.result.actions.size(), 2u);
  ASSERT_TRUE(r.result.actions[0].place_report.has_value());
  EXPECT_FALSE(r.result.actions[0].place_report->delivered);
  EXPECT_FALSE(r.result.actions[0].counted);
  EXPECT_TRUE(r.result.actions[1].counted);
  EXPECT_EQ(r.result.items_counted, 1);
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
}

TEST(PileInteraction, EmptyTableIsCompleteWithoutActions) {
  ScriptedRobot robot(scene({}));
  const Outcome r = runEpisode(config("adaptive"), robot, constantModel(true));
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  EXPECT_TRUE(r.result.actions.empty());
  EXPECT_EQ(r.result.observations, 1);
}

TEST(PileInteraction, NoTablePlaneFailsTheEpisodeWithAReason) {
  // No table, only a slab tilted by 45 degrees: nothing horizontal to call a table.
  testing::SyntheticBox slab = boxOnTable(0.75, 0.0, 0.0, {0.3, 0.3, 0.02}, 1);
  slab.X_BO = Eigen::Translation3d(0.75, 0.0, 0.85) * Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX());
  SyntheticScene s = scene({slab});
  s.has_table = false;
  ScriptedRobot robot(s);
  const Outcome r = runEpisode(config("adaptive"), robot, constantModel(true));
  EXPECT_EQ(r.result.status, EpisodeStatus::kFailed);
  EXPECT_NE(r.result.reason.find("observation 0"), std::string::npos) << r.result.reason;
  EXPECT_TRUE(r.result.actions.empty());
}

TEST(PileInteraction, ActionCapEndsTheEpisodeAsIncomplete) {
  ScriptedRobot robot(oneBox());
  robot.grasp_succeeds = std::deque<bool>(10, false);
  InteractionConfig c = config("grasp-only");
  c.max_actions = 3;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  EXPECT_EQ(r.kinds, "GGG");
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_EQ(toJson(r.result)["status"], "incomplete");
  EXPECT_EQ(r.result.items_counted, 0);
}

TEST(PileInteraction, NoFeasiblePushFallsBackToAGrasp) {
  ScriptedRobot robot(
      scene({boxOnTable(0.72, -0.1, 0.0, {0.05, 0.05, 0.04}, 1), boxOnTable(0.78, 0.1, 0.0, {0.06, 0.06, 0.04}, 2)}));
  InteractionConfig c = config("fixed");
  c.push.gripper_clearance_m = 0.5;  // every start is near the other unit
  c.max_actions = 1;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.kinds, "G");
  EXPECT_NE(r.result.actions[0].reason.find("no feasible push"), std::string::npos) << r.result.actions[0].reason;
  EXPECT_FALSE(r.result.actions[0].push_plan.has_value());
  EXPECT_EQ(r.result.items_counted, 1);
}

// A 3 cm box (the smallest unit) with 5 cm boxes 1.5 cm away on all four sides: no test
// push of it has a clear start.
SyntheticScene boxedInBox() {
  const double off = 0.015 + 0.015 + 0.025;
  return scene({boxOnTable(0.75, 0.0, 0.0, {0.03, 0.03, 0.04}, 1), boxOnTable(0.75 + off, 0.0, 0.0, {0.05, 0.05, 0.04}, 2),
                boxOnTable(0.75 - off, 0.0, 0.0, {0.05, 0.05, 0.04}, 3), boxOnTable(0.75, off, 0.0, {0.05, 0.05, 0.04}, 4),
                boxOnTable(0.75, -off, 0.0, {0.05, 0.05, 0.04}, 5)});
}

TEST(PileInteraction, ABoxedInUnitWaitsForItsNeighboursInsteadOfAnUntestedGrasp) {
  InteractionConfig c = config("adaptive");
  c.max_actions = 8;
  ScriptedRobot robot(boxedInBox());
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_FALSE(r.result.actions.empty());
  const Eigen::Vector3d small(0.75, 0.0, 0.0);
  // The neighbours are tested and grasped first; the small box is not grasped untested.
  const ActionRecord& first = r.result.actions[0];
  EXPECT_EQ(first.kind, ActionKind::kPush);
  EXPECT_GT((first.target_centroid_B - small).head<2>().norm(), 0.03);
  for (const ActionRecord& a : r.result.actions) {
    EXPECT_EQ(a.reason.find("no feasible push"), std::string::npos) << "step " << a.step << ": " << a.reason;
  }
  EXPECT_GE(r.result.items_counted, 1);

  // With the rule off, the smallest unit is grasped at once, untested.
  c.defer_boxed_in_units = false;
  ScriptedRobot at_once(boxedInBox());
  const Outcome g = runEpisode(c, at_once, constantModel(true));
  ASSERT_FALSE(g.result.actions.empty());
  EXPECT_EQ(g.result.actions[0].kind, ActionKind::kGrasp);
  EXPECT_LT((g.result.actions[0].target_centroid_B - small).head<2>().norm(), 0.01);
  EXPECT_NE(g.result.actions[0].reason.find("no feasible push"), std::string::npos) << g.result.actions[0].reason;
}

// A 3 cm box (the smallest unit) with 5 cm boxes 8 mm away on its +x and +y sides (far enough
// apart to be segmented apart): its clear test pushes all head into a neighbour.
SyntheticScene boxInACorner() {
  return scene({boxOnTable(0.75, 0.0, 0.0, {0.03, 0.03, 0.04}, 1),
                boxOnTable(0.75 + 0.015 + 0.008 + 0.025, 0.0, 0.0, {0.05, 0.05, 0.04}, 2),
                boxOnTable(0.74, 0.015 + 0.008 + 0.025, 0.0, {0.05, 0.05, 0.04}, 3)});
}

TEST(PileInteraction, ACrampedUnitWaitsForANeighbourWithRoomToBePushed) {
  InteractionConfig c = config("adaptive");
  c.max_actions = 1;
  c.min_room_ahead_m = 0.015;  // above the 8 mm gaps (and what the seen footprints make of them)
  const Eigen::Vector3d small(0.75, 0.0, 0.0);
  ScriptedRobot robot(boxInACorner());
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.kinds, "P");
  EXPECT_GT((r.result.actions[0].target_centroid_B - small).head<2>().norm(), 0.03) << "a neighbour first";
  EXPECT_GT(r.result.actions[0].push_plan->forward_clearance_m, c.min_room_ahead_m);

  // With the rule off, the smallest unit is tested first, into its neighbour.
  c.min_room_ahead_m = 0.0;
  ScriptedRobot at_once(boxInACorner());
  const Outcome g = runEpisode(c, at_once, constantModel(true));
  ASSERT_EQ(g.kinds, "P");
  EXPECT_LT((g.result.actions[0].target_centroid_B - small).head<2>().norm(), 0.01);
  EXPECT_LT(g.result.actions[0].push_plan->forward_clearance_m, 0.015);
}

TEST(PileInteraction, PushesDoNotStrandTheTargetBeyondTheArmsReach) {
  // A 6 x 5 cm box at x = 0.75 with a long neighbour 6 cm behind it: the best push is along
  // +x, towards the reach limit at x = 0.77. Unchecked, two such pushes (2 cm each) leave the
  // box where the grasp fails (the grasp planner not asking for reach either, or it would
  // take the box by its near end); with the push planner asking the robot, the pushes go
  // elsewhere.
  auto make_robot = [] {
    ScriptedRobot robot(scene({boxOnTable(0.75, 0.0, 0.0, {0.06, 0.05, 0.04}, 1),
                               boxOnTable(0.63, 0.0, 0.0, {0.06, 0.40, 0.04}, 2)}),
                        {0, 1});
    robot.max_reach_x_m = 0.77;
    return robot;
  };
  InteractionConfig c = config("fixed");
  c.max_actions = 3;
  c.push.check_reach = false;
  c.grasp.max_reach_checks = 0;
  ScriptedRobot unchecked_robot = make_robot();
  const Outcome unchecked = runEpisode(c, unchecked_robot, constantModel(true));
  ASSERT_EQ(unchecked.kinds, "PPG");
  EXPECT_GT(unchecked.result.failed_actions, 0);
  EXPECT_EQ(unchecked.result.items_counted, 0);

  c.push.check_reach = true;
  ScriptedRobot robot = make_robot();
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.kinds, "PPG");
  EXPECT_EQ(r.result.failed_actions, 0);
  EXPECT_EQ(r.result.items_counted, 1);
  for (const ActionRecord& a : r.result.actions) {
    if (a.push_plan) {
      EXPECT_EQ(robot.whyUnreachable(*a.push_plan), "") << "step " << a.step;
    }
  }
}

TEST(PileInteraction, AUnitCutByTheEdgeOfTheViewIsLeftAlone) {
  // One box in view and one reaching 1.5 cm in across the workspace side at y = -0.38 (as an
  // arranged item reaching in from the arrangement area does): only the first is grasped, and
  // the task is complete with the cut one named in the reason.
  ScriptedRobot robot(scene({boxOnTable(0.70, -0.39, 0.0, {0.06, 0.05, 0.04}, 1),
                             boxOnTable(0.75, 0.0, 0.0, {0.08, 0.06, 0.04}, 2)}));
  const Outcome r = runEpisode(config("grasp-only"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "G");
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  EXPECT_EQ(r.result.units_remaining, 0);
  EXPECT_EQ(r.result.units_cut_by_workspace, 1);
  EXPECT_NE(r.result.reason.find("1 cut by the edge"), std::string::npos) << r.result.reason;
  EXPECT_EQ(robot.boxesOnTable(), 1);
}

TEST(PileInteraction, AUnitCutByTheEdgeButMostlyInsideIsPushedBackInThenGrasped) {
  // A box straddling the side at y = -0.38 with most of it inside (seen centroid ~2 cm in):
  // even grasp-only pushes it back inward (+y) first, then grasps it whole.
  ScriptedRobot robot(scene({boxOnTable(0.70, -0.365, 0.0, {0.06, 0.05, 0.04}, 1)}));
  const Outcome r = runEpisode(config("grasp-only"), robot, constantModel(true));
  ASSERT_EQ(r.kinds, "PG");
  const ActionRecord& push = r.result.actions[0];
  EXPECT_TRUE(push.inward_push);
  EXPECT_FALSE(push.push_evaluation.has_value());  // an inward push tests nothing
  ASSERT_TRUE(push.push_plan.has_value());
  EXPECT_GT(push.push_plan->direction_B.y(), 0.99);
  EXPECT_LT(push.push_plan->start_B.y(), -0.38);  // behind the part beyond the edge
  EXPECT_EQ(r.result.actions[1].target_after.pushes_on_target, 0);  // a fresh target
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  EXPECT_EQ(r.result.items_counted, 1);
  EXPECT_EQ(robot.boxesOnTable(), 0);
}

TEST(PileInteraction, AnEdgeUnitThatCannotBePushedInIsTriedAnotherWayThenLeft) {
  // Every push fails: the inward push turns away from each failed direction, and the spot is
  // given up on (the episode ends incomplete, not at the action cap).
  ScriptedRobot robot(scene({boxOnTable(0.70, -0.365, 0.0, {0.06, 0.05, 0.04}, 1)}));
  robot.failing_pushes = 1000;
  InteractionConfig c = config("grasp-only");
  c.max_actions = 50;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  EXPECT_EQ(r.kinds.find('G'), std::string::npos);
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_LT(r.result.actions.size(), 10u);
  ASSERT_GE(robot.push_directions_B.size(), 2u);
  EXPECT_LT(robot.push_directions_B[0].dot(robot.push_directions_B[1]), std::cos(20.0 * M_PI / 180.0) + 1e-9);
}

TEST(PileInteraction, FailedPushIsRecordedAndItsDirectionAvoided) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  robot.failing_pushes = 1;
  const Outcome r = runEpisode(config("fixed"), robot, constantModel(true));
  // The failed push counts on the target (it is in the action history) but not as an
  // executed push of Table II.
  EXPECT_EQ(r.kinds, "PPG");
  EXPECT_EQ(r.result.failed_actions, 1);
  EXPECT_EQ(r.result.pushes, 1);
  EXPECT_EQ(r.result.actions[0].robot_report.status, ActionStatus::kFailed);
  EXPECT_EQ(r.result.actions[0].target_fate, TargetFate::kKept);
  // The planner was told to avoid the failed direction.
  ASSERT_EQ(robot.push_directions_B.size(), 2u);
  EXPECT_LT(robot.push_directions_B[0].dot(robot.push_directions_B[1]), std::cos(20.0 * M_PI / 180.0));
}

TEST(PileInteraction, ASpotWhereActionsKeepFailingIsLeftForTheOtherUnits) {
  // A small box (the first target) and a larger one 30 cm away; the robot cannot push the
  // small one (3 failures, as for a unit beyond the arm's reach): the loop drops it and
  // turns to the larger box instead of pushing the small one until the action cap.
  ScriptedRobot robot(scene({boxOnTable(0.75, -0.1, 0.0, {0.04, 0.04, 0.04}, 1),
                             boxOnTable(0.75, 0.2, 0.0, {0.08, 0.06, 0.04}, 2)}),
                      {0, 1});
  robot.push_scale = 0.3;
  robot.failing_pushes = 3;
  InteractionConfig c = config("adaptive");  // failed pushes give no evidence: it keeps pushing
  c.max_actions = 5;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.result.actions.size(), 5u);
  const Eigen::Vector3d small = r.result.actions[0].target_centroid_B;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.result.actions[static_cast<std::size_t>(i)].robot_report.status, ActionStatus::kFailed) << i;
    EXPECT_LT((r.result.actions[static_cast<std::size_t>(i)].target_centroid_B - small).norm(), 0.01) << i;
  }
  const ActionRecord& next = r.result.actions[3];
  EXPECT_EQ(next.selection, "highest_utility");
  EXPECT_GT((next.target_centroid_B - small).norm(), 0.2) << "the loop went back to the failing spot";

  // With the rule off (a huge count) the small box stays the target.
  c.max_failed_actions_at_spot = 1000;
  ScriptedRobot again(scene({boxOnTable(0.75, -0.1, 0.0, {0.04, 0.04, 0.04}, 1),
                             boxOnTable(0.75, 0.2, 0.0, {0.08, 0.06, 0.04}, 2)}),
                      {0, 1});
  again.push_scale = 0.3;
  again.failing_pushes = 3;
  const Outcome kept = runEpisode(c, again, constantModel(true));
  EXPECT_LT((kept.result.actions[3].target_centroid_B - small).norm(), 0.01);
}

TEST(PileInteraction, UnitsTheRobotCannotActOnEndTheEpisodeTakingTurns) {
  // Every push fails (both boxes beyond the arm's reach, say): each spot is given up on in
  // turn, the least given up on first, and once both were given up on twice the episode
  // ends as incomplete, long before the action cap.
  ScriptedRobot robot(scene({boxOnTable(0.75, -0.1, 0.0, {0.04, 0.04, 0.04}, 1),
                             boxOnTable(0.75, 0.2, 0.0, {0.08, 0.06, 0.04}, 2)}),
                      {0, 1});
  robot.failing_pushes = 1000;
  InteractionConfig c = config("adaptive");
  c.max_actions = 400;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  ASSERT_EQ(r.result.actions.size(), 12u) << r.result.reason;
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(r.result.reason.find("could not act on the 2 units"), std::string::npos) << r.result.reason;
  const Eigen::Vector3d small = r.result.actions[0].target_centroid_B;
  for (std::size_t i = 0; i < 12; ++i) {
    const bool on_small = (r.result.actions[i].target_centroid_B - small).norm() < 0.01;
    EXPECT_EQ(on_small, (i / 3) % 2 == 0) << "action " << i;
  }
}

TEST(PileInteraction, AGraspTheArmCannotReachIsNotSentAndItsSpotIsLeft) {
  // Two boxes, the far one wholly beyond the arm's reach (x > 0.80): grasp-only takes the
  // near one, sends no grasp to the far one, and ends naming the spot and the reason. With
  // the grasp planner not asking for reach (max_reach_checks 0) the far box takes futile
  // grasps until its spot is given up on.
  auto make_robot = [] {
    ScriptedRobot robot(
        scene({boxOnTable(0.70, -0.1, 0.0, {0.08, 0.06, 0.04}, 1), boxOnTable(0.86, 0.15, 0.0, {0.04, 0.04, 0.04}, 2)}),
        {0, 1});
    robot.max_reach_x_m = 0.80;
    return robot;
  };
  InteractionConfig c = config("grasp-only");
  c.max_actions = 30;
  ScriptedRobot robot = make_robot();
  const Outcome r = runEpisode(c, robot, constantModel(true));
  EXPECT_EQ(r.kinds, "G");
  EXPECT_EQ(r.result.items_counted, 1);
  EXPECT_EQ(r.result.failed_actions, 0);
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(r.result.reason.find("out of the arm's reach"), std::string::npos) << r.result.reason;
  EXPECT_NE(r.result.reason.find("at (0.8"), std::string::npos) << r.result.reason;

  c.grasp.max_reach_checks = 0;
  ScriptedRobot unchecked = make_robot();
  const Outcome blind = runEpisode(c, unchecked, constantModel(true));
  EXPECT_EQ(blind.result.items_counted, 1);
  EXPECT_EQ(blind.result.failed_actions, c.max_failed_actions_at_spot * c.max_give_ups_at_spot);
  EXPECT_NE(blind.result.reason.find("futile actions in a row"), std::string::npos) << blind.result.reason;
}

TEST(PileInteraction, ActionsThatChangeNothingGiveUpTheSpotLikeFailedOnes) {
  // A box the hand cannot take (every grasp closes on nothing) and pushes cannot move: the
  // fixed strategy's push, push, grasp changes nothing the camera sees, three times in a
  // row, so the spot is given up; the second time the episode ends instead of repeating the
  // same empty grasp until the action cap.
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.0;
  robot.grasp_succeeds = std::deque<bool>(100, false);
  InteractionConfig c = config("fixed");
  c.max_actions = 60;
  const Outcome r = runEpisode(c, robot, constantModel(true));
  EXPECT_EQ(r.kinds, "PPGPPG");
  EXPECT_EQ(r.result.status, EpisodeStatus::kIncomplete);
  EXPECT_NE(r.result.reason.find("could not act on the 1 units"), std::string::npos) << r.result.reason;
  for (const ActionRecord& a : r.result.actions) {
    EXPECT_TRUE(a.moved_nothing) << "step " << a.step << ": " << a.fate_reason;
    EXPECT_EQ(a.robot_report.status, ActionStatus::kDone);
  }

  // A push that moves the box is not futile: the same box, pushable, is grasped in the end.
  ScriptedRobot movable(oneBox());
  movable.push_scale = 0.3;
  movable.grasp_succeeds = {false, false, false, true};
  const Outcome moved = runEpisode(c, movable, constantModel(true));
  EXPECT_EQ(moved.result.items_counted, 1) << moved.result.reason;
  EXPECT_FALSE(moved.result.actions[0].moved_nothing);
}

TEST(PileInteraction, EmptyGraspThatMovesTheTargetKeepsFollowingIt) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  robot.grasp_succeeds = {false};
  robot.empty_grasp_shift_B = {0.03, 0.0};
  const Outcome r = runEpisode(config("fixed"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "PPGPG");
  const ActionRecord& empty = r.result.actions[2];
  EXPECT_EQ(empty.target_fate, TargetFate::kKept) << empty.fate_reason;
  EXPECT_NE(empty.fate_reason.find("empty grasp"), std::string::npos);
  EXPECT_EQ(r.result.actions[3].selection, "continue");
}

TEST(PileInteraction, PushingTheLastItemOutOfViewEndsTheTask) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 30.0;  // about a metre: off the table
  const Outcome r = runEpisode(config("adaptive"), robot, constantModel(true));
  EXPECT_EQ(r.kinds, "P");
  EXPECT_EQ(r.result.status, EpisodeStatus::kComplete);
  EXPECT_EQ(r.result.items_counted, 0);  // a lost item, for the ground truth to see
  EXPECT_NE(r.result.actions[0].target_fate, TargetFate::kKept);
}

// Counts the callbacks and checks their order.
class CountingObserver : public EpisodeObserver {
 public:
  void onObservation(int index, const Frame& frame, const perception::SegmentationResult&) override {
    EXPECT_EQ(index, observations++);
    EXPECT_TRUE(frame.hasLabels());  // the runner gets the frame as observed, ground truth and all
  }
  void onActionPlanned(const ActionRecord& record) override {
    EXPECT_EQ(record.step, planned++);
    EXPECT_TRUE(record.push_plan.has_value() || record.grasp_plan.has_value());
  }
  void onAction(const ActionRecord& record) override {
    EXPECT_EQ(record.step, actions++);
    EXPECT_EQ(record.observation_after, observations - 1);
  }
  int observations = 0, planned = 0, actions = 0;
};

TEST(PileInteraction, ObserverSeesEveryObservationAndAction) {
  ScriptedRobot robot(oneBox());
  robot.push_scale = 0.3;
  CountingObserver observer;
  const Outcome r = runEpisode(config("fixed"), robot, constantModel(true), &observer);
  EXPECT_EQ(observer.observations, r.result.observations);
  EXPECT_EQ(observer.planned, 3);
  EXPECT_EQ(observer.actions, 3);
}

TEST(PileInteraction, SameSeedGivesIdenticalEpisodes) {
  auto once = [] {
    ScriptedRobot robot(
        scene({boxOnTable(0.72, -0.1, 0.0, {0.05, 0.05, 0.04}, 1), boxOnTable(0.78, 0.1, 0.0, {0.06, 0.06, 0.04}, 2)}));
    robot.push_scale = 0.3;
    robot.grasp_succeeds = {false};
    const Outcome r = runEpisode(config("adaptive"), robot, constantModel(true));
    std::string text = toJson(r.result).dump() + "\n";
    for (const ActionRecord& a : r.result.actions) text += toJson(a).dump() + "\n";
    return text;
  };
  const std::string a = once();
  EXPECT_EQ(a, once());
  EXPECT_NE(a.find("\"kind\":\"grasp\""), std::string::npos);
}

TEST(PileInteraction, InvalidConfigThrows) {
  ScriptedRobot robot(oneBox());
  InteractionConfig c = config("adaptive");
  c.max_actions = 0;
  RandomGenerator rng(1);
  AdaptiveStrategy s(6.0, 2);
  const perception::LikelihoodModel m = constantModel(true);
  EXPECT_THROW(PileInteraction(c, s, m, robot, rng), InputError);
}

}  // namespace
}  // namespace singulate::decision
