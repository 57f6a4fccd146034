// Tests for metrics/table2: rows computed from constructed ground truth, checked
// against columns of the paper's Table II.
#include "metrics/table2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace singulate::metrics {
namespace {

std::vector<GraspOutcome> repeat(GraspOutcome g, int n) {
  return std::vector<GraspOutcome>(static_cast<std::size_t>(n), g);
}

void append(std::vector<GraspOutcome>* v, const std::vector<GraspOutcome>& more) {
  v->insert(v->end(), more.begin(), more.end());
}

// Table II, grasping only, pile a: 12 items, 11 counted, 26 attempts (5 single, 5 lucky,
// 1 multiple, 15 empty multiple), no pushes, 1.4 min per counted item.
EpisodeGroundTruth graspOnlyA() {
  EpisodeGroundTruth t;
  t.actual_items = 12;
  t.counted = 11;
  append(&t.grasps, repeat(GraspOutcome::kSingle, 5));
  append(&t.grasps, repeat(GraspOutcome::kLucky, 5));
  append(&t.grasps, repeat(GraspOutcome::kMultiple, 1));
  append(&t.grasps, repeat(GraspOutcome::kEmptyMultiple, 15));
  t.robot_clock_s = 11 * 1.4 * 60 - 27 * 2.0;  // so that motion + perception = 1.4 min per item
  t.observations = 27;
  return t;
}

TEST(Table2, ReproducesThePaperGraspOnlyColumnA) {
  const Table2Row r = computeTable2Row(graspOnlyA(), 2.0);
  EXPECT_EQ(r.actual, 12);
  EXPECT_EQ(r.counted, 11);
  EXPECT_EQ(r.grasp_attempts, 26);
  EXPECT_EQ(r.pushes, 0);
  EXPECT_EQ(r.single, 5);
  EXPECT_EQ(r.lucky, 5);
  EXPECT_EQ(r.cluttered, 0);
  EXPECT_EQ(r.multiple, 1);
  EXPECT_EQ(r.empty_single, 0);
  EXPECT_EQ(r.empty_multiple, 15);
  EXPECT_EQ(r.lost, 0);
  // The paper prints two digits; 0.005 is half its last digit.
  EXPECT_NEAR(r.count_accuracy, 0.92, 0.005);
  EXPECT_NEAR(r.single_per_attempt, 0.19, 0.005);
  EXPECT_NEAR(r.single_plus_lucky_per_attempt, 0.38, 0.005);
  EXPECT_NEAR(r.grasps_per_counted, 2.4, 0.05);
  EXPECT_EQ(r.pushes_per_counted, 0.0);
  EXPECT_NEAR(r.minutes_per_counted, 1.4, 1e-9);
  EXPECT_NEAR(r.robot_time_s, 11 * 1.4 * 60, 1e-9);
}

TEST(Table2, ReproducesThePaperAdaptiveColumnD) {
  // Adaptive, pile d: 12 items, 11 counted, 11 single + 1 empty single, 67 pushes, 1 lost.
  EpisodeGroundTruth t;
  t.actual_items = 12;
  t.counted = 11;
  t.items_lost = 1;
  t.pushes = 67;
  append(&t.grasps, repeat(GraspOutcome::kSingle, 11));
  append(&t.grasps, repeat(GraspOutcome::kEmptySingle, 1));
  const Table2Row r = computeTable2Row(t, 2.0);
  EXPECT_EQ(r.grasp_attempts, 12);
  EXPECT_EQ(r.empty_single, 1);
  EXPECT_EQ(r.lost, 1);
  EXPECT_NEAR(r.single_per_attempt, 0.92, 0.005);
  EXPECT_NEAR(r.single_plus_lucky_per_attempt, 0.92, 0.005);
  EXPECT_NEAR(r.grasps_per_counted, 1.1, 0.05);
  EXPECT_NEAR(r.pushes_per_counted, 6.1, 0.05);
}

TEST(Table2, DivisionByZeroIsZero) {
  EpisodeGroundTruth t;  // nothing at all
  const Table2Row r = computeTable2Row(t, 2.0);
  EXPECT_EQ(r.count_accuracy, 0.0);
  EXPECT_EQ(r.single_per_attempt, 0.0);
  EXPECT_EQ(r.grasps_per_counted, 0.0);
  EXPECT_EQ(r.minutes_per_counted, 0.0);
  t.pushes = 5;
  t.observations = 6;
  t.robot_clock_s = 50;
  const Table2Row s = computeTable2Row(t, 2.0);
  EXPECT_EQ(s.pushes_per_counted, 0.0);
  EXPECT_EQ(s.robot_time_s, 62.0);
  EXPECT_EQ(safeRatio(3, 0), 0.0);
  EXPECT_EQ(safeRatio(3, 4), 0.75);
  EXPECT_FALSE(toJson(s).dump().find("null") != std::string::npos);
}

TEST(Table2, TimeIsClockPlusPerceptionPerObservation) {
  EpisodeGroundTruth t;
  t.counted = 2;
  t.robot_clock_s = 100.0;
  t.observations = 10;
  const Table2Row r = computeTable2Row(t, 2.0);
  EXPECT_DOUBLE_EQ(r.robot_time_s, 120.0);
  EXPECT_DOUBLE_EQ(r.minutes_per_counted, 1.0);
  EXPECT_DOUBLE_EQ(computeTable2Row(t, 0.0).minutes_per_counted, 100.0 / 120.0);
}

TEST(Table2, NegativeInputThrowsNamingEveryField) {
  EpisodeGroundTruth t;
  t.pushes = -1;
  t.robot_clock_s = std::nan("");
  try {
    computeTable2Row(t, -1.0);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 3u);
    EXPECT_EQ(e.problems()[0].field, "pushes");
    EXPECT_EQ(e.problems()[1].field, "robot_clock_s");
    EXPECT_EQ(e.problems()[2].field, "perception_time_per_observation_s");
  }
}

TEST(Table2, JsonKeysInThePapersOrder) {
  const nlohmann::ordered_json j = toJson(computeTable2Row(graspOnlyA(), 2.0));
  std::string keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys += it.key() + ",";
  EXPECT_EQ(keys.rfind(table2CsvHeader() + ",", 0), 0u) << keys;
  EXPECT_EQ(j["empty_multiple"], 15);
  EXPECT_EQ(toJson(computeTable2Row(graspOnlyA(), 2.0)).dump(), j.dump());  // stable
}

TEST(Table2, CsvMatchesThePaperColumns) {
  // The columns of assets/reference/paper_table2.csv after "strategy,pile" (copied here; keep
  // the two in step).
  EXPECT_EQ(
      table2CsvHeader(),
      "actual,counted,count_accuracy,grasp_attempts,pushes,single,lucky,cluttered,multiple,empty_single,"
      "empty_multiple,lost,single_per_attempt,single_plus_lucky_per_attempt,grasps_per_counted,pushes_per_counted,"
      "minutes_per_counted");
  EXPECT_EQ(toCsvLine(computeTable2Row(graspOnlyA(), 2.0)), "12,11,0.92,26,0,5,5,0,1,0,15,0,0.19,0.38,2.36,0.00,1.40");
}

}  // namespace
}  // namespace singulate::metrics
