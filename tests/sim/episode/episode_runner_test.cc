// Episodes on seeded scenarios: golden Table II summaries, determinism, the ground
// truth of a trivially singulated pile, and the `singulate run` command line.
//
// Golden files (tests/golden/<scenario>_<strategy>.json) are summary.json of one
// episode. They are regenerated only on purpose, with tools/regenerate_goldens.sh
// (which sets SINGULATE_REGENERATE_GOLDENS=1 for this binary), and the reason goes
// into the commit message.
#include <gtest/gtest.h>

#include "support/run_singulate.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "decision/episode_config.h"
#include "sim/episode/episode_runner.h"
#include "sim/scenario/scenario.h"

namespace singulate::sim {
namespace {
namespace fs = std::filesystem;

// paper_a / paper_b episodes run to completion take minutes of wall time; the
// golden tests cap them at this many actions so the suite stays fast.
constexpr int kPaperPileActionCap = 30;

ScenarioSpec shipped(const std::string& name) {
  return loadScenario(fs::path(SINGULATE_SOURCE_DATA_DIR) / "scenarios" / (name + ".yaml"));
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("singulate_episode_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

EpisodeOptions quietOptions() {
  EpisodeOptions o;
  o.progress = false;
  o.arrangement_picture = false;
  return o;
}

TEST(EpisodeRunner, SingleItemIsGraspedOnceAsASingleGrasp) {
  const ScenarioSpec spec = shipped("single_item");
  for (const std::string& strategy : decision::strategyNames()) {
    const decision::InteractionConfig config = decision::loadInteractionConfig("", {"strategy=" + strategy});
    const EpisodeRun run = runEpisode(spec, spec.seed, config, quietOptions());
    SCOPED_TRACE(strategy);
    EXPECT_EQ(run.row.actual, 1);
    EXPECT_EQ(run.row.lost, 0);
    // Every grasp of a lone item is single or empty single, never lucky or multiple.
    EXPECT_EQ(run.row.lucky + run.row.multiple + run.row.empty_multiple + run.row.cluttered, 0);
    EXPECT_EQ(run.row.grasp_attempts, static_cast<int>(run.truth.grasps.size()));
    EXPECT_EQ(run.jsonl.size(), run.result.actions.size());
    // The loop's own count and the ground truth agree on a counted single item.
    EXPECT_EQ(run.row.counted, run.row.single);
    // Every action's truth names the type of the item it aimed at.
    int on_the_item = 0;
    for (const std::string& text : run.jsonl) {
      const nlohmann::json truth = nlohmann::json::parse(text).at("truth");
      if (truth.at("target_item_ids").size() != 1) continue;
      ++on_the_item;
      EXPECT_EQ(truth.at("target_item_types"), nlohmann::json::array({"box_checker"}));
    }
    EXPECT_GT(on_the_item, 0);
  }
}

// With units that need more points than any item gives, the camera sees an empty table: the
// loop reports the task complete at once, and the ground truth says where the item still is.
TEST(EpisodeRunner, AnItemTheCameraDoesNotMakeOutIsReportedAsLeftOnTheTable) {
  const ScenarioSpec spec = shipped("single_item");
  const decision::InteractionConfig config =
      decision::loadInteractionConfig("", {"perception.segmentation.min_cluster_points=100000"});
  const EpisodeRun run = runEpisode(spec, spec.seed, config, quietOptions());
  EXPECT_EQ(run.result.status, decision::EpisodeStatus::kComplete);
  EXPECT_EQ(run.row.counted, 0);
  EXPECT_TRUE(run.lost_item_ids.empty());
  EXPECT_EQ(run.left_on_table_item_ids, std::vector<int>{1});
  EXPECT_EQ(run.summary["left_on_table_item_ids"], nlohmann::json::array({1}));
}

TEST(EpisodeRunner, SameInputsGiveByteIdenticalFiles) {
  const ScenarioSpec spec = shipped("single_item");
  const decision::InteractionConfig config = decision::loadInteractionConfig("", {"strategy=adaptive"});
  std::array<fs::path, 2> dirs = {tempDir("det_a"), tempDir("det_b")};
  for (const fs::path& dir : dirs) {
    EpisodeOptions o = quietOptions();
    o.out_dir = dir;
    runEpisode(spec, spec.seed, config, o);
  }
  for (const char* file : {"episode.jsonl", "summary.json"}) {
    const std::string a = readFile(dirs[0] / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, readFile(dirs[1] / file)) << file;
  }
  EXPECT_TRUE(fs::exists(dirs[0] / "timing.json"));
  for (const fs::path& dir : dirs) fs::remove_all(dir);
}

struct GoldenCase {
  std::string scenario;
  std::string strategy;
};
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.scenario << "/" << c.strategy; }

class EpisodeGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(EpisodeGolden, SummaryEqualsTheGoldenFile) {
  const GoldenCase& c = GetParam();
  const ScenarioSpec spec = shipped(c.scenario);
  std::vector<std::string> overrides = {"strategy=" + c.strategy};
  if (c.scenario != "single_item") overrides.push_back("max_actions=" + std::to_string(kPaperPileActionCap));
  const decision::InteractionConfig config = decision::loadInteractionConfig("", overrides);
  const EpisodeRun run = runEpisode(spec, spec.seed, config, quietOptions());
  const std::string actual = run.summary.dump(2) + "\n";
  const fs::path golden = fs::path(SINGULATE_GOLDEN_DIR) / (c.scenario + "_" + c.strategy + ".json");

  if (const char* regen = std::getenv("SINGULATE_REGENERATE_GOLDENS"); regen && std::string(regen) == "1") {
    std::ofstream(golden, std::ios::binary) << actual;
    GTEST_SKIP() << "regenerated " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run tools/regenerate_goldens.sh";
  const std::string expected = readFile(golden);
  if (actual != expected) {
    // Name the Table II entries that differ before the full text.
    const auto want = nlohmann::ordered_json::parse(expected);
    std::string diff;
    for (const auto& [key, value] : run.summary["table2"].items()) {
      if (!want["table2"].contains(key) || want["table2"][key] != value) {
        diff += "  table2." + key + ": golden " + want["table2"].value(key, nlohmann::ordered_json()).dump() +
                ", now " + value.dump() + "\n";
      }
    }
    ADD_FAILURE() << golden << " differs\n" << diff << "now:\n" << actual;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, EpisodeGolden,
                         ::testing::Values(GoldenCase{"single_item", "grasp-only"}, GoldenCase{"single_item", "fixed"},
                                           GoldenCase{"single_item", "adaptive"},
                                           GoldenCase{"paper_a", "grasp-only"}, GoldenCase{"paper_a", "fixed"},
                                           GoldenCase{"paper_a", "adaptive"}, GoldenCase{"paper_b", "grasp-only"},
                                           GoldenCase{"paper_b", "fixed"}, GoldenCase{"paper_b", "adaptive"}),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) {
                           std::string name = info.param.scenario + "_" + info.param.strategy;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

// The command line: runs the real binary.
using CliResult = singulate::testing::CommandResult;
CliResult runCli(const std::string& args) { return singulate::testing::runSingulate(args); }

TEST(CliRun, WritesTheOutputFolderAndPrintsTheTable2Row) {
  const fs::path out = tempDir("cli");
  const std::string args = "run --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml --strategy fixed "
                           "--save-frames --force --out " + out.string();
  const CliResult r = runCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("strategy,pile,actual,counted"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fixed,single_item,1,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[0] push unit"), std::string::npos) << r.output;  // progress line
  for (const char* file : {"episode.jsonl", "summary.json", "timing.json", "arrangement.png", "frames/0000/rgb.png"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  // A non-empty folder is refused without --force.
  const CliResult again = runCli("run --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml --out " +
                                 out.string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  fs::remove_all(out);
}

TEST(CliRun, UnknownStrategyIsAnInputError) {
  const CliResult r = runCli("run --strategy sideways");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("strategy"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace singulate::sim
