// Tests for decision/strategy: ConfidentOfSingulation of each strategy on target states.
#include "decision/strategy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace singulate::decision {
namespace {

TargetState state(int pushes, int pushes_since_grasp, int grasps, double ratio, std::optional<ActionKind> last) {
  TargetState t;
  t.unit_id = 1;
  t.pushes_on_target = pushes;
  t.pushes_since_last_grasp = pushes_since_grasp;
  t.grasps_on_target = grasps;
  t.ratio = ratio;
  t.log_ratio = std::log(ratio);
  t.last_action = last;
  return t;
}

TEST(GraspOnlyStrategy, AlwaysConfidentAndNeverKeepsTheTarget) {
  GraspOnlyStrategy s;
  EXPECT_TRUE(s.confidentOfSingulation(TargetState{}));
  EXPECT_TRUE(s.confidentOfSingulation(state(0, 0, 3, 0.01, ActionKind::kGrasp)));
  EXPECT_FALSE(s.continuesTesting());
  EXPECT_EQ(s.name(), "grasp-only");
}

TEST(FixedPushingStrategy, KPushesBeforeTheFirstGrasp) {
  for (int k : {0, 2, 5}) {
    FixedPushingStrategy s(k);
    for (int pushes = 0; pushes <= 7; ++pushes) {
      EXPECT_EQ(s.confidentOfSingulation(state(pushes, pushes, 0, 1.0, std::nullopt)), pushes >= k)
          << "K = " << k << ", pushes = " << pushes;
    }
  }
}

TEST(FixedPushingStrategy, OnePushBetweenGraspsThatCountedNothing) {
  FixedPushingStrategy s(2);
  EXPECT_FALSE(s.confidentOfSingulation(state(2, 0, 1, 1.0, ActionKind::kGrasp)));
  EXPECT_TRUE(s.confidentOfSingulation(state(3, 1, 1, 1.0, ActionKind::kPush)));
  EXPECT_FALSE(s.confidentOfSingulation(state(3, 0, 2, 1.0, ActionKind::kGrasp)));
  EXPECT_TRUE(s.confidentOfSingulation(state(4, 1, 2, 1.0, ActionKind::kPush)));
  // The ratio plays no part.
  EXPECT_TRUE(s.confidentOfSingulation(state(2, 2, 0, 1e-9, ActionKind::kPush)));
  EXPECT_TRUE(s.continuesTesting());
}

TEST(AdaptiveStrategy, NeverBeforeMinPushesNorBelowTheThreshold) {
  AdaptiveStrategy s(6.0, 2);
  EXPECT_FALSE(s.confidentOfSingulation(state(0, 0, 0, 1.0, std::nullopt)));
  EXPECT_FALSE(s.confidentOfSingulation(state(1, 1, 0, 1000.0, ActionKind::kPush)));  // too few pushes
  EXPECT_FALSE(s.confidentOfSingulation(state(2, 2, 0, 5.99, ActionKind::kPush)));    // below r
  EXPECT_TRUE(s.confidentOfSingulation(state(2, 2, 0, 6.0, ActionKind::kPush)));
  EXPECT_TRUE(s.confidentOfSingulation(state(9, 9, 0, 50.0, ActionKind::kPush)));
}

TEST(AdaptiveStrategy, RatioOfExactlyRPassesInLogs) {
  AdaptiveStrategy s(6.0, 2);
  TargetState t = state(2, 2, 0, 6.0, ActionKind::kPush);
  t.log_ratio = std::log(2.0) + std::log(3.0);
  EXPECT_TRUE(s.confidentOfSingulation(t));
}

TEST(AdaptiveStrategy, AfterAFailedGraspOnlyAfterAFurtherPush) {
  AdaptiveStrategy s(6.0, 2);
  EXPECT_FALSE(s.confidentOfSingulation(state(3, 0, 1, 20.0, ActionKind::kGrasp)));
  EXPECT_TRUE(s.confidentOfSingulation(state(4, 1, 1, 20.0, ActionKind::kPush)));
  EXPECT_FALSE(s.confidentOfSingulation(state(4, 1, 1, 2.0, ActionKind::kPush)));
}

TEST(MakeStrategy, BuildsEachNamedStrategy) {
  InteractionConfig c;
  c.strategy = "grasp-only";
  EXPECT_EQ(makeStrategy(c)->name(), "grasp-only");
  c.strategy = "fixed";
  c.pushes_before_grasp = 5;
  auto fixed = makeStrategy(c);
  ASSERT_EQ(fixed->name(), "fixed");
  EXPECT_EQ(dynamic_cast<const FixedPushingStrategy&>(*fixed).pushesBeforeGrasp(), 5);
  c.strategy = "adaptive";
  c.ratio_threshold = 4.0;
  auto adaptive = makeStrategy(c);
  ASSERT_EQ(adaptive->name(), "adaptive");
  EXPECT_EQ(dynamic_cast<const AdaptiveStrategy&>(*adaptive).ratioThreshold(), 4.0);
}

TEST(MakeStrategy, UnknownNameThrowsNamingStrategy) {
  InteractionConfig c;
  c.strategy = "greedy";
  try {
    makeStrategy(c);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].field, "strategy");
    EXPECT_NE(e.problems()[0].message.find("greedy"), std::string::npos);
  }
}

}  // namespace
}  // namespace singulate::decision
