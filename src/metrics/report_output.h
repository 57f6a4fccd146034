#pragma once
// Text forms of a batch report: the Markdown report (Table II per
// scenario, side by side with the paper's figures, then paired differences, then
// grasps on single-item units by item type) and the CSV files that
// tools/plot_report.py draws from.

#include <string>
#include <vector>

#include "metrics/grasps_by_type.h"
#include "metrics/paper_table2.h"
#include "metrics/report.h"

namespace singulate::metrics {

/// A table as text cells: a header and rows of the same width.
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// The scenarios of a report, in its order, and the (scenario, strategy) rows of one.
std::vector<std::string> reportScenarios(const BatchReport& report);
std::vector<const StrategyReport*> scenarioCells(const BatchReport& report, const std::string& scenario);

/// Table II of one scenario: one column per strategy (its estimate with the 95 % interval)
/// and, for the paper's piles, the paper's figure beside each. Empty when the scenario
/// has no rows.
TextTable table2Table(const BatchReport& report, const PaperTable2& paper, const std::string& scenario);

/// The paired differences of one scenario: difference, metric, pairs, mean [CI], means.
TextTable pairedDifferencesTable(const BatchReport& report, const std::string& scenario);

/// A table in Markdown (cells as they are).
std::string markdownTable(const TextTable& table);

/// report.md: the batch (folders, build, definition), warnings, then per scenario a
/// Table II with one column per strategy and the paper's figure beside it (when the
/// scenario is one of the paper's piles), the failures, the paired differences and
/// how every figure was computed. With `by_type`, a section on grasps on single-item
/// units per item type (its rows, an "all types" row per scenario and strategy, and
/// its notes) comes before that last part. Numbers with 2 decimals; "—" where undefined.
std::string markdownReport(const MergedBatch& batch, const BatchReport& report, const PaperTable2& paper,
                           const GraspsByType* by_type = nullptr);

/// table2.csv: a header and one row per (scenario, strategy): episode counts; for
/// every table2MeanColumns() entry <c>_mean,<c>_lo,<c>_hi,<c>_n; the pooled
/// figures <name>_pooled,<name>_pooled_lo,<name>_pooled_hi with their sums; and the
/// paper's figures paper_<column> (empty when the paper has none). 6 decimals,
/// empty cells where undefined.
std::string table2Csv(const BatchReport& report, const PaperTable2& paper);

/// paired_differences.csv: scenario,minuend,subtrahend,metric,pairs,mean_difference,lo,hi,sd,
/// mean_minuend,mean_subtrahend.
std::string pairedDifferencesCsv(const BatchReport& report);

/// arrangements.csv: scenario,strategy,episode,path for every done episode whose
/// <folder>/episodes/<scenario>/<strategy>/<NNNN>/arrangement.png exists (absolute paths).
std::string arrangementsCsv(const MergedBatch& batch);

/// missing_episodes.csv: scenario,strategy,episode,shard,folder for every episode of the
/// batch without a result line (folder: that shard's, absolute; empty when not given).
std::string missingEpisodesCsv(const MergedBatch& batch);

/// grasps_by_type.csv: scenario,strategy,item_type,single_item_grasps,single,cluttered,
/// empty_single,empty_single_rate,empty_single_lo,empty_single_hi; one row per
/// GraspsByType row (item_type "unknown" for logs without types). 6 decimals.
std::string graspsByTypeCsv(const GraspsByType& by_type);

/// The paper's grasp errors / attempts of a cell, (multiple + empty_single +
/// empty_multiple) / grasp_attempts, derived from its counts (the paper prints no such row).
std::optional<double> paperGraspErrorsPerAttempt(const PaperCell& cell);

}  // namespace singulate::metrics
