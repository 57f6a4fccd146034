// Runs `singulate train-sequences`, `fit-likelihood` and `roc` end to end: determinism,
// ground-truth labels, hand-computed counts and AUC, and exit code 2 for bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/batch_folder.h"
#include "support/run_singulate.h"

namespace {
namespace fs = std::filesystem;

using Result = singulate::testing::CommandResult;
Result run(const std::string& args) { return singulate::testing::runSingulate(args); }

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("singulate_training_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

// A hand-made training folder: sequence 0 a single item (2 evaluated pushes, 1 no motion),
// sequence 1 two items (2 evaluated pushes, then a topology change).
fs::path handMadeSet(const std::string& name, const std::string& extra_row = "") {
  const fs::path dir = tempDir(name);
  fs::create_directories(dir);
  std::ofstream(dir / "pushes.csv")
      << "sequence,segment,label,items,item_types,push,outcome,perceived,true_units,translation_m,rotation_deg,score,"
         "motion_class\n"
         "0,0,single,1,toy_t,1,evaluated,evaluated,1,0.030000,5.0000,0.950000,large\n"
         "0,0,single,1,toy_t,2,evaluated,evaluated,1,0.005000,2.0000,0.850000,small\n"
         "0,0,single,1,toy_t,3,no_motion,no_motion,1,0.000000,0.0000,0.000000,small\n"
         "1,0,multiple,2,toy_t+box_flat,1,evaluated,evaluated,1,0.010000,12.0000,0.350000,large\n"
         "1,0,multiple,2,toy_t+box_flat,2,evaluated,evaluated,1,0.025000,0.0000,0.310000,large\n"
         "1,0,multiple,2,toy_t+box_flat,3,topology_change,evaluated,2,0.040000,3.0000,0.900000,large\n"
      << extra_row;
  return dir;
}

TEST(CmdTraining, TrainSequencesIsDeterministicAndLabelsFromGroundTruth) {
  // Two short sequences: index 0 a single item, index 1 a pile of exactly 3 items.
  const std::string args = "train-sequences --sequences 2 --seed 5 --min-items 3 --max-items 3 --min-pushes 2 "
                           "--max-pushes 2 --out ";
  const fs::path a = tempDir("gen_a"), b = tempDir("gen_b");
  const Result ra = run(args + a.string());
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  const Result rb = run(args + b.string());
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  EXPECT_NE(ra.output.find("[2/2]"), std::string::npos) << ra.output;  // progress lines
  for (const char* f : {"pushes.csv", "sequences.csv", "manifest.json"}) {
    EXPECT_EQ(readFile(a / f), readFile(b / f)) << f << " differs between two runs";
  }

  // sequences.csv: sequence,label,items,... ; the piles were one unit and were pushed.
  const auto sequences = csvRows(readFile(a / "sequences.csv"));
  ASSERT_EQ(sequences.size(), 2u);
  EXPECT_EQ(sequences[0][1], "single");
  EXPECT_EQ(sequences[0][2], "1");
  EXPECT_EQ(sequences[1][1], "multiple");
  EXPECT_EQ(sequences[1][2], "3");
  // pushes.csv: the first push of each sequence is on the whole pile (segment 0).
  const auto pushes = csvRows(readFile(a / "pushes.csv"));
  ASSERT_GE(pushes.size(), 2u);
  bool seen[2] = {false, false};
  for (const auto& row : pushes) {
    ASSERT_EQ(row.size(), 16u);
    if (row[1] != "0" || row[5] != "1") continue;  // segment 0, push 1
    if (row[0] == "0") {
      seen[0] = true;
      EXPECT_EQ(row[2], "single");
      EXPECT_EQ(row[3], "1");
    } else if (row[0] == "1") {
      seen[1] = true;
      EXPECT_EQ(row[2], "multiple");
      EXPECT_EQ(row[3], "3");
    }
  }
  EXPECT_TRUE(seen[0] && seen[1]) << readFile(a / "pushes.csv");
  const std::string manifest = readFile(a / "manifest.json");
  EXPECT_NE(manifest.find("\"command\": \"singulate train-sequences --sequences 2 --seed 5"), std::string::npos)
      << manifest;
  EXPECT_NE(manifest.find("scenarios/paper_a.yaml"), std::string::npos) << manifest;
  // Sequence i depends on (seed, i) only: --start-index 1 reproduces sequence 1's rows.
  const fs::path c = tempDir("gen_c");
  const Result rc = run("train-sequences --sequences 1 --start-index 1 --seed 5 --min-items 3 --max-items 3 "
                        "--min-pushes 2 --max-pushes 2 --out " + c.string());
  ASSERT_EQ(rc.exit_code, 0) << rc.output;
  std::string tail_a;
  for (const auto& row : pushes) {
    if (row[0] != "1") continue;
    std::string line;
    for (const auto& f : row) line += (line.empty() ? "" : ",") + f;
    tail_a += line + "\n";
  }
  const std::string pushes_c = readFile(c / "pushes.csv");
  EXPECT_EQ(pushes_c.substr(pushes_c.find('\n') + 1), tail_a);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove_all(c);
}

TEST(CmdTraining, FitLikelihoodCountsHandMadePushes) {
  const fs::path dir = handMadeSet("fit");
  const fs::path model = dir / "model.yaml";
  const Result r = run("fit-likelihood " + dir.string() + " --out " + model.string() + " --feature dense_score");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = readFile(model);
  // By hand: large single one score in bin 9, small single one in bin 8, large multiple two in bin 3.
  EXPECT_NE(text.find("large_motion:\n  single: [0, 0, 0, 0, 0, 0, 0, 0, 0, 1]\n  multiple: [0, 0, 0, 2, 0, 0, 0, 0, 0, 0]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("small_motion:\n  single: [0, 0, 0, 0, 0, 0, 0, 0, 1, 0]\n  multiple: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("# Made by: singulate fit-likelihood"), std::string::npos) << text;
  EXPECT_NE(text.find("Kept out: topology change 1, no motion 1, no transform 0"), std::string::npos) << text;
  // An existing model is not overwritten without --force.
  EXPECT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string()).exit_code, 2);
  EXPECT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string() + " --force").exit_code, 0);
  // --bins sets the histograms' resolution.
  EXPECT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string() + " --bins 24 --force").exit_code, 0);
  const std::string fine = readFile(model);
  EXPECT_NE(fine.find("score_bins: 24\n"), std::string::npos) << fine;
  EXPECT_NE(fine.find("--bins 24"), std::string::npos) << fine;
  // The other feature, the single-motion score 1 - min((1 - score + split gain) / 0.1, 1):
  // 0.95 -> 0.4999... (bin 4: in doubles 1 - 0.95 is a hair over 0.05), 0.85 -> 0 (bin 0),
  // the pair's 0.35 and 0.31 -> 0 (bin 0).
  ASSERT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string() + " --force --feature single_motion")
                .exit_code,
            0);
  const std::string single_motion = readFile(model);
  EXPECT_NE(single_motion.find("feature: single_motion\nunexplained_scale: 0.1\n"), std::string::npos) << single_motion;
  EXPECT_NE(single_motion.find(
                "large_motion:\n  single: [0, 0, 0, 0, 1, 0, 0, 0, 0, 0]\n  multiple: [2, 0, 0, 0, 0, 0, 0, 0, 0, 0]"),
            std::string::npos)
      << single_motion;
  EXPECT_NE(single_motion.find("small_motion:\n  single: [1, 0, 0, 0, 0, 0, 0, 0, 0, 0]"), std::string::npos)
      << single_motion;
  EXPECT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string() + " --force --feature magic").exit_code,
            2);
  // Split-gain histograms only when asked for; the hand-made rows have no split column (0).
  EXPECT_EQ(fine.find("split_gain:"), std::string::npos) << fine;
  ASSERT_EQ(
      run("fit-likelihood " + dir.string() + " --out " + model.string() + " --force --split-gain-edges 0.001,0.01")
          .exit_code,
      0);
  const std::string split = readFile(model);
  EXPECT_NE(split.find("split_gain:\n  edges: [0.001, 0.01]\n  single: [2, 0, 0]\n  multiple: [2, 0, 0]\n"),
            std::string::npos)
      << split;
  EXPECT_NE(split.find("--split-gain-edges 0.001,0.01   (singulate"), std::string::npos) << split;
  const Result descending =
      run("fit-likelihood " + dir.string() + " --out " + model.string() + " --force --split-gain-edges 0.01,0.001");
  EXPECT_EQ(descending.exit_code, 2) << descending.output;
  EXPECT_NE(descending.output.find("--split-gain-edges"), std::string::npos) << descending.output;
  fs::remove_all(dir);
}

TEST(CmdTraining, RocOfHandMadeSetMatchesHandComputedAuc) {
  const fs::path dir = handMadeSet("roc");
  const fs::path model = dir / "model.yaml";
  ASSERT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string() + " --feature dense_score").exit_code, 0);
  const fs::path out = dir / "roc";
  const Result r = run("roc " + dir.string() + " --model " + model.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Under the fitted model the single sequence accumulates 24/11 then 24/11 * 20/11, the
  // multiple one 4/11 then 16/121: perfectly separated (AUC 1) after 1 and 2 pushes, and
  // neither reaches r = 6 (TPR = FPR = 0 there). Nothing has 3 evaluated pushes.
  const auto auc = csvRows(readFile(out / "auc.csv"));
  ASSERT_EQ(auc.size(), 2u) << readFile(out / "auc.csv");
  EXPECT_EQ(auc[0], (std::vector<std::string>{"1", "1", "1", "1.0000", "12", "0.0000", "0.0000"}));
  EXPECT_EQ(auc[1], (std::vector<std::string>{"2", "1", "1", "1.0000", "12", "0.0000", "0.0000"}));
  const auto roc = csvRows(readFile(out / "roc.csv"));
  ASSERT_EQ(roc.size(), 6u);  // per push count: +inf, the single score, the multiple score
  EXPECT_EQ(roc[0], (std::vector<std::string>{"1", "inf", "0.000000", "0.000000"}));
  EXPECT_EQ(roc[1], (std::vector<std::string>{"1", "2.18182", "1.000000", "0.000000"}));  // 24/11
  EXPECT_EQ(roc[2], (std::vector<std::string>{"1", "0.363636", "1.000000", "1.000000"}));  // 4/11
  // Densities of the four evaluated pushes: 20/11 twice (single), 5/2 twice (multiple).
  const auto fit = csvRows(readFile(out / "likelihood.csv"));
  ASSERT_EQ(fit.size(), 1u);
  EXPECT_EQ(fit[0], (std::vector<std::string>{"4", "10", "0.757064"}));
  // Per push: the single item's two ratios (24/11, 20/11) are above 1, the pair's two below.
  const auto evidence = csvRows(readFile(out / "evidence.csv"));
  ASSERT_EQ(evidence.size(), 2u);
  EXPECT_EQ(evidence[0], (std::vector<std::string>{"single", "2", "2", "1.0000"}));
  EXPECT_EQ(evidence[1], (std::vector<std::string>{"multiple", "2", "0", "0.0000"}));
  fs::remove_all(dir);
}

// `roc` finds matplotlib as `report` does: where the PATH's python3 lacks it (a
// virtualenv's), Debian's /usr/bin/python3 draws the figure.
TEST(CmdTraining, RocDrawsItsFigureWithDebiansPythonWhenThePathsPythonLacksMatplotlib) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (Debian: python3-matplotlib)";
  }
  const fs::path dir = handMadeSet("roc_python");
  const fs::path model = dir / "model.yaml";
  ASSERT_EQ(run("fit-likelihood " + dir.string() + " --out " + model.string()).exit_code, 0);
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "python3") << "#!/bin/sh\nexit 1\n";
  fs::permissions(bin / "python3", fs::perms::owner_all);
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (bin.string() + ":" + saved_path).c_str(), 1);
  const Result r = run("roc " + dir.string() + " --model " + model.string() + " --out " + (dir / "roc").string());
  setenv("PATH", saved_path.c_str(), 1);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "roc" / "roc.png")) << r.output;
  // An interpreter named with --python is the only one tried.
  const Result named = run("roc " + dir.string() + " --model " + model.string() + " --out " +
                           (dir / "roc_named").string() + " --python " + (bin / "python3").string());
  ASSERT_EQ(named.exit_code, 0) << named.output;
  EXPECT_FALSE(fs::exists(dir / "roc_named" / "roc.png"));
  EXPECT_NE(named.output.find("roc.png not drawn"), std::string::npos) << named.output;
  fs::remove_all(dir);
}

// A batch folder of two episodes: a single item pushed twice (tight scores 0.82, 0.88), then
// two items pushed once (0.41) and split by the next push.
fs::path handMadeBatch(const std::string& name) {
  namespace t = singulate::testing;
  const fs::path dir = tempDir(name);
  fs::create_directories(dir);
  t::writeFile(dir / "manifest.json", t::manifestText(2, 0, 1, {"paper_b"}, {"adaptive"}));
  const t::EpisodeCounts some = {10, 8, 9, 20, 7, 1, 0, 0, 1, 0, 0, 600};
  t::writeFile(dir / "results.jsonl", t::doneLine("paper_b", "adaptive", 0, some) + t::doneLine("paper_b", "adaptive", 1, some));
  auto push = [](int items, const std::string& outcome, double tight, int after_evaluated) {
    const std::string truth = items == 1 ? R"({"target_item_ids": [3], "target_item_types": ["toy_t"], "target_item_count": 1})"
                                         : R"({"target_item_ids": [1, 2], "target_item_types": ["toy_t", "box_flat"], "target_item_count": 2})";
    const std::string motion = outcome == "evaluated"
        ? fmt::format(R"("best_candidate": 0, "best_score": 0.95, "tight_score": {}, "split_gain": 0.0, "translation_m": 0.03, "rotation_deg": 2.0, "motion_class": "large")", tight)
        : std::string(R"("best_candidate": -1)");
    return fmt::format(R"({{"kind": "push", "push_evaluation": {{"outcome": "{}", {}}}, "target_after": {{"evaluated_pushes": {}}}, "truth": {}}})"
                       "\n", outcome, motion, after_evaluated, truth);
  };
  t::writeFile(t::episodeLogPath(dir, "paper_b", "adaptive", 0), push(1, "evaluated", 0.82, 1) + push(1, "evaluated", 0.88, 2));
  t::writeFile(t::episodeLogPath(dir, "paper_b", "adaptive", 1), push(2, "evaluated", 0.41, 1) + push(2, "topology_change", 0, 0));
  return dir;
}

TEST(CmdTraining, FitLikelihoodAndRocReadTheLabelledPushesOfABatchsEpisodeLogs) {
  const fs::path dir = handMadeBatch("batch");
  const fs::path model = dir / "model.yaml";
  const Result fit = run("fit-likelihood " + dir.string() + " --out " + model.string() + " --feature tight_score");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_NE(fit.output.find("large motion: single 2, multiple 1; kept out: topology change 1"), std::string::npos)
      << fit.output;
  const std::string text = readFile(model);
  EXPECT_NE(text.find("feature: tight_score\n"), std::string::npos) << text;
  EXPECT_NE(text.find("single: [0, 0, 0, 0, 0, 0, 0, 0, 2, 0]"), std::string::npos) << text;  // 0.82 and 0.88
  EXPECT_NE(text.find("multiple: [0, 0, 0, 0, 1, 0, 0, 0, 0, 0]"), std::string::npos) << text;  // 0.41
  EXPECT_NE(text.find("episode logs of 2 episodes of `singulate batch` " + dir.string() +
                      ": --scenarios scenarios/paper_b.yaml (seed 0) --strategies adaptive --episodes 2"),
            std::string::npos)
      << text;

  const Result roc = run("roc " + dir.string() + " --model " + model.string() + " --out " + (dir / "roc").string());
  ASSERT_EQ(roc.exit_code, 0) << roc.output;
  const auto auc = csvRows(readFile(dir / "roc" / "auc.csv"));
  ASSERT_GE(auc.size(), 1u);
  EXPECT_EQ(auc[0][0], "1");
  EXPECT_EQ(auc[0][1], "1");  // one single segment
  EXPECT_EQ(auc[0][2], "1");  // one multiple segment
  EXPECT_EQ(auc[0][3], "1.0000");

  // A batch folder and a training folder do not mix.
  const fs::path training = handMadeSet("batch_and_training");
  const Result mixed = run("fit-likelihood " + dir.string() + " " + training.string() + " --out " +
                           (dir / "m2.yaml").string());
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("not a batch folder"), std::string::npos) << mixed.output;
  fs::remove_all(training);
  fs::remove_all(dir);
}

TEST(CmdTraining, BadInputExitsWithCodeTwo) {
  const Result missing = run("fit-likelihood /nonexistent/training --out /tmp/never.yaml");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("no such training folder"), std::string::npos) << missing.output;

  const fs::path dir = handMadeSet("bad", "2,0,single,1,toy_t,1,evaluated,evaluated,1,0.01,2.0,high,small\n");
  const Result malformed = run("fit-likelihood " + dir.string() + " --out " + (dir / "m.yaml").string());
  EXPECT_EQ(malformed.exit_code, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("pushes.csv"), std::string::npos) << malformed.output;
  EXPECT_NE(malformed.output.find("line 8, column score"), std::string::npos) << malformed.output;
  const Result roc = run("roc " + dir.string() + " --model " SINGULATE_SOURCE_DATA_DIR
                         "/assets/models/likelihood_default.yaml --out " + (dir / "roc").string());
  EXPECT_EQ(roc.exit_code, 2) << roc.output;
  fs::remove_all(dir);

  const Result zero = run("train-sequences --sequences 0 --out " + tempDir("zero").string());
  EXPECT_EQ(zero.exit_code, 2) << zero.output;
  EXPECT_NE(zero.output.find("--sequences"), std::string::npos) << zero.output;
  EXPECT_FALSE(fs::exists(tempDir("zero")));
  const Result overlap = run("train-sequences --sequences 1 --item-types toy_t,box_checker --out " + tempDir("ov").string());
  EXPECT_EQ(overlap.exit_code, 2) << overlap.output;
  EXPECT_NE(overlap.output.find("box_checker"), std::string::npos) << overlap.output;
}

}  // namespace
