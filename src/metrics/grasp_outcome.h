#pragma once
// Ground-truth labels of grasp attempts (paper Table I). A grasp is labelled from
// the number of items in the target spatial unit and the number of items the robot
// actually lifted; lost items (vii) are counted per episode, not per grasp.
// This is evaluation code: it takes ground truth, which no decision ever sees.

#include <string>

namespace singulate::metrics {

/// Table I rows/columns: the target held one item ("single" column) or N > 1 items.
enum class GraspOutcome {
  kSingle,         ///< (i)   1 item in the target, 1 item grasped: singulation success
  kLucky,          ///< (ii)  N > 1 items in the target, 1 item grasped: success by chance
  kCluttered,      ///< (iii) 1 item in the target, N > 1 items grasped (a neighbour came along)
  kMultiple,       ///< (iv)  N > 1 items in the target, N > 1 items grasped
  kEmptySingle,    ///< (v)   1 item in the target, nothing grasped
  kEmptyMultiple,  ///< (vi)  N > 1 items in the target, nothing grasped
};

/// Number of GraspOutcome values, for arrays indexed by outcome.
inline constexpr int kNumGraspOutcomes = 6;

/// Labels one grasp. `items_in_target` is the number of distinct items whose points
/// make up the target unit; 0 (a unit of no item, e.g. a robot or shadow artefact)
/// is treated like the single column, since the target was not a pile. Throws
/// InputError when either count is negative.
GraspOutcome labelGrasp(int items_in_target, int items_grasped);

/// Snake-case key, stable for JSON and CSV: "single", "lucky", "cluttered",
/// "multiple", "empty_single", "empty_multiple".
std::string toString(GraspOutcome outcome);
/// The paper's label, e.g. "(i) Single grasp".
std::string paperLabel(GraspOutcome outcome);
/// True for (i) and (ii): exactly one item was grasped.
bool isSuccess(GraspOutcome outcome);

}  // namespace singulate::metrics
