// Grasps on single-item units per item type: sums over hand-written episode logs of
// a batch folder, logs without item types, missing logs, and malformed logs.
#include "metrics/grasps_by_type.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using testing::doneLine;
using testing::episodeLogLine;
using testing::episodeLogPath;
using testing::EpisodeCounts;

// Wilson 95 % bounds computed by hand (z = 1.959964) carry 6 decimals.
constexpr double kTol = 1e-6;

const EpisodeCounts kSome = {10, 8, 9, 20, 7, 1, 0, 0, 1, 0, 0, 600};

class GraspsByTypeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::freshDir(std::string("grasps_by_type_") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  // A batch folder of paper_b x {grasp-only, adaptive} x 2 episodes with the given results lines.
  MergedBatch batch(const std::string& lines) {
    testing::writeFile(root_ / "manifest.json",
                       testing::manifestText(2, 0, 1, {"paper_b"}, {"grasp-only", "adaptive"}));
    testing::writeFile(root_ / "results.jsonl", lines);
    return loadBatch({root_});
  }
  void log(const std::string& strategy, int episode, const std::string& text) {
    testing::writeFile(episodeLogPath(root_, "paper_b", strategy, episode), text);
  }
  // The message of the InputError that reading `text` as an episode log throws.
  std::string errorOf(const std::string& text) {
    const fs::path file = root_ / "episode.jsonl";
    testing::writeFile(file, text);
    try {
      readEpisodeGraspTypes(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  }
  fs::path root_;
};

const TypeGraspRow* findRow(const GraspsByType& r, const std::string& strategy, const std::string& type) {
  for (const TypeGraspRow& row : r.rows)
    if (row.strategy == strategy && row.type == type) return &row;
  return nullptr;
}

// grasp-only ep0: toy_t single, toy_t empty single, box_stripes single, a two-item
//                 unit (lucky, not a single-item grasp), a push, a failed grasp (no outcome)
// grasp-only ep1: toy_t empty single, toy_t cluttered, box_stripes single
// adaptive   ep0: toy_t single
// adaptive   ep1: failed episode; its log is not read
TEST_F(GraspsByTypeTest, SumsSingleItemGraspsPerTypeWithWilsonIntervals) {
  const MergedBatch b = batch(doneLine("paper_b", "grasp-only", 0, kSome) + doneLine("paper_b", "grasp-only", 1, kSome) +
                              doneLine("paper_b", "adaptive", 0, kSome) +
                              testing::failedLine("paper_b", "adaptive", 1, "exit signal 11"));
  log("grasp-only", 0,
      episodeLogLine(0, {3}, {"toy_t"}, "single") + episodeLogLine(1, {5}, {"toy_t"}, "empty_single") +
          episodeLogLine(2, {1}, {"box_stripes"}, "single") +
          episodeLogLine(3, {2, 4}, {"toy_l", "can_bands"}, "lucky") + episodeLogLine(4, {6}, {"toy_t"}, "") +
          episodeLogLine(5, {6}, {"toy_t"}, ""));
  log("grasp-only", 1,
      episodeLogLine(0, {2}, {"toy_t"}, "empty_single") + episodeLogLine(1, {2}, {"toy_t"}, "cluttered") +
          episodeLogLine(2, {7}, {"box_stripes"}, "single"));
  log("adaptive", 0, episodeLogLine(0, {9, 3}, {"toy_t", "toy_l"}, "") + episodeLogLine(1, {9}, {"toy_t"}, "single"));
  log("adaptive", 1, episodeLogLine(0, {4}, {"toy_t"}, "empty_single"));

  const GraspsByType r = graspsByType(b);
  EXPECT_EQ(r.episodes_read, 3);
  EXPECT_EQ(r.episodes_without_log, 0);
  EXPECT_EQ(r.episodes_without_types, 0);
  EXPECT_TRUE(r.notes.empty());
  // The batch's strategy order, types alphabetical within.
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].type, "box_stripes");
  EXPECT_EQ(r.rows[1].type, "toy_t");
  EXPECT_EQ(r.rows[2].strategy, "adaptive");

  // box_stripes, grasp-only: 2 single of 2, empty 0/2 = 0 [0, 0.657620].
  const TypeGraspRow* box = findRow(r, "grasp-only", "box_stripes");
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->scenario, "paper_b");
  EXPECT_EQ(box->counts.grasps, 2);
  EXPECT_EQ(box->counts.single, 2);
  EXPECT_EQ(box->counts.empty_single, 0);
  EXPECT_NEAR(box->empty_single_rate.hi, 0.657620, kTol);
  // toy_t, grasp-only: single 1, cluttered 1, empty 2 of 4 = 0.5 [0.150039, 0.849961].
  const TypeGraspRow* toy = findRow(r, "grasp-only", "toy_t");
  ASSERT_NE(toy, nullptr);
  EXPECT_EQ(toy->counts.grasps, 4);
  EXPECT_EQ(toy->counts.single, 1);
  EXPECT_EQ(toy->counts.cluttered, 1);
  EXPECT_EQ(toy->counts.empty_single, 2);
  EXPECT_NEAR(toy->empty_single_rate.rate, 0.5, kTol);
  EXPECT_NEAR(toy->empty_single_rate.lo, 0.150039, kTol);
  EXPECT_NEAR(toy->empty_single_rate.hi, 0.849961, kTol);
  // toy_t, adaptive: episode 1 failed, so its empty grasp is not counted.
  const TypeGraspRow* adaptive = findRow(r, "adaptive", "toy_t");
  ASSERT_NE(adaptive, nullptr);
  EXPECT_EQ(adaptive->counts.grasps, 1);
  EXPECT_EQ(adaptive->counts.empty_single, 0);
  // The two-item unit's types do not appear.
  EXPECT_EQ(findRow(r, "grasp-only", "toy_l"), nullptr);
}

TEST_F(GraspsByTypeTest, LogsWithoutTypesLoadUnderTheUnknownTypeWithANote) {
  const MergedBatch b = batch(doneLine("paper_b", "grasp-only", 0, kSome) + doneLine("paper_b", "grasp-only", 1, kSome));
  // Episode 0 as an older build wrote it; episode 1 with types.
  log("grasp-only", 0, episodeLogLine(0, {3}, {}, "single") + episodeLogLine(1, {4}, {}, "empty_single"));
  log("grasp-only", 1, episodeLogLine(0, {3}, {"toy_t"}, "empty_single"));
  const GraspsByType r = graspsByType(b);
  EXPECT_EQ(r.episodes_read, 2);
  EXPECT_EQ(r.episodes_without_types, 1);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].type, "toy_t");
  EXPECT_EQ(r.rows[1].type, kUnknownItemType);  // last
  EXPECT_EQ(r.rows[1].counts.grasps, 2);
  EXPECT_EQ(r.rows[1].counts.empty_single, 1);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("1 of 2 episode log(s)"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("truth.target_item_types"), std::string::npos) << r.notes[0];
}

TEST_F(GraspsByTypeTest, MissingLogsAndUnitsOfNoItemAreNotesNotRows) {
  const MergedBatch b = batch(doneLine("paper_b", "grasp-only", 0, kSome) + doneLine("paper_b", "grasp-only", 1, kSome));
  log("grasp-only", 1, episodeLogLine(0, {}, {}, "empty_single") + "\n");  // a blank line is skipped
  const GraspsByType r = graspsByType(b);
  EXPECT_EQ(r.episodes_read, 1);
  EXPECT_EQ(r.episodes_without_log, 1);
  EXPECT_EQ(r.no_item_grasps, 1);
  EXPECT_TRUE(r.rows.empty());
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("1 done episode(s) have no episode.jsonl"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[1].find("1 grasp(s) aimed at units that held no item"), std::string::npos) << r.notes[1];
}

TEST_F(GraspsByTypeTest, MalformedLogsNameTheFileLineAndField) {
  const std::string file = (root_ / "episode.jsonl").string();
  const std::string good = episodeLogLine(0, {3}, {"toy_t"}, "single");
  struct Case {
    std::string text;
    std::string field;  ///< expected in the message, after the file
    std::string value;  ///< expected in the message
  };
  const std::vector<Case> cases = {
      {good + "{\"step\": 1, \"truth\": \n", "line 2", "not JSON"},
      {good + "{\"step\": 1}\n", "line 2: truth", "missing"},
      {R"({"truth": {"target_item_ids": [3], "target_item_types": ["toy_t"], "outcome": "sideways"}})" "\n",
       "line 1: truth.outcome", "\"sideways\""},
      {R"({"truth": {"target_item_ids": "3", "outcome": "single"}})" "\n", "line 1: truth.target_item_ids", "\"3\""},
      {R"({"truth": {"target_item_ids": [3], "target_item_types": ["toy_t", "toy_l"], "outcome": "single"}})" "\n",
       "line 1: truth.target_item_types", "[\"toy_t\",\"toy_l\"]"},
      {R"({"truth": {"target_item_ids": [3], "target_item_types": [7], "outcome": "single"}})" "\n",
       "line 1: truth.target_item_types", "[7]"},
      {R"({"truth": {"target_item_ids": [3], "target_item_types": ["toy_t"], "outcome": "lucky"}})" "\n",
       "line 1: truth.outcome", "\"lucky\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string message = errorOf(c.text);
    EXPECT_NE(message.find(file + ": " + c.field), std::string::npos) << message;
    EXPECT_NE(message.find(c.value), std::string::npos) << message;
  }
  // A log that cannot be read at all names itself.
  const fs::path missing = root_ / "missing.jsonl";
  EXPECT_THROW(readEpisodeGraspTypes(missing), InputError);
}

}  // namespace
}  // namespace singulate::metrics
