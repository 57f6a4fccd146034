#pragma once
// Labelled pushes from a batch's episode logs: the likelihood model's training rows
// (perception::TrainingPush, the rows of pushes.csv) as the pile-interaction loop met
// them, so a model can be fitted on, and its ROC drawn from, single items among
// neighbours and multi-item units in clutter rather than the generator's lone piles.
//
// Each push line of an episode.jsonl with a push evaluation is one row:
//   sequence      the episode's position in the batch (done episodes, sorted by key)
//   segment       0-based run of evaluated pushes over which the loop accumulated evidence
//                 on one target: a run ends where the loop reset the target
//                 (target_after.evaluated_pushes back to 0: a topology change, a grasp, a
//                 new target) or where ground truth gives the target another label
//   label, items, item_types   from truth (target_item_count, target_item_types);
//                 pushes on units of no item are left out
//   push          1-based index of the push within the episode (push lines only)
//   outcome, perceived   push_evaluation.outcome, as perception reported it
//   true_units    0: the log does not record over how many units the items spread
//   the numbers   push_evaluation's translation_m, rotation_deg, best_score (score),
//                 tight_score, split_gain and motion_class; 0 without a best motion
//   levels_step_m push_evaluation.target_levels.step_m; 0 in logs written before it existed
// Pushes back in from the workspace's edge (inward_push) take no evidence and are left out.
// This is evaluation code: the labels are ground truth, which no decision ever sees.

#include <filesystem>
#include <vector>

#include "metrics/report.h"
#include "perception/training_data.h"

namespace singulate::metrics {

/// The labelled pushes of one episode.jsonl, with `sequence` as their sequence index.
/// Throws InputError naming `file`, the line and the field when the file cannot be read,
/// a line is not a JSON object or has no kind, or a push line's truth or push_evaluation
/// lacks a field or has the wrong type.
std::vector<perception::TrainingPush> readEpisodePushes(const std::filesystem::path& file, int sequence);

/// What a batch's logs gave.
struct BatchPushes {
  std::vector<perception::TrainingPush> pushes;  ///< every episode's rows, episode by episode
  int episodes_read = 0;                         ///< done episodes whose log was read
  int episodes_without_log = 0;                  ///< done episodes with no episode.jsonl (left out)
};

/// The labelled pushes of every done episode of a batch, in the batch's key order.
/// Throws InputError as readEpisodePushes.
BatchPushes batchPushes(const MergedBatch& batch);

}  // namespace singulate::metrics
