// Labelled pushes from episode logs: runs of evaluated pushes as segments, what is left
// out, the rows of a batch's episodes, and malformed logs.
#include "metrics/episode_pushes.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using perception::PileLabel;
using perception::TrainingPush;

struct PushLine {
  int items = 1;                      ///< target_item_count (ids 1..items)
  std::string outcome = "evaluated";  ///< push_evaluation.outcome
  double score = 0.97;
  double tight = 0.85;
  int after_evaluated = 1;  ///< target_after.evaluated_pushes: 0 when the loop reset the target
  bool inward = false;
};

std::string pushLine(const PushLine& p) {
  ordered_json truth;
  std::vector<int> ids;
  std::vector<std::string> types;
  for (int i = 1; i <= p.items; ++i) {
    ids.push_back(i);
    types.push_back(i == 1 ? "box_flat" : "toy_t");
  }
  truth["target_item_ids"] = ids;
  truth["target_item_types"] = types;
  truth["target_item_count"] = p.items;
  ordered_json pe;
  pe["outcome"] = p.outcome;
  const bool has_motion = p.outcome == "evaluated";
  pe["best_candidate"] = has_motion ? 0 : -1;
  if (has_motion) {
    pe["best_score"] = p.score;
    pe["tight_score"] = p.tight;
    pe["split_gain"] = 0.01;
    pe["translation_m"] = 0.03;
    pe["rotation_deg"] = 4.0;
    pe["motion_class"] = "large";
  }
  ordered_json line;
  line["kind"] = "push";
  line["inward_push"] = p.inward;
  line["push_evaluation"] = pe;
  line["target_after"] = {{"evaluated_pushes", p.after_evaluated}};
  line["truth"] = truth;
  return line.dump() + "\n";
}

std::string graspLine(int after_evaluated) {
  ordered_json line;
  line["kind"] = "grasp";
  line["target_after"] = {{"evaluated_pushes", after_evaluated}};
  line["truth"] = {{"target_item_ids", {1}}, {"target_item_count", 1}, {"outcome", "single"}};
  return line.dump() + "\n";
}

class EpisodePushesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::freshDir(std::string("episode_pushes_") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  std::vector<TrainingPush> read(const std::string& text, int sequence = 0) {
    const fs::path file = root_ / "episode.jsonl";
    testing::writeFile(file, text);
    return readEpisodePushes(file, sequence);
  }
  std::string errorOf(const std::string& text) {
    try {
      read(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  }
  fs::path root_;
};

TEST_F(EpisodePushesTest, ARunOfEvaluatedPushesIsOneSegmentUntilTheLoopResetsTheTarget) {
  const std::vector<TrainingPush> rows = read(
      pushLine({.items = 1, .score = 0.96, .tight = 0.81, .after_evaluated = 1}) +
      pushLine({.items = 1, .after_evaluated = 2}) +
      pushLine({.items = 1, .outcome = "no_motion", .after_evaluated = 2}) +  // kept: the run goes on
      pushLine({.items = 1, .after_evaluated = 3}) + graspLine(0) +           // the grasp resets it
      pushLine({.items = 2, .after_evaluated = 1}) +
      pushLine({.items = 2, .outcome = "topology_change", .after_evaluated = 0}) +
      pushLine({.items = 1, .after_evaluated = 1}));
  ASSERT_EQ(rows.size(), 7u);
  const std::vector<int> segments = {0, 0, 0, 0, 1, 1, 2};
  const std::vector<int> push_index = {1, 2, 3, 4, 5, 6, 7};  // the grasp line is not a push
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].segment, segments[i]) << i;
    EXPECT_EQ(rows[i].push, push_index[i]) << i;
    EXPECT_EQ(rows[i].sequence, 0);
  }
  EXPECT_EQ(rows[0].label, PileLabel::kSingle);
  EXPECT_EQ(rows[0].score, 0.96);
  EXPECT_EQ(rows[0].tight_score, 0.81);
  EXPECT_EQ(rows[0].split_gain, 0.01);
  EXPECT_EQ(rows[0].motion_class, "large");
  EXPECT_EQ(rows[0].item_types, "box_flat");
  EXPECT_EQ(rows[4].label, PileLabel::kMultiple);
  EXPECT_EQ(rows[4].items, 2);
  EXPECT_EQ(rows[4].item_types, "box_flat+toy_t");
  EXPECT_FALSE(rows[2].evaluated());
  EXPECT_EQ(rows[2].score, 0.0);  // no best motion: numbers stay 0
  EXPECT_EQ(rows[5].outcome, "topology_change");

  // The segments feed the ROC's accumulation: three of them, labels as above.
  const std::vector<perception::SequenceEvidence> evidence =
      perception::accumulateSequences(rows, perception::LikelihoodModel(10));
  ASSERT_EQ(evidence.size(), 3u);
  EXPECT_EQ(evidence[0].log_ratio_after.size(), 3u);  // the no-motion push adds nothing
  EXPECT_EQ(evidence[1].label, PileLabel::kMultiple);
}

TEST_F(EpisodePushesTest, ATargetWhoseTruthChangesStartsANewSegmentAndItemlessOrInwardPushesAreLeftOut) {
  const std::vector<TrainingPush> rows =
      read(pushLine({.items = 1, .after_evaluated = 1}) + pushLine({.items = 2, .after_evaluated = 2}) +
           pushLine({.items = 0, .after_evaluated = 3}) +
           pushLine({.items = 1, .outcome = "no_motion", .after_evaluated = 0, .inward = true}) +
           pushLine({.items = 2, .after_evaluated = 1}));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].segment, 0);
  EXPECT_EQ(rows[1].segment, 1);  // a neighbour joined the target: ground truth says multiple now
  EXPECT_EQ(rows[2].segment, 2);  // the itemless push closed the run
  EXPECT_EQ(rows[2].push, 5);     // the left-out pushes still count in the episode's push index
}

TEST_F(EpisodePushesTest, ABatchGivesEachDoneEpisodeItsOwnSequence) {
  testing::writeFile(root_ / "manifest.json", testing::manifestText(2, 0, 1, {"paper_b"}, {"adaptive"}));
  const testing::EpisodeCounts some = {10, 8, 9, 20, 7, 1, 0, 0, 1, 0, 0, 600};
  testing::writeFile(root_ / "results.jsonl",
                     testing::doneLine("paper_b", "adaptive", 0, some) + testing::doneLine("paper_b", "adaptive", 1, some));
  testing::writeFile(testing::episodeLogPath(root_, "paper_b", "adaptive", 0),
                     pushLine({.after_evaluated = 1}) + pushLine({.after_evaluated = 2}));
  testing::writeFile(testing::episodeLogPath(root_, "paper_b", "adaptive", 1), pushLine({.items = 3}));
  BatchPushes b = batchPushes(loadBatch({root_}));
  EXPECT_EQ(b.episodes_read, 2);
  EXPECT_EQ(b.episodes_without_log, 0);
  ASSERT_EQ(b.pushes.size(), 3u);
  EXPECT_EQ(b.pushes[0].sequence, 0);
  EXPECT_EQ(b.pushes[1].sequence, 0);
  EXPECT_EQ(b.pushes[2].sequence, 1);
  EXPECT_EQ(b.pushes[2].label, PileLabel::kMultiple);

  fs::remove(testing::episodeLogPath(root_, "paper_b", "adaptive", 1));
  b = batchPushes(loadBatch({root_}));
  EXPECT_EQ(b.episodes_read, 1);
  EXPECT_EQ(b.episodes_without_log, 1);
}

TEST_F(EpisodePushesTest, AMalformedLogNamesTheLineAndTheField) {
  std::string bad_score = pushLine({});
  bad_score.replace(bad_score.find("0.97"), 4, "\"high\"");
  EXPECT_NE(errorOf(pushLine({}) + bad_score).find("line 2: push_evaluation.best_score"), std::string::npos)
      << errorOf(pushLine({}) + bad_score);
  EXPECT_NE(errorOf("{\"kind\": \"push\", \"push_evaluation\": {\"outcome\": \"evaluated\"}}\n").find("line 1: truth"),
            std::string::npos);
  EXPECT_NE(errorOf("not json\n").find("line 1"), std::string::npos);
  EXPECT_NE(errorOf("{\"kind\": 5}\n").find("line 1: kind"), std::string::npos);
  std::string bad_inward = pushLine({});
  bad_inward.replace(bad_inward.find("\"inward_push\":false"), 19, "\"inward_push\":\"no\"");
  EXPECT_NE(errorOf(bad_inward).find("line 1: inward_push"), std::string::npos) << errorOf(bad_inward);
  EXPECT_NE(errorOf("[1, 2]\n").find("not a JSON object"), std::string::npos);
  EXPECT_THROW(readEpisodePushes(root_ / "missing.jsonl", 0), InputError);
}

}  // namespace
}  // namespace singulate::metrics
