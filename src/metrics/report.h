#pragma once
// Batch report: aggregates the results lines of a batch (merged from its shards by
// metrics/batch_merge.h) into the paper's Table II per (scenario, strategy), with 95 % intervals, plus paired
// differences between strategies on the same piles (same scenario and episode index, hence the same seed).
//
// Estimates (see metrics/statistics.h for the formulas):
//   - per-episode means of every Table II column: Student t interval over the done
//     episodes. A ratio column (count accuracy, .../attempts, .../counted) is
//     undefined in an episode whose denominator is 0 (Table2Row stores 0 there);
//     such episodes are left out of that column's mean, and `n` says how many were used.
//   - pooled rates (sum of numerators / sum of denominators over the done
//     episodes) with Wilson score intervals: count accuracy (counted / actual),
//     single / attempts, (single + lucky) / attempts, grasp errors / attempts where
//     grasp errors = multiple + empty_single + empty_multiple. Wilson treats every
//     attempt (item) as independent; attempts within one episode are not, so these
//     intervals are narrower than a cluster-aware one would be.
//   - pooled ratios above 1 (grasps, pushes and minutes per counted item): ratio of
//     sums with the linearised t interval over episodes (which does respect the
//     episode as the unit).
//   - paired differences (minuend - subtrahend) of per-episode values: paired t
//     interval over the episode indices where both episodes are done and defined.
// Failed episodes are counted, listed and left out of every figure.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metrics/batch_merge.h"
#include "metrics/batch_results.h"
#include "metrics/statistics.h"
#include "metrics/table2.h"

namespace singulate::metrics {

/// The per-episode value of a Table II column ("counted", "pushes_per_counted", ...,
/// plus "grasp_errors_per_attempt"), or nullopt when the column is a ratio whose
/// denominator is 0 in this row. Throws std::invalid_argument for an unknown column.
std::optional<double> episodeValue(const Table2Row& row, const std::string& column);

/// Columns averaged per episode: the paper's Table II columns in its order, then
/// grasp_errors_per_attempt (= (multiple + empty_single + empty_multiple) / attempts).
const std::vector<std::string>& table2MeanColumns();

/// Table II of one (scenario, strategy).
struct StrategyReport {
  std::string scenario;
  std::string strategy;
  /// config.pushes_before_grasp of the done episodes when they all agree, else nullopt.
  std::optional<int> pushes_before_grasp;
  std::optional<std::string> paper_pile;      ///< "a".."d" for paper_a..paper_d
  std::optional<std::string> paper_strategy;  ///< grasp_only, fixed2, fixed5, adaptive
  int episodes_done = 0;
  int episodes_failed = 0;
  int episodes_incomplete = 0;  ///< done, but summary.status is not "complete" (e.g. action cap)
  std::vector<std::string> failures;  ///< "episode 3: <reason>" of each failed episode
  /// Per-episode mean of each table2MeanColumns() entry, over done episodes where defined.
  std::map<std::string, MeanEstimate> means;
  // Pooled rates over the done episodes, Wilson intervals.
  RateEstimate count_accuracy;                 ///< sum counted / sum actual
  RateEstimate single_per_attempt;             ///< sum single / sum attempts
  RateEstimate single_plus_lucky_per_attempt;  ///< sum (single + lucky) / sum attempts
  RateEstimate grasp_errors_per_attempt;       ///< sum (multiple + empty_single + empty_multiple) / sum attempts
  // Pooled ratios over the done episodes, linearised t intervals.
  RatioEstimate grasps_per_counted;   ///< sum attempts / sum counted
  RatioEstimate pushes_per_counted;   ///< sum pushes / sum counted
  RatioEstimate minutes_per_counted;  ///< sum robot time [min] / sum counted
};

/// Per-episode metrics compared between strategies.
const std::vector<std::string>& pairedMetrics();  ///< grasp_errors_per_attempt, count_accuracy, pushes_per_counted, minutes_per_counted

/// One paired difference: minuend - subtrahend on the same (scenario, episode index).
struct PairedDifference {
  std::string scenario;
  std::string minuend;     ///< strategy, e.g. "adaptive"
  std::string subtrahend;  ///< strategy, e.g. "fixed"
  std::string metric;      ///< one of pairedMetrics()
  MeanEstimate difference;       ///< over the pairs; n = number of pairs
  double mean_minuend = 0.0;     ///< mean over the same pairs (NaN if none)
  double mean_subtrahend = 0.0;  ///< mean over the same pairs (NaN if none)
};

/// The whole report's figures.
struct BatchReport {
  std::vector<StrategyReport> rows;              ///< scenario-major, in the given orders
  std::vector<PairedDifference> differences;     ///< per scenario, per strategy pair, per metric
};

/// Aggregates done and failed lines. Rows follow `scenarios` x `strategies` (names
/// that occur in lines but not in the orders are appended in order of appearance);
/// a (scenario, strategy) with no line at all still gets a row (0 done, 0 failed).
/// Strategy pairs: every pair of strategies, minuend the later in the order
/// grasp-only < fixed < adaptive < others (so adaptive - fixed, adaptive -
/// grasp-only, fixed - grasp-only). `file` names the results in errors from
/// table2FromSummary. Throws InputError for a done line whose summary lacks Table II
/// fields, and for a key that occurs twice.
BatchReport aggregate(const std::vector<EpisodeResultLine>& lines, const std::vector<std::string>& scenarios,
                      const std::vector<std::string>& strategies, const std::string& file = "<results>");

}  // namespace singulate::metrics
