// Tests for decision/action_history: names and the episode-log JSON of a record.
#include "decision/action_history.h"

#include <gtest/gtest.h>

namespace singulate::decision {
namespace {

TEST(ActionHistory, Names) {
  EXPECT_EQ(toString(ActionKind::kPush), "push");
  EXPECT_EQ(toString(ActionKind::kGrasp), "grasp");
  EXPECT_EQ(toString(TargetFate::kTopologyChange), "topology_change");
  EXPECT_EQ(toString(TargetFate::kVanished), "vanished");
}

TEST(ActionHistory, GraspRecordJsonHasStableKeysAndRoundedNumbers) {
  ActionRecord r;
  r.step = 3;
  r.kind = ActionKind::kGrasp;
  r.selection = "continue";
  r.reason = "confident";
  r.target_unit_id = 2;
  r.target_centroid_B = {0.7512345, -0.0123456, 0.77};
  r.grasp_plan = GraspPlan{};
  GraspReport g;
  g.holding = true;
  g.fingertip_gap_m = 0.0412345;
  r.grasp_report = g;
  r.counted = true;
  r.target_fate = TargetFate::kRemoved;
  const nlohmann::ordered_json j = toJson(r);
  std::string keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys += it.key() + ",";
  EXPECT_EQ(keys,
            "step,kind,selection,reason,target,observation_before,observation_after,grasp_plan,grasp_report,counted,"
            "robot_report,target_fate,fate_reason,moved_nothing,target_after_id,target_after,robot_clock_s,");
  EXPECT_DOUBLE_EQ(j["target"]["centroid_B"][0].get<double>(), 0.7512);
  EXPECT_DOUBLE_EQ(j["grasp_report"]["fingertip_gap_m"].get<double>(), 0.04123);
  EXPECT_EQ(j["target_fate"], "removed");
  EXPECT_EQ(j["target_after"]["last_action"], "");
}

TEST(ActionHistory, PushRecordJsonHasPlanAndRatio) {
  ActionRecord r;
  r.push_plan = PushPlan{};
  r.push_ratio = 2.5;
  r.target_after.last_action = ActionKind::kPush;
  const nlohmann::ordered_json j = toJson(r);
  EXPECT_TRUE(j.contains("push_plan"));
  EXPECT_EQ(j["push_ratio"], 2.5);
  EXPECT_FALSE(j.contains("counted"));
  EXPECT_EQ(j["target_after"]["last_action"], "push");
}

}  // namespace
}  // namespace singulate::decision
