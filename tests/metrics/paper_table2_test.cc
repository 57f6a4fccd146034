// The paper's Table II shipped as data, and the mapping of scenario/strategy names to its columns.
#include "metrics/paper_table2.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

TEST(PaperTable2, ShippedTableHasThePapersFigures) {
  const PaperTable2 t = PaperTable2::loadShipped();
  // 4 grasp-only + 4 fixed2 + 1 fixed5 + 4 adaptive columns of the paper.
  EXPECT_EQ(t.cells().size(), 13u);
  ASSERT_EQ(t.columns().front(), "actual");
  ASSERT_EQ(t.columns().back(), "minutes_per_counted");
  const PaperCell* adaptive_b = t.find("adaptive", "b");
  ASSERT_NE(adaptive_b, nullptr);
  EXPECT_DOUBLE_EQ(*adaptive_b->get("pushes"), 57);
  EXPECT_DOUBLE_EQ(*adaptive_b->get("pushes_per_counted"), 4.8);
  EXPECT_DOUBLE_EQ(*adaptive_b->get("minutes_per_counted"), 2.3);
  const PaperCell* fixed5_b = t.find("fixed5", "b");
  ASSERT_NE(fixed5_b, nullptr);
  EXPECT_DOUBLE_EQ(*fixed5_b->get("pushes"), 60);
  EXPECT_DOUBLE_EQ(*fixed5_b->get("pushes_per_counted"), 6.6);
  const PaperCell* grasp_c = t.find("grasp_only", "c");
  ASSERT_NE(grasp_c, nullptr);
  EXPECT_DOUBLE_EQ(*grasp_c->get("actual"), 10);
  EXPECT_DOUBLE_EQ(*grasp_c->get("count_accuracy"), 0.70);
  // "-" in the paper for pushes per counted item without pushes: an empty cell.
  EXPECT_FALSE(grasp_c->get("pushes_per_counted").has_value());
  EXPECT_EQ(t.find("fixed5", "a"), nullptr);
}

TEST(PaperTable2, ScenarioNamesMapToPiles) {
  EXPECT_EQ(paperPile("paper_a"), "a");
  EXPECT_EQ(paperPile("paper_d"), "d");
  EXPECT_FALSE(paperPile("paper_e").has_value());
  EXPECT_FALSE(paperPile("default").has_value());
  EXPECT_FALSE(paperPile("paper_bb").has_value());
}

TEST(PaperTable2, StrategyNamesMapToColumns) {
  EXPECT_EQ(paperStrategy("grasp-only", std::nullopt), "grasp_only");
  EXPECT_EQ(paperStrategy("adaptive", 2), "adaptive");
  EXPECT_EQ(paperStrategy("fixed", 2), "fixed2");
  EXPECT_EQ(paperStrategy("fixed", 5), "fixed5");
  EXPECT_FALSE(paperStrategy("fixed", 3).has_value());
  EXPECT_FALSE(paperStrategy("fixed", std::nullopt).has_value());
  EXPECT_FALSE(paperStrategy("random", 2).has_value());
}

TEST(PaperTable2, BadCsvNamesTheLine) {
  const auto dir = testing::freshDir("paper_table2_bad");
  testing::writeFile(dir / "t.csv", "# comment\nstrategy,pile,actual,counted\nadaptive,b,12\n");
  try {
    PaperTable2::load(dir / "t.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  testing::writeFile(dir / "t.csv", "strategy,pile,actual\nadaptive,b,twelve\n");
  EXPECT_THROW(PaperTable2::load(dir / "t.csv"), InputError);
  testing::writeFile(dir / "t.csv", "pile,strategy,actual\n");
  EXPECT_THROW(PaperTable2::load(dir / "t.csv"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace singulate::metrics
