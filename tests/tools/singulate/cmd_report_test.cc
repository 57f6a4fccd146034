// `singulate report` end to end on hand-made batch folders: files, numbers, merging
// of shards, refusals with exit 2, and the figures (when matplotlib is there).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/batch_folder.h"
#include "support/python.h"
#include "support/run_singulate.h"

namespace {

namespace fs = std::filesystem;
using singulate::testing::doneLine;
using singulate::testing::EpisodeCounts;
using singulate::testing::runSingulate;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The line of `csv` whose first two cells are scenario,strategy.
std::string csvLine(const std::string& csv, const std::string& prefix) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) return line;
  return "";
}

// Cell `column` of the CSV row starting with `prefix`.
std::string csvCell(const std::string& csv, const std::string& prefix, const std::string& column) {
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string c;
    std::istringstream l(line);
    while (std::getline(l, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  const std::vector<std::string> names = split(header);
  const std::vector<std::string> cells = split(csvLine(csv, prefix));
  for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i)
    if (names[i] == column) return cells[i];
  return "<missing>";
}

// A batch of paper_b x {grasp-only, adaptive} x 2 episodes (actual, counted, attempts,
// pushes, single, lucky, cluttered, multiple, empty single, empty multiple, lost, time [s]):
//   adaptive   ep0: 10  9 10 40  8 1 0 0 1 0 0 1080    ep1: 10 10 10 50 10 0 0 0 0 0 0 1200
//   grasp-only ep0: 10  7 15  0  4 2 0 1 0 8 1  600    ep1: 10  8 12  0  6 1 0 1 0 4 0  720
const EpisodeCounts kA0 = {10, 9, 10, 40, 8, 1, 0, 0, 1, 0, 0, 1080};
const EpisodeCounts kA1 = {10, 10, 10, 50, 10, 0, 0, 0, 0, 0, 0, 1200};
const EpisodeCounts kG0 = {10, 7, 15, 0, 4, 2, 0, 1, 0, 8, 1, 600};
const EpisodeCounts kG1 = {10, 8, 12, 0, 6, 1, 0, 1, 0, 4, 0, 720};

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = singulate::testing::freshDir(std::string("report_cli_") +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path batch(const std::string& name, int index, int count, const std::string& lines, int episodes = 2) {
    const fs::path d = root_ / name;
    singulate::testing::writeFile(
        d / "manifest.json", singulate::testing::manifestText(episodes, index, count, {"paper_b"}, {"grasp-only", "adaptive"}));
    singulate::testing::writeFile(d / "results.jsonl", lines);
    return d;
  }
  std::string allLines() {
    return doneLine("paper_b", "adaptive", 0, kA0) + doneLine("paper_b", "adaptive", 1, kA1) +
           doneLine("paper_b", "grasp-only", 0, kG0) + doneLine("paper_b", "grasp-only", 1, kG1);
  }
  fs::path root_;
};

TEST_F(ReportCli, WritesTheReportFilesWithHandComputedNumbers) {
  const fs::path dir = batch("b", 0, 1, allLines());
  const auto r = runSingulate("report " + dir.string() + " --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("## paper_b (paper pile b)"), std::string::npos) << r.output;
  const fs::path out = dir / "report";
  for (const char* f : {"report.md", "table2.csv", "paired_differences.csv", "grasps_by_type.csv", "arrangements.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string table2 = readAll(out / "table2.csv");
  // Adaptive: counted 19 of 20 (Wilson [0.763869, 0.991119], see report_output_test.cc);
  // pushes 90 / 19 counted = 4.736842; paper adaptive b: 4.8 pushes per counted item.
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "count_accuracy_pooled"), "0.950000");
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "count_accuracy_pooled_lo"), "0.763869");
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "pushes_per_counted_pooled"), "4.736842");
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "paper_pushes_per_counted"), "4.800000");
  // Grasp-only: errors (1+0+8) + (1+0+4) = 14 of 27 attempts = 0.518519.
  EXPECT_EQ(csvCell(table2, "paper_b,grasp-only,", "grasp_errors_per_attempt_pooled"), "0.518519");
  EXPECT_EQ(csvCell(table2, "paper_b,grasp-only,", "episodes_done"), "2");
  // Paired adaptive - grasp-only counted/actual: {0.9 - 0.7, 1.0 - 0.8} = {0.2, 0.2}: mean 0.2, sd 0.
  const std::string paired = readAll(out / "paired_differences.csv");
  EXPECT_NE(paired.find("paper_b,adaptive,grasp-only,count_accuracy,2,0.200000,0.200000,0.200000,0.000000"),
            std::string::npos)
      << paired;
  // stdout carries report.md as it is.
  EXPECT_NE(r.output.find(readAll(out / "report.md")), std::string::npos) << r.output;
}

TEST_F(ReportCli, WritesGraspsByTypeFromTheEpisodeLogs) {
  using singulate::testing::episodeLogLine;
  using singulate::testing::episodeLogPath;
  const fs::path dir = batch("b", 0, 1, allLines());
  singulate::testing::writeFile(episodeLogPath(dir, "paper_b", "grasp-only", 0),
                                episodeLogLine(0, {3}, {"toy_t"}, "empty_single") +
                                    episodeLogLine(1, {3}, {"toy_t"}, "single") +
                                    episodeLogLine(2, {1, 2}, {"toy_t", "box_flat"}, "multiple"));
  singulate::testing::writeFile(episodeLogPath(dir, "paper_b", "grasp-only", 1),
                                episodeLogLine(0, {5}, {"box_flat"}, "single"));
  singulate::testing::writeFile(episodeLogPath(dir, "paper_b", "adaptive", 0), episodeLogLine(0, {5}, {}, "single"));
  const auto r = runSingulate("report " + dir.string() + " --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = readAll(dir / "report" / "grasps_by_type.csv");
  EXPECT_EQ(csvLine(csv, "scenario,"),
            "scenario,strategy,item_type,single_item_grasps,single,cluttered,empty_single,empty_single_rate,"
            "empty_single_lo,empty_single_hi");
  // toy_t, grasp-only: empty 1 of 2 = 0.5, Wilson [0.094531, 0.905469].
  EXPECT_EQ(csvLine(csv, "paper_b,grasp-only,toy_t,"), "paper_b,grasp-only,toy_t,2,1,0,1,0.500000,0.094531,0.905469");
  EXPECT_EQ(csvCell(csv, "paper_b,grasp-only,box_flat,", "single_item_grasps"), "1");
  // Adaptive episode 0's log predates the types; episode 1 has no log: both are said.
  EXPECT_EQ(csvCell(csv, "paper_b,adaptive,unknown,", "single"), "1");
  EXPECT_NE(r.output.find("## Grasps on single-item units by item type"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truth.target_item_types"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 done episode(s) have no episode.jsonl"), std::string::npos) << r.output;
}

TEST_F(ReportCli, MalformedEpisodeLogExitsWith2NamingTheFileLineAndField) {
  const fs::path dir = batch("b", 0, 1, allLines());
  const fs::path log = singulate::testing::episodeLogPath(dir, "paper_b", "adaptive", 1);
  singulate::testing::writeFile(
      log, singulate::testing::episodeLogLine(0, {5}, {"toy_t"}, "single") +
               R"({"truth": {"target_item_ids": [4], "target_item_types": ["toy_t"], "outcome": "sideways"}})" "\n");
  const auto r = runSingulate("report " + dir.string() + " --no-figures");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(log.string() + ": line 2: truth.outcome"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"sideways\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "report"));
}

TEST_F(ReportCli, RefusesToOverwriteWithoutForce) {
  const fs::path dir = batch("b", 0, 1, allLines());
  ASSERT_EQ(runSingulate("report " + dir.string() + " --no-figures").exit_code, 0);
  const auto again = runSingulate("report " + dir.string() + " --no-figures");
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(runSingulate("report " + dir.string() + " --no-figures --force").exit_code, 0);
}

TEST_F(ReportCli, MergesShardsAndRefusesMismatchedOnes) {
  const fs::path s0 = batch("s0", 0, 2, doneLine("paper_b", "adaptive", 0, kA0) + doneLine("paper_b", "grasp-only", 0, kG0));
  const fs::path s1 = batch("s1", 1, 2, doneLine("paper_b", "adaptive", 1, kA1) + doneLine("paper_b", "grasp-only", 1, kG1));
  const fs::path out = root_ / "merged";
  const auto r = runSingulate("report " + s0.string() + " " + s1.string() + " --no-figures --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The same numbers as the single-folder batch.
  const std::string table2 = readAll(out / "table2.csv");
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "count_accuracy_pooled_lo"), "0.763869");
  EXPECT_EQ(csvCell(table2, "paper_b,adaptive,", "episodes_done"), "2");
  // A folder of another batch (4 episodes instead of 2) is refused, naming the field.
  const fs::path other = batch("other", 1, 2, "", /*episodes=*/4);
  const auto bad = runSingulate("report " + s0.string() + " " + other.string() + " --no-figures --out " +
                                (root_ / "x").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("batch.episodes"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(root_ / "x"));
}

TEST_F(ReportCli, BadFolderExitsWith2NamingTheFile) {
  const fs::path none = root_ / "none";
  fs::create_directories(none);
  auto r = runSingulate("report " + none.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((none / "manifest.json").string()), std::string::npos) << r.output;
  const fs::path bad = batch("bad", 0, 1, "{\"scenario\": \n" + doneLine("paper_b", "adaptive", 0, kA0));
  r = runSingulate("report " + bad.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((bad / "results.jsonl").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("line 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(bad / "report"));
}

TEST_F(ReportCli, WithoutMatplotlibWritesTheCsvsAndPrintsTheCommand) {
  const fs::path dir = batch("b", 0, 1, allLines());
  const auto r = runSingulate("report " + dir.string() + " --python /nonexistent/python3");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("plot_report.py"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "report" / "table2.csv"));
  EXPECT_FALSE(fs::exists(dir / "report" / "singulation_rate.png"));
}

TEST_F(ReportCli, DrawsTheFiguresWithMatplotlib) {
  if (!singulate::testing::pythonWithMatplotlib()) GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path dir = batch("b", 0, 1, allLines());
  // Final arrangements of every episode, as the batch writes them.
  for (const char* strategy : {"grasp-only", "adaptive"})
    for (const char* episode : {"0000", "0001"}) {
      const fs::path png = dir / "episodes" / "paper_b" / strategy / episode / "arrangement.png";
      fs::create_directories(png.parent_path());
      cv::imwrite(png.string(), cv::Mat(40, 60, CV_8UC3, cv::Scalar(40, 160, 220)));
    }
  const auto r = runSingulate("report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(readAll(dir / "report" / "arrangements.csv").find("adaptive/0001/arrangement.png"), std::string::npos);
  for (const char* f : {"singulation_rate.png", "grasp_errors.png", "pushes_per_counted.png", "arrangements.png"}) {
    const fs::path p = dir / "report" / f;
    ASSERT_TRUE(fs::exists(p)) << f << "\n" << r.output;
    EXPECT_GT(fs::file_size(p), 1000u) << f;
  }
}

}  // namespace
