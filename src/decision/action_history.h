#pragma once
// The action history of the Fig. 3 loop (paper Sec. III-A): every action with its
// target, plan and outcome, and the counters of the current target that the
// strategies decide on. Frames: base frame B, metres, like the plans.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "perception/push_evaluation.h"
#include "robot/robot_interface.h"

namespace singulate::decision {

/// The two action primitives (paper Sec. IV): the test action and the complete action.
/// Placing the grasped item is part of a grasp, not an action of its own.
enum class ActionKind {
  kPush,   ///< TestAction: perturb the target and evaluate the motion
  kGrasp,  ///< CompleteAction: grasp, and place the item if something is held
};

/// What became of the target after an action, as UpdateState sees it.
enum class TargetFate {
  kKept,            ///< found again in the new scene (target_after_id)
  kRemoved,         ///< grasped and counted: the target is complete
  kTopologyChange,  ///< split, merged, or another unit moved too: reset
  kVanished,        ///< no unit of the new scene is the target (left the table or the view): reset
};

/// Evidence and counters of the current target: what ConfidentOfSingulation decides on.
struct TargetState {
  int unit_id = 0;                        ///< id in the current scene; 0 = no target (reset)
  int pushes_on_target = 0;               ///< push actions on this target since it was selected
  int pushes_since_last_grasp = 0;        ///< push actions since its last grasp (or since selection)
  int grasps_on_target = 0;               ///< grasp actions on this target (all failed: it is still there)
  int evaluated_pushes = 0;               ///< pushes whose evaluation gave a likelihood ratio
  int freeing_pushes = 0;                 ///< pushes that replaced a grasp with no clear plan
  double log_ratio = 0.0;                 ///< accumulated log likelihood ratio (sum of logs)
  double ratio = 1.0;                     ///< exp(log_ratio)
  std::optional<ActionKind> last_action;  ///< last action on this target, none right after selection
};

/// One executed (or attempted) action.
struct ActionRecord {
  int step = 0;  ///< 0-based index in the episode
  ActionKind kind = ActionKind::kPush;
  /// "continue" (ContinueTestingLastTarget) or "highest_utility" (a new target).
  std::string selection;
  /// Why the action is what it is: "confident", "testing", or a fallback reason.
  std::string reason;
  int target_unit_id = 0;  ///< unit id in the scene before the action
  int target_points = 0;   ///< the target's point count
  double target_footprint_area_m2 = 0.0;
  Eigen::Vector3d target_centroid_B = Eigen::Vector3d::Zero();
  bool freeing_push = false;  ///< a push replacing a confident grasp with no clear plan
  /// A push bringing a unit cut by the workspace's edge back inward (planInwardPush); it
  /// tests nothing: the unit was only partly seen before it.
  bool inward_push = false;
  int observation_before = 0;  ///< index of the observation the action was planned on
  int observation_after = 0;   ///< index of the observation after it

  // Push (kind == kPush).
  std::optional<PushPlan> push_plan;
  std::optional<perception::PushEvaluation> push_evaluation;  ///< set when the after scene was segmented
  std::optional<double> push_ratio;                           ///< this push's likelihood ratio, when evaluated
  // Grasp (kind == kGrasp).
  std::optional<GraspPlan> grasp_plan;
  std::optional<GraspReport> grasp_report;
  std::optional<PlaceReport> place_report;  ///< set when something was held and placed
  bool counted = false;                      ///< the robot counted an item (holding after the grasp)

  ActionReport robot_report;  ///< push or grasp execution: status, reason, duration
  TargetFate target_fate = TargetFate::kKept;
  std::string fate_reason;     ///< a sentence, for every fate
  bool moved_nothing = false;  ///< executed, but no unit moved in the camera's view (push or empty grasp)
  int target_after_id = 0;     ///< unit id in the scene after the action; 0 unless kept
  TargetState target_after;    ///< the target's counters after UpdateState (zeros after a reset)
  double robot_clock_s = 0.0;  ///< robot clock after the action (and the observation), s
};

/// Sequence of actions plus the current target's state.
struct ActionHistory {
  std::vector<ActionRecord> records;
  TargetState target;
  /// Why the last target was dropped (empty at the start and while a target is tested).
  std::string reset_reason;

  int numActions() const { return static_cast<int>(records.size()); }
};

std::string toString(ActionKind kind);
std::string toString(TargetFate fate);

/// One line of episode.jsonl: every field of the record; the push evaluation via
/// perception::toJson. Positions rounded to 0.1 mm, ratios to 1e-6.
nlohmann::ordered_json toJson(const ActionRecord& record);
nlohmann::ordered_json toJson(const TargetState& target);

}  // namespace singulate::decision
