// Tests for metrics/batch_merge: merging the shard folders of one batch (and what the report
// and its CSV say of the episodes a merge finds missing).
#include "metrics/batch_merge.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "metrics/report.h"
#include "metrics/report_output.h"
#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using testing::EpisodeCounts;

class ReportMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::freshDir(std::string("report_merge_") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  // A shard folder of a 4-episode batch (paper_b; grasp-only, adaptive) with the given lines.
  fs::path shard(const std::string& name, int index, int count, const std::string& lines, int episodes = 4) {
    const fs::path d = root_ / name;
    testing::writeFile(d / "manifest.json",
                       testing::manifestText(episodes, index, count, {"paper_b"}, {"grasp-only", "adaptive"}));
    testing::writeFile(d / "results.jsonl", lines);
    return d;
  }
  fs::path root_;
};

const EpisodeCounts kSome = {10, 8, 9, 20, 7, 1, 0, 0, 1, 0, 0, 600};

TEST_F(ReportMerge, TwoShardsMergeIntoOneSortedSet) {
  using testing::doneLine;
  const fs::path a = shard("s0", 0, 2,
                           doneLine("paper_b", "adaptive", 2, kSome) + doneLine("paper_b", "adaptive", 0, kSome) +
                               doneLine("paper_b", "grasp-only", 0, kSome));
  const fs::path b = shard(
      "s1", 1, 2,
      doneLine("paper_b", "adaptive", 1, kSome) + testing::failedLine("paper_b", "grasp-only", 1, "exit signal 11"));
  const MergedBatch m = loadBatch({a, b});
  ASSERT_EQ(m.lines.size(), 5u);
  EXPECT_EQ(m.lines[0].key, (EpisodeKey{"paper_b", "adaptive", 0}));
  EXPECT_EQ(m.lines[1].key, (EpisodeKey{"paper_b", "adaptive", 1}));
  EXPECT_EQ(m.line_dirs[1], b);
  EXPECT_TRUE(m.lines[4].failed);
  EXPECT_EQ(m.scenarios, std::vector<std::string>{"paper_b"});
  EXPECT_EQ(m.strategies, (std::vector<std::string>{"grasp-only", "adaptive"}));
  EXPECT_EQ(m.episodes, 4);
  // 2 strategies x 4 episodes = 8 expected, 5 present; the 3 missing named by shard.
  ASSERT_EQ(m.warnings.size(), 3u);
  EXPECT_NE(m.warnings[0].find("3 of 8 episodes"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[1].find("shard 0/2 (" + a.string() + "): no result for paper_b/grasp-only episode 2"),
            std::string::npos)
      << m.warnings[1];
  EXPECT_NE(m.warnings[2].find("shard 1/2 (" + b.string() +
                               "): no result for paper_b/adaptive episode 3; paper_b/grasp-only episode 3"),
            std::string::npos)
      << m.warnings[2];
  ASSERT_EQ(m.missing.size(), 3u);
  EXPECT_EQ(m.missing[0].key, (EpisodeKey{"paper_b", "adaptive", 3}));
  EXPECT_EQ(m.missing[0].shard, 1);
  EXPECT_EQ(m.missing[0].dir, b);
}

TEST_F(ReportMerge, AShardWhoseFolderIsMissingIsNamedWithItsEpisodes) {
  // A 10-episode batch in 2 shards, only shard 0 given and complete.
  std::string lines;
  for (int e = 0; e < 10; e += 2)
    for (const char* strategy : {"grasp-only", "adaptive"}) lines += testing::doneLine("paper_b", strategy, e, kSome);
  const MergedBatch m = loadBatch({shard("s0", 0, 2, lines, /*episodes=*/10)});
  ASSERT_EQ(m.missing.size(), 10u);
  for (const auto& e : m.missing) {
    EXPECT_EQ(e.shard, 1);
    EXPECT_TRUE(e.dir.empty());
  }
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("10 of 20 episodes"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[1].find("shard 1/2: its folder was not given; no result for paper_b/adaptive episodes 1, 3, "
                               "5, 7, 9; paper_b/grasp-only episodes 1, 3, 5, 7, 9"),
            std::string::npos)
      << m.warnings[1];
  const std::string csv = missingEpisodesCsv(m);
  EXPECT_EQ(csv.substr(0, csv.find('\n', csv.find('\n') + 1) + 1),
            "scenario,strategy,episode,shard,folder\npaper_b,adaptive,1,1,\n");
}

TEST_F(ReportMerge, LongListsOfMissingEpisodesEndInHowManyMore) {
  const MergedBatch m = loadBatch({shard("s0", 0, 1, "", /*episodes=*/25)});
  ASSERT_EQ(m.missing.size(), 50u);
  ASSERT_EQ(m.warnings.size(), 2u) << "the count, then shard 0";
  EXPECT_NE(m.warnings[1].find("paper_b/adaptive episodes 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 and 15 more"), std::string::npos)
      << m.warnings[1];
}

TEST_F(ReportMerge, AnEmptyBatchOfManyEpisodesCountsEveryMissingOneAndListsTheFirst) {
  const MergedBatch m = loadBatch({shard("s0", 0, 1, testing::doneLine("paper_b", "adaptive", 7, kSome),
                                         /*episodes=*/kMaxBatchEpisodes)});
  EXPECT_EQ(m.missing_count, 2u * kMaxBatchEpisodes - 1);
  ASSERT_EQ(m.missing.size(), kMaxListedMissing);
  // The first in the manifest's order: all of grasp-only's, then none of adaptive's.
  EXPECT_EQ(m.missing.front().key, (EpisodeKey{"paper_b", "grasp-only", 0}));
  EXPECT_EQ(m.missing.back().key, (EpisodeKey{"paper_b", "grasp-only", kMaxBatchEpisodes - 1}));
  EXPECT_NE(m.warnings[0].find("missing_episodes.csv lists the first 100000"), std::string::npos) << m.warnings[0];
}

TEST_F(ReportMerge, RefusesABatchSizeOutsideItsRange) {
  for (const int episodes : {0, kMaxBatchEpisodes + 1}) {
    try {
      loadBatch({shard("s" + std::to_string(episodes), 0, 1, "", episodes)});
      FAIL() << "no error for " << episodes << " episodes";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("batch.episodes: must be in [1, 100000]"), std::string::npos) << e.what();
    }
  }
}

TEST_F(ReportMerge, RefusesAManifestThatNamesAStrategyTwice) {
  const fs::path d = root_ / "twice";
  testing::writeFile(d / "manifest.json", testing::manifestText(2, 0, 1, {"paper_b"}, {"adaptive", "adaptive"}));
  testing::writeFile(d / "results.jsonl", "");
  try {
    loadBatch({d});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("batch.strategies: 'adaptive' appears twice"), std::string::npos) << e.what();
  }
}

TEST_F(ReportMerge, RefusesManifestsThatDifferOutsideTheShard) {
  const fs::path a = shard("s0", 0, 2, "");
  const fs::path b = shard("s1", 1, 2, "", /*episodes=*/5);
  try {
    loadBatch({a, b});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("batch.episodes"), std::string::npos) << what;
    EXPECT_NE(what.find((b / "manifest.json").string()), std::string::npos) << what;
  }
}

TEST_F(ReportMerge, RefusesAnotherShardCountAndARepeatedShard) {
  const fs::path a = shard("s0", 0, 2, "");
  const fs::path b = shard("s1", 1, 3, "");
  try {
    loadBatch({a, b});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard.count"), std::string::npos) << e.what();
  }
  const fs::path c = shard("s2", 0, 2, "");
  try {
    loadBatch({a, c});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard.index"), std::string::npos) << e.what();
  }
}

TEST_F(ReportMerge, RefusesADuplicateKey) {
  const std::string line = testing::doneLine("paper_b", "adaptive", 1, kSome);
  // Within one folder: the second copy is named by its line.
  const fs::path a = shard("s0", 0, 1, line + line);
  try {
    loadBatch({a});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("already in"), std::string::npos) << e.what();
  }
  // Across shards: episode 1 of shard 1/2 copied into shard 0/2 names the folder it is already in.
  const fs::path s1 = shard("s1", 1, 2, line);
  const fs::path s0 = shard("s0b", 0, 2, line);
  try {
    loadBatch({s1, s0});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((s0 / "results.jsonl").string()), std::string::npos) << what;
    EXPECT_NE(what.find("already in " + (s1 / "results.jsonl").string()), std::string::npos) << what;
  }
}

TEST_F(ReportMerge, RefusesALineOutsideItsShard) {
  // Episode 1 in shard 0/2 (where only even episodes belong).
  const fs::path a = shard("s0", 0, 2, testing::doneLine("paper_b", "adaptive", 1, kSome));
  try {
    loadBatch({a});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shard 0/2"), std::string::npos) << e.what();
  }
}

TEST_F(ReportMerge, RefusesUnknownScenarioStrategyOrEpisode) {
  EXPECT_THROW(loadBatch({shard("a", 0, 1, testing::doneLine("paper_c", "adaptive", 0, kSome))}), InputError);
  EXPECT_THROW(loadBatch({shard("b", 0, 1, testing::doneLine("paper_b", "fixed", 0, kSome))}), InputError);
  EXPECT_THROW(loadBatch({shard("c", 0, 1, testing::doneLine("paper_b", "adaptive", 4, kSome))}), InputError);
}

TEST_F(ReportMerge, TruncatedLastLineIsReportedNotCounted) {
  const std::string full = testing::doneLine("paper_b", "adaptive", 0, kSome);
  const std::string partial = testing::doneLine("paper_b", "adaptive", 1, kSome);
  const fs::path a = shard("s0", 0, 1, full + partial.substr(0, partial.size() / 2));
  const MergedBatch m = loadBatch({a});
  ASSERT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.lines[0].key.episode, 0);
  bool reported = false;
  for (const std::string& w : m.warnings)
    reported = reported || (w.find("results.jsonl") != std::string::npos && w.find("incomplete") != std::string::npos);
  EXPECT_TRUE(reported);
  const BatchReport r = aggregate(m.lines, m.scenarios, m.strategies);
  EXPECT_EQ(r.rows[1].episodes_done, 1);
}

TEST_F(ReportMerge, MalformedMiddleLineAndMissingManifestNameTheFile) {
  const fs::path a = shard("s0", 0, 1, "{not json\n" + testing::doneLine("paper_b", "adaptive", 0, kSome));
  try {
    loadBatch({a});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((a / "results.jsonl").string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos) << e.what();
  }
  const fs::path empty = root_ / "empty";
  fs::create_directories(empty);
  try {
    loadBatch({empty});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace singulate::metrics
