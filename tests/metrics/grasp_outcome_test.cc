// Tests for metrics/grasp_outcome: every Table I category from constructed ground truth.
#include "metrics/grasp_outcome.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace singulate::metrics {
namespace {

TEST(GraspOutcome, EveryTableICategory) {
  // (items in the target, items grasped) -> label, one row of Table I each.
  EXPECT_EQ(labelGrasp(1, 1), GraspOutcome::kSingle);  // (i)
  EXPECT_EQ(labelGrasp(2, 1), GraspOutcome::kLucky);   // (ii)
  EXPECT_EQ(labelGrasp(5, 1), GraspOutcome::kLucky);
  EXPECT_EQ(labelGrasp(1, 2), GraspOutcome::kCluttered);  // (iii)
  EXPECT_EQ(labelGrasp(2, 2), GraspOutcome::kMultiple);   // (iv)
  EXPECT_EQ(labelGrasp(4, 3), GraspOutcome::kMultiple);
  EXPECT_EQ(labelGrasp(1, 0), GraspOutcome::kEmptySingle);    // (v)
  EXPECT_EQ(labelGrasp(3, 0), GraspOutcome::kEmptyMultiple);  // (vi)
}

TEST(GraspOutcome, TargetOfNoItemCountsAsTheSingleColumn) {
  EXPECT_EQ(labelGrasp(0, 0), GraspOutcome::kEmptySingle);
  EXPECT_EQ(labelGrasp(0, 1), GraspOutcome::kSingle);
}

TEST(GraspOutcome, NegativeCountsThrowNamingTheField) {
  try {
    labelGrasp(-1, 0);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].field, "items_in_target");
  }
  EXPECT_THROW(labelGrasp(1, -2), InputError);
}

TEST(GraspOutcome, NamesAndSuccess) {
  EXPECT_EQ(toString(GraspOutcome::kEmptyMultiple), "empty_multiple");
  EXPECT_EQ(paperLabel(GraspOutcome::kLucky), "(ii) Lucky grasp");
  EXPECT_EQ(paperLabel(GraspOutcome::kCluttered), "(iii) Cluttered grasp");
  EXPECT_TRUE(isSuccess(GraspOutcome::kSingle));
  EXPECT_TRUE(isSuccess(GraspOutcome::kLucky));
  EXPECT_FALSE(isSuccess(GraspOutcome::kMultiple));
  EXPECT_FALSE(isSuccess(GraspOutcome::kEmptySingle));
}

}  // namespace
}  // namespace singulate::metrics
