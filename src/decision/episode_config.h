#pragma once
// Parameters of one pile-interaction episode (paper Sec. IV, VI-A), all in one
// YAML file. Missing keys keep the defaults below; unknown keys are errors.
//
//   strategy: adaptive              # grasp-only | fixed | adaptive
//   pushes_before_grasp: 2          # fixed: K
//   ratio_threshold: 12.0           # adaptive: r
//   min_pushes_adaptive: 2
//   max_pushes_per_target: 10
//   max_freeing_pushes: 2
//   edge_unit_min_inside_m: 0.015
//   max_actions: 400
//   perception_time_per_observation_s: 2.0
//   likelihood_model: assets/models/likelihood_trained.yaml
//   push_planner: {...}             # planning::PushPlannerConfig
//   grasp_planner: {...}            # planning::GraspPlannerConfig
//   perception:
//     segmentation: {...}           # perception::SegmentationConfig
//     push_evaluation: {...}        # perception::PushEvaluationConfig
//
// Command-line overrides are "dotted.key=value" strings (e.g. "strategy=fixed",
// "perception.segmentation.cluster_tolerance=0.012") loaded on top of the file.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/error.h"
#include "perception/likelihood_model.h"
#include "perception/perception_config.h"
#include "planning/grasp_planner.h"
#include "planning/push_planner.h"

namespace singulate::decision {

struct InteractionConfig {
  /// "grasp-only", "fixed" or "adaptive" (paper Sec. VI-A strategies 1-3).
  std::string strategy = "adaptive";
  /// Fixed strategy: pushes on a new target before its first grasp (K; the paper's
  /// main runs use 2, its Sec. VI-C follow-up 5).
  int pushes_before_grasp = 2;
  /// Adaptive strategy: grasp when the accumulated likelihood ratio is at least this (r).
  /// Chosen, as the paper chose its 6, from the shipped model's ROC: with the target's top
  /// levels in the evidence, 12 declares as few multi-item units single as the paper-style
  /// model (assets/models/likelihood_paper_style.yaml) does at 6, after fewer pushes.
  double ratio_threshold = 12.0;
  /// Adaptive strategy: pushes on a target before a grasp is considered at all.
  int min_pushes_adaptive = 2;
  /// All strategies: ContinueTestingLastTarget is false once the target has had more
  /// than this many pushes (the target is reset; paper: "more than 10 pushes").
  int max_pushes_per_target = 10;
  /// Adaptive strategy: a target still not confident after more than max_pushes_per_target
  /// pushes, none of which split it or merged it, is grasped once instead of reset. A unit of
  /// several items nearly always comes apart within that many pushes, while a single item
  /// whose pushes the evaluation keeps misjudging is otherwise pushed, reset and pushed
  /// again without end. False: the paper's reset.
  bool grasp_at_push_cap = true;
  /// All strategies: after this many futile actions in a row on units at the same spot,
  /// that spot is left alone: the target is dropped and units within failed_spot_radius_m
  /// of it are chosen only when nothing else is left. Futile: the robot could not execute
  /// the action (an unreachable push or grasp, a blocked descent), or it ran and changed
  /// nothing the camera sees (a push or an empty grasp after which no unit moved). Without
  /// it an out-of-reach unit, the smallest, is selected again and again until the action
  /// cap, and a box wedged against a neighbour gets the same empty grasp again and again
  /// (not in the paper, whose PR2 had a human watching it).
  int max_failed_actions_at_spot = 3;
  double failed_spot_radius_m = 0.03;
  /// All strategies: the episode ends as incomplete once every unit left sits at a spot
  /// given up on this many times (the robot cannot act on any of them; without this rule
  /// an unreachable last unit takes every action up to the cap).
  int max_give_ups_at_spot = 2;
  /// Testing strategies (fixed, adaptive): a grasp the strategy is confident of, whose
  /// planner finds no plan with both pads clear of what the camera saw (GraspPlan::
  /// why_not_clear: a pad over a neighbour, or landing where the camera could not see), is
  /// replaced by a push, planned as any test push, which moves the unit away from its
  /// neighbours: at most this many times per target, and while it has had fewer than
  /// max_pushes_per_target pushes; then it is grasped as planned. 0: never. Blocked grasps
  /// are most of the empty ones. Grasp-only grasps regardless: it never pushes to test.
  int max_freeing_pushes = 2;
  /// All strategies, grasp-only too: a unit cut by the workspace's edge (SpatialUnit::
  /// cut_by_workspace) whose centroid lies at least this far inside the box is pushed back
  /// inward (planning::planInwardPush); nearer the edge it is taken for an item outside
  /// reaching in (an arranged one) and left alone. Such units come after the fully seen ones
  /// in target selection, before spots given up on. Negative: every cut unit is left alone.
  double edge_unit_min_inside_m = 0.015;
  /// Testing strategies (fixed, adaptive): a unit with no clear start for a test push
  /// (planning::clearPushStarts is 0: neighbours within gripper_clearance_m all around) and
  /// no clear grasp (GraspPlan::why_not_clear) is boxed in. It waits while any other unit, not
  /// given up on more often, can be acted on: target selection puts it after those, and a
  /// target that becomes boxed in is dropped for them unless it is already confident. Its
  /// neighbours' removal usually frees it; grasped untested instead, such a unit came up
  /// empty most of the time. False: a unit with no test push is grasped at once.
  bool defer_boxed_in_units = true;
  /// Testing strategies, with defer_boxed_in_units: a unit whose clear test pushes all have
  /// less than this room ahead (planning::PushRoom::most_room_ahead_m) is cramped: each push
  /// would shove a neighbour along, and most such pushes merge or split units, which resets
  /// the evidence. It is deferred as a boxed-in unit is, but before the boxed-in ones. 0: off.
  double min_room_ahead_m = 0.01;
  /// Actions (pushes + grasps, executed or not) after which the episode ends as incomplete.
  int max_actions = 400;
  /// Perception time charged per observation for the Table II time column, seconds.
  /// The simulator's perception runs in wall time unrelated to a robot, so it is not
  /// measured; 2 s is an assumption of the order of the paper's 2013 pipeline (Kinect
  /// capture, PCL segmentation, optical flow, dense check on the PR2's computer).
  double perception_time_per_observation_s = 2.0;
  /// Likelihood model file. A relative path resolves against the data directory
  /// (singulate::dataPath), like the shipped default. Wins over perception.likelihood_model,
  /// which this file does not accept.
  std::string likelihood_model = "assets/models/likelihood_trained.yaml";
  planning::PushPlannerConfig push;    ///< YAML key push_planner
  planning::GraspPlannerConfig grasp;  ///< YAML key grasp_planner
  /// YAML key perception: segmentation and push_evaluation (likelihood_model is ignored here).
  perception::PerceptionConfig perception;

  /// Lists the fields for readConfig and configToJson (common/config_fields.h). The
  /// perception map takes the segmentation and push_evaluation sections only.
  template <class Fields>
  void visitFields(Fields& f) {
    f("strategy", strategy);
    f("pushes_before_grasp", pushes_before_grasp);
    f("ratio_threshold", ratio_threshold);
    f("min_pushes_adaptive", min_pushes_adaptive);
    f("max_pushes_per_target", max_pushes_per_target);
    f("grasp_at_push_cap", grasp_at_push_cap);
    f("max_failed_actions_at_spot", max_failed_actions_at_spot);
    f("failed_spot_radius_m", failed_spot_radius_m);
    f("max_give_ups_at_spot", max_give_ups_at_spot);
    f("max_freeing_pushes", max_freeing_pushes);
    f("edge_unit_min_inside_m", edge_unit_min_inside_m);
    f("defer_boxed_in_units", defer_boxed_in_units);
    f("min_room_ahead_m", min_room_ahead_m);
    f("max_actions", max_actions);
    f("perception_time_per_observation_s", perception_time_per_observation_s);
    f("likelihood_model", likelihood_model);
    f("push_planner", push);
    f("grasp_planner", grasp);
    f.group("perception", [this](auto& p) {
      p("segmentation", perception.segmentation);
      p("push_evaluation", perception.push_evaluation);
    });
  }
  /// Appends a problem for each invalid field, naming it.
  void validate(Problems* problems, const std::string& file) const;
};

/// The strategy names makeStrategy accepts, in the paper's order.
const std::vector<std::string>& strategyNames();

/// Parses and validates a config from YAML text (`source` names it in errors), then
/// applies `overrides` ("dotted.key=value", errors name "<cli>"). Throws InputError.
InteractionConfig parseInteractionConfig(const std::string& text, const std::string& source,
                                         const std::vector<std::string>& overrides = {});
/// Loads a config file; an empty path means all defaults. Overrides as above.
InteractionConfig loadInteractionConfig(const std::string& path, const std::vector<std::string>& overrides = {});
/// Applies "dotted.key=value" overrides to a config and validates the result.
/// Throws InputError naming "<cli>" and the key for a malformed override, an unknown
/// key or a bad value; *config is unchanged then.
void applyOverrides(InteractionConfig* config, const std::vector<std::string>& overrides);

/// The likelihood model path to load: dataPath(config.likelihood_model).
std::filesystem::path likelihoodModelPath(const InteractionConfig& config);
/// The model at likelihoodModelPath(config). A file that cannot be read is an InputError
/// naming the path and the `likelihood_model` field that chose it.
perception::LikelihoodModel loadLikelihoodModel(const InteractionConfig& config);

/// Every effective field, nested like the YAML, keys in visitFields order (a canonical dump:
/// configToJson, so a field is in it once it is in its config's visitFields).
nlohmann::ordered_json toJson(const InteractionConfig& config);
/// hashHex (common/hash.h) of toJson(config).dump(): 16 lowercase hex digits. Equal configs give
/// equal hashes on every platform, and every field a config reads is in the hash.
std::string configHash(const InteractionConfig& config);

}  // namespace singulate::decision
