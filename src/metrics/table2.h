#pragma once
// One column of the paper's Table II (one episode), computed from ground truth
// and the robot's own counts. Rates are plain ratios (0.92, not 92 %).
//
// Division by zero: every x / 0 in this file is defined as 0 (e.g. pushes per
// counted item when nothing was counted), so rows never hold NaN or infinity and
// their JSON is always valid. A reader tells "0 because undefined" from the
// denominator, which is in the same row.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/grasp_outcome.h"

namespace singulate::metrics {

/// What the simulator (or a person watching a real trial) knows about one episode.
struct EpisodeGroundTruth {
  int actual_items = 0;              ///< items in the initial pile
  int items_lost = 0;                ///< (vii) items that left the workspace without being placed
  std::vector<GraspOutcome> grasps;  ///< label of every grasp attempt, in order
  int counted = 0;                   ///< items the robot counted (grasps that reported holding)
  int pushes = 0;                    ///< perturbation pushes executed
  double robot_clock_s = 0.0;        ///< robot motion time of the episode, seconds
  int observations = 0;              ///< frames observed (each costs perception time)
};

/// Every Table II entry of one episode, in the paper's order.
struct Table2Row {
  // Item counts.
  int actual = 0;               ///< actual number in pile
  int counted = 0;              ///< items counted by robot
  double count_accuracy = 0.0;  ///< counted / actual
  // Action counts.
  int grasp_attempts = 0;
  int pushes = 0;
  // Grasp attempt outcomes (Table I).
  int single = 0;
  int lucky = 0;
  int cluttered = 0;
  int multiple = 0;
  int empty_single = 0;
  int empty_multiple = 0;
  int lost = 0;  ///< (vii), items, not grasps
  // Singulation rate.
  double single_per_attempt = 0.0;             ///< single / grasp attempts
  double single_plus_lucky_per_attempt = 0.0;  ///< (single + lucky) / grasp attempts
  // Action efficiency.
  double grasps_per_counted = 0.0;   ///< grasp attempts / counted
  double pushes_per_counted = 0.0;   ///< pushes / counted
  double minutes_per_counted = 0.0;  ///< robot time (motion + perception) in minutes / counted
  // Where the time came from (not in the paper's table, kept for the record).
  double robot_clock_s = 0.0;  ///< motion time, s
  int observations = 0;
  double perception_time_per_observation_s = 0.0;  ///< charged per observation, s
  double robot_time_s = 0.0;                       ///< robot_clock_s + observations * perception time, s
};

/// Computes the row. `perception_time_per_observation_s` is added to the robot clock
/// for each observation. Throws InputError for negative counts or times.
Table2Row computeTable2Row(const EpisodeGroundTruth& truth, double perception_time_per_observation_s);

/// x / y, or 0 when y is 0 (see the file comment).
double safeRatio(double x, double y);
/// Sets the row's ratio columns (count accuracy, the per-attempt rates, the per-counted
/// efficiencies) from its counts and robot_time_s, by safeRatio. The one place they are computed.
void fillTable2Ratios(Table2Row* row);
/// The Table II row of a done episode, from its summary's "table2" (counts and robot_time_s;
/// the ratios by fillTable2Ratios). Throws InputError naming `file` and `where` (e.g. "line 3")
/// when a field is missing or mistyped.
Table2Row table2FromSummary(const nlohmann::json& summary, const std::string& file, const std::string& where);

/// Keys in the order of the struct (the paper's order), numbers unrounded.
nlohmann::ordered_json toJson(const Table2Row& row);

/// Column names of toCsvLine, matching assets/reference/paper_table2.csv after its
/// "strategy,pile" columns: actual,counted,count_accuracy,...,minutes_per_counted.
std::string table2CsvHeader();
/// One CSV line (no newline) of the paper's columns; ratios with 2 decimals, as printed in the paper.
std::string toCsvLine(const Table2Row& row);

}  // namespace singulate::metrics
