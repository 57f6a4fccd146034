// Text forms of a batch report: Markdown beside the paper's figures, and the CSV files.
#include "metrics/report_output.h"

#include <gtest/gtest.h>

#include <sstream>

#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;

// Two strategies on paper_b, two episodes each (actual, counted, attempts, pushes,
// single, lucky, cluttered, multiple, empty single, empty multiple, lost, time [s]):
//   adaptive   ep0: 10 9 10 40 8 1 0 0 1 0 0 1080   ep1: 10 10 10 50 10 0 0 0 0 0 0 1200
//   grasp-only ep0: 10 7 15  0 4 2 0 1 0 8 1  600   ep1: failed
BatchReport smallReport(MergedBatch* batch) {
  const auto done = [](const std::string& strategy, int episode, testing::EpisodeCounts c) {
    EpisodeResultLine l;
    l.key = {"paper_b", strategy, episode};
    l.summary = testing::summaryJson(c, 2);
    return l;
  };
  EpisodeResultLine failed;
  failed.key = {"paper_b", "grasp-only", 1};
  failed.failed = true;
  failed.failure = "exit signal 11";
  batch->dirs = {"/tmp/batch"};
  batch->scenarios = {"paper_b"};
  batch->strategies = {"grasp-only", "adaptive"};
  batch->episodes = 2;
  batch->shards = {0};
  batch->lines = {done("adaptive", 0, {10, 9, 10, 40, 8, 1, 0, 0, 1, 0, 0, 1080}),
                  done("adaptive", 1, {10, 10, 10, 50, 10, 0, 0, 0, 0, 0, 0, 1200}),
                  done("grasp-only", 0, {10, 7, 15, 0, 4, 2, 0, 1, 0, 8, 1, 600}), failed};
  batch->line_dirs.assign(batch->lines.size(), "/tmp/batch");
  batch->warnings = {"something to know"};
  return aggregate(batch->lines, batch->scenarios, batch->strategies);
}

// CSV text -> header cells and rows of cells (no quoting in these files' numbers).
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

std::string cell(const std::vector<std::vector<std::string>>& csv, std::size_t row, const std::string& column) {
  const auto& header = csv.at(0);
  const auto it = std::find(header.begin(), header.end(), column);
  if (it == header.end()) return "<no column " + column + ">";
  return csv.at(row).at(static_cast<std::size_t>(it - header.begin()));
}

TEST(ReportOutput, Table2CsvHoldsEstimatesAndThePapersFigures) {
  MergedBatch batch;
  const BatchReport report = smallReport(&batch);
  const auto csv = parseCsv(table2Csv(report, PaperTable2::loadShipped()));
  ASSERT_EQ(csv.size(), 3u);  // header + grasp-only + adaptive
  for (const auto& r : csv) ASSERT_EQ(r.size(), csv[0].size());
  EXPECT_EQ(cell(csv, 2, "strategy"), "adaptive");
  EXPECT_EQ(cell(csv, 2, "paper_strategy"), "adaptive");
  EXPECT_EQ(cell(csv, 2, "episodes_done"), "2");
  // Count accuracy 19/20 = 0.95, Wilson: denom = 1.192073, centre = (0.95 + 0.096036)/1.192073 = 0.877494,
  // half = 1.644166 * sqrt(0.002375 + 0.002401) = 0.113625 -> [0.763869, 0.991119].
  EXPECT_EQ(cell(csv, 2, "count_accuracy_pooled"), "0.950000");
  EXPECT_EQ(cell(csv, 2, "count_accuracy_pooled_lo"), "0.763869");
  EXPECT_EQ(cell(csv, 2, "count_accuracy_pooled_hi"), "0.991119");
  // Counted {9, 10}: mean 9.5, s = 0.707107, se = 0.5, t(0.975, 1) = 12.706205 -> [3.146898, 15.853102].
  EXPECT_EQ(cell(csv, 2, "counted_mean"), "9.500000");
  EXPECT_EQ(cell(csv, 2, "counted_lo"), "3.146898");
  EXPECT_EQ(cell(csv, 2, "counted_hi"), "15.853102");
  EXPECT_EQ(cell(csv, 2, "counted_n"), "2");
  // Pushes per counted 90 / 19 = 4.736842; sums.
  EXPECT_EQ(cell(csv, 2, "pushes_per_counted_pooled"), "4.736842");
  EXPECT_EQ(cell(csv, 2, "sum_pushes"), "90");
  EXPECT_EQ(cell(csv, 2, "sum_robot_minutes"), "38.000000");
  // The paper's adaptive b column; its grasp errors/attempts 0/12 derived from its counts.
  EXPECT_EQ(cell(csv, 2, "paper_pushes_per_counted"), "4.800000");
  EXPECT_EQ(cell(csv, 2, "paper_grasp_errors_per_attempt"), "0.000000");
  // Grasp-only: one done episode -> a mean without interval; the paper prints no pushes/counted.
  EXPECT_EQ(cell(csv, 1, "episodes_failed"), "1");
  EXPECT_EQ(cell(csv, 1, "counted_mean"), "7.000000");
  EXPECT_EQ(cell(csv, 1, "counted_lo"), "");
  EXPECT_EQ(cell(csv, 1, "paper_pushes_per_counted"), "");
  // Paper grasp_only b: (1 + 0 + 4) / 15 = 0.333333.
  EXPECT_EQ(cell(csv, 1, "paper_grasp_errors_per_attempt"), "0.333333");
}

TEST(ReportOutput, PairedDifferencesCsv) {
  MergedBatch batch;
  const BatchReport report = smallReport(&batch);
  const auto csv = parseCsv(pairedDifferencesCsv(report));
  ASSERT_EQ(csv.size(), 1u + pairedMetrics().size());
  EXPECT_EQ(cell(csv, 1, "minuend"), "adaptive");
  EXPECT_EQ(cell(csv, 1, "subtrahend"), "grasp-only");
  EXPECT_EQ(cell(csv, 1, "metric"), "grasp_errors_per_attempt");
  // One pair (episode 0): 1/10 - 9/15 = -0.5, no interval.
  EXPECT_EQ(cell(csv, 1, "pairs"), "1");
  EXPECT_EQ(cell(csv, 1, "mean_difference"), "-0.500000");
  EXPECT_EQ(cell(csv, 1, "lo"), "");
}

TEST(ReportOutput, MarkdownPutsThePaperBesideEachStrategy) {
  MergedBatch batch;
  const BatchReport report = smallReport(&batch);
  const std::string md = markdownReport(batch, report, PaperTable2::loadShipped());
  EXPECT_NE(md.find("## paper_b (paper pile b)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Table II | grasp-only | paper grasp_only | adaptive | paper adaptive |"), std::string::npos)
      << md;
  // Pooled pushes per counted 4.74 [..] beside the paper's 4.80; grasp-only's paper cell "—".
  EXPECT_NE(md.find("| Pushes/Counted, pooled (ratio t) | 0.00 | — | 4.74 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 4.80 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Episodes done / failed | 1 / 1 | 1 trial | 2 / 0 | 1 trial |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Actual number in pile | 10.00 | 12 | 10.00 [10.00, 10.00] | 12 |"), std::string::npos) << md;
  EXPECT_NE(md.find("failed: paper_b grasp-only episode 1: exit signal 11"), std::string::npos) << md;
  EXPECT_NE(md.find("- something to know"), std::string::npos) << md;
  EXPECT_NE(md.find("| adaptive − grasp-only | grasp errors / attempts | 1 | -0.50 |"), std::string::npos) << md;
}

TEST(ReportOutput, ScenarioOutsideThePaperHasNoPaperColumns) {
  EpisodeResultLine l;
  l.key = {"green_items", "adaptive", 0};
  l.summary = testing::summaryJson({4, 4, 4, 20, 4, 0, 0, 0, 0, 0, 0, 240});
  MergedBatch batch;
  batch.lines = {l};
  const BatchReport report = aggregate(batch.lines, {"green_items"}, {"adaptive"});
  const std::string md = markdownReport(batch, report, PaperTable2::loadShipped());
  EXPECT_NE(md.find("## green_items\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| Table II | adaptive |\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("paper adaptive"), std::string::npos) << md;
}

TEST(ReportOutput, MarkdownListsAtMostTenFailuresPerStrategy) {
  MergedBatch batch;
  for (int e = 0; e < 12; ++e) {
    EpisodeResultLine l;
    l.key = {"paper_b", "adaptive", e};
    l.failed = true;
    l.failure = "exit signal 11";
    batch.lines.push_back(l);
  }
  const BatchReport report = aggregate(batch.lines, {"paper_b"}, {"adaptive"});
  const std::string md = markdownReport(batch, report, PaperTable2::loadShipped());
  EXPECT_NE(md.find("adaptive episode 9: exit signal 11"), std::string::npos) << md;
  EXPECT_EQ(md.find("adaptive episode 10: exit signal 11"), std::string::npos) << md;
  EXPECT_NE(md.find("adaptive: 2 more (see results.jsonl)"), std::string::npos) << md;
  EXPECT_NE(md.find("| Episodes done / failed | 0 / 12 |"), std::string::npos) << md;
}

TEST(ReportOutput, ArrangementsCsvListsExistingPicturesOnly) {
  const fs::path dir = testing::freshDir("report_output_arrangements");
  testing::writeFile(dir / "episodes/paper_b/adaptive/0001/arrangement.png", "png");
  MergedBatch batch;
  EpisodeResultLine a;
  a.key = {"paper_b", "adaptive", 1};
  EpisodeResultLine b;
  b.key = {"paper_b", "adaptive", 2};  // done, but no picture
  EpisodeResultLine c;
  c.key = {"paper_b", "fixed", 1};
  c.failed = true;
  batch.lines = {a, b, c};
  batch.line_dirs = {dir, dir, dir};
  const auto csv = parseCsv(arrangementsCsv(batch));
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv[1][0], "paper_b");
  EXPECT_EQ(csv[1][2], "1");
  EXPECT_EQ(csv[1][3], (dir / "episodes/paper_b/adaptive/0001/arrangement.png").string());
  fs::remove_all(dir);
}

// Two strategies' per-type rows as graspsByType makes them, and a note.
GraspsByType smallByType() {
  const auto row = [](const std::string& strategy, const std::string& type, TypeGraspCounts c) {
    TypeGraspRow r;
    r.scenario = "paper_b";
    r.strategy = strategy;
    r.type = type;
    r.counts = c;
    r.empty_single_rate = wilsonInterval(c.empty_single, c.grasps);
    return r;
  };
  GraspsByType g;
  g.rows = {row("grasp-only", "box_stripes", {2, 2, 0, 0}), row("grasp-only", "toy_t", {4, 1, 1, 2}),
            row("adaptive", "toy_t", {1, 1, 0, 0})};
  g.notes = {"something about the logs"};
  return g;
}

TEST(ReportOutput, GraspsByTypeCsvHasOneRowPerScenarioStrategyAndType) {
  const auto csv = parseCsv(graspsByTypeCsv(smallByType()));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0], (std::vector<std::string>{"scenario", "strategy", "item_type", "single_item_grasps", "single",
                                              "cluttered", "empty_single", "empty_single_rate", "empty_single_lo",
                                              "empty_single_hi"}));
  // toy_t, grasp-only: empty 2 of 4 = 0.5, Wilson [0.150039, 0.849961].
  EXPECT_EQ(csv[2], (std::vector<std::string>{"paper_b", "grasp-only", "toy_t", "4", "1", "1", "2", "0.500000",
                                              "0.150039", "0.849961"}));
  EXPECT_EQ(cell(csv, 3, "strategy"), "adaptive");
  EXPECT_EQ(cell(csv, 3, "empty_single_hi"), "0.793451");  // 0 of 1
}

TEST(ReportOutput, MarkdownHasTheGraspsByTypeSectionWithSumsAndNotes) {
  MergedBatch batch;
  const BatchReport report = smallReport(&batch);
  const GraspsByType by_type = smallByType();
  const std::string md = markdownReport(batch, report, PaperTable2::loadShipped(), &by_type);
  const std::size_t section = md.find("## Grasps on single-item units by item type");
  ASSERT_NE(section, std::string::npos) << md;
  EXPECT_LT(section, md.find("How the figures are computed")) << md;
  EXPECT_NE(md.find("| paper_b | grasp-only | toy_t | 4 | 1 | 1 | 2 | 0.50 [0.15, 0.85] |"), std::string::npos) << md;
  // grasp-only over its types: 6 grasps, 3 single, 1 cluttered, 2 empty = 0.33 [0.10, 0.70].
  EXPECT_NE(md.find("| paper_b | grasp-only | **all types** | 6 | 3 | 1 | 2 | 0.33 [0.10, 0.70] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| paper_b | adaptive | **all types** | 1 | 1 | 0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- note: something about the logs"), std::string::npos) << md;
  // Without the per-type figures the section is left out.
  EXPECT_EQ(markdownReport(batch, report, PaperTable2::loadShipped()).find("by item type"), std::string::npos);
}

}  // namespace
}  // namespace singulate::metrics
