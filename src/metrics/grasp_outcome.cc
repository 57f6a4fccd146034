#include "metrics/grasp_outcome.h"

#include <fmt/format.h>

#include "common/error.h"

namespace singulate::metrics {

GraspOutcome labelGrasp(int items_in_target, int items_grasped) {
  if (items_in_target < 0 || items_grasped < 0) {
    throw InputError("<ground truth>", items_in_target < 0 ? "items_in_target" : "items_grasped",
                     fmt::format("must not be negative, got items_in_target = {}, items_grasped = {}", items_in_target,
                                 items_grasped));
  }
  // Columns of Table I: was the target one item (or none) or a pile of several?
  const bool pile = items_in_target > 1;
  // Rows: nothing, exactly one, or several items in the hand.
  if (items_grasped == 0) return pile ? GraspOutcome::kEmptyMultiple : GraspOutcome::kEmptySingle;
  if (items_grasped == 1) return pile ? GraspOutcome::kLucky : GraspOutcome::kSingle;
  return pile ? GraspOutcome::kMultiple : GraspOutcome::kCluttered;
}

std::string toString(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kSingle:
      return "single";
    case GraspOutcome::kLucky:
      return "lucky";
    case GraspOutcome::kCluttered:
      return "cluttered";
    case GraspOutcome::kMultiple:
      return "multiple";
    case GraspOutcome::kEmptySingle:
      return "empty_single";
    case GraspOutcome::kEmptyMultiple:
      return "empty_multiple";
  }
  return "unknown";
}

std::string paperLabel(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kSingle:
      return "(i) Single grasp";
    case GraspOutcome::kLucky:
      return "(ii) Lucky grasp";
    case GraspOutcome::kCluttered:
      return "(iii) Cluttered grasp";
    case GraspOutcome::kMultiple:
      return "(iv) Multiple grasp";
    case GraspOutcome::kEmptySingle:
      return "(v) Empty single";
    case GraspOutcome::kEmptyMultiple:
      return "(vi) Empty multiple";
  }
  return "unknown";
}

bool isSuccess(GraspOutcome outcome) { return outcome == GraspOutcome::kSingle || outcome == GraspOutcome::kLucky; }

}  // namespace singulate::metrics
