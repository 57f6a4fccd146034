#pragma once
// The pile interaction loop of the paper's Fig. 3 for the arrangement task (Sec. IV):
//
//   SceneState = GetCurrentState()
//   while TaskIncomplete(SceneState, ActionHistory):
//     Target = SelectTarget(SceneState, ActionHistory)   // ContinueTestingLastTarget ? LastTarget
//                                                         //   : HighestUtilityTarget (smallest footprint)
//     Action = SelectAction(Target, ...)                  // ConfidentOfSingulation ? grasp : push
//     Result = EvaluateAction(Target, Action)             // executes it, observes, segments, matches
//     SceneState, ActionHistory = UpdateState(...)
//
// The core sees only the robot interface (frames, plans, reports); ground truth
// reaches the simulator's runner through the EpisodeObserver, never the decisions.
// Frames: base frame B, metres.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/random.h"
#include "decision/action_history.h"
#include "decision/episode_config.h"
#include "decision/failed_spots.h"
#include "decision/strategy.h"
#include "perception/likelihood_model.h"
#include "perception/segmentation.h"
#include "robot/robot_interface.h"

namespace singulate::decision {

enum class EpisodeStatus {
  kComplete,    ///< no spatial unit is left on the table
  kIncomplete,  ///< the action cap was reached with units left
  kFailed,      ///< perception could not go on (no table plane); reason says why
};

/// Summary and full history of one episode.
struct EpisodeResult {
  EpisodeStatus status = EpisodeStatus::kComplete;
  std::string reason;                 ///< a sentence for every status
  std::vector<ActionRecord> actions;  ///< every action, in order
  int items_counted = 0;              ///< grasps after which the robot was holding something
  int pushes = 0;                     ///< push actions the robot executed (report kDone)
  int grasp_attempts = 0;             ///< grasp actions the robot executed (report kDone)
  int failed_actions = 0;             ///< actions the robot reported as not executed (kFailed)
  int observations = 0;               ///< frames observed, the initial one included
  int units_remaining = 0;            ///< spatial units in full view in the last scene
  int units_cut_by_workspace = 0;     ///< and units reaching the edge of the camera's workspace (not acted on)
  double robot_clock_s = 0.0;         ///< robot motion time of the episode, s
  double perception_time_s = 0.0;     ///< observations * perception_time_per_observation_s
  double robot_time_s = 0.0;          ///< robot_clock_s + perception_time_s (Table II's time)
};

/// Hooks for the runner (episode log, ground-truth labelling). Every callback has an
/// empty default; none may change the episode.
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  /// After each observation is segmented; index 0 is the initial one, action i's is i + 1.
  virtual void onObservation(int /*index*/, const Frame& /*frame*/,
                             const perception::SegmentationResult& /*segmentation*/) {}
  /// Just before the robot executes an action: target and plan are filled in.
  virtual void onActionPlanned(const ActionRecord& /*record*/) {}
  /// After the action, its observation and UpdateState: the record is final.
  virtual void onAction(const ActionRecord& /*record*/) {}
};

class PileInteraction {
 public:
  /// All references must outlive the object. Throws InputError for an invalid config.
  PileInteraction(const InteractionConfig& config, const Strategy& strategy, const perception::LikelihoodModel& model,
                  RobotInterface& robot, RandomGenerator& rng, EpisodeObserver* observer = nullptr);

  /// Runs one episode from the robot's current state to the end. Call once.
  /// Robot and perception input errors (InputError, SimulationError) propagate.
  EpisodeResult run();

  // The named steps of Fig. 3, public so that tests can check them one by one.
  /// Observes and segments the scene (GetCurrentState). False when segmentation failed.
  bool getCurrentState();
  /// Units remain, the action cap is not reached and perception has not failed.
  bool taskIncomplete() const;
  /// The id of the unit to act on; a new target resets the target state.
  int selectTarget();
  /// The last target is still there, was not reset or removed, the strategy keeps
  /// targets, it has had at most max_pushes_per_target pushes, and it is not boxed in or
  /// cramped while another unit comes before it (unless it is to be grasped now).
  bool continueTestingLastTarget() const;
  /// The unit with the smallest footprint area (ties: fewer points, then lower id), among
  /// those away from spots where actions kept failing (all units if none is), roomy before
  /// cramped before boxed in (crowding()), then not cut by the workspace's edge.
  int highestUtilityTarget() const;
  /// ConfidentOfSingulation ? kGrasp (CompleteAction) : kPush (TestAction).
  ActionKind selectAction() const;
  /// Executes the action via the robot, observes, segments and finds the target again.
  /// Returns false when the new observation could not be segmented (episode failed).
  bool evaluateAction(int target_id, ActionKind action);

  const ActionHistory& history() const { return history_; }
  const perception::SceneState& scene() const { return scene_; }
  int observations() const { return observations_; }

 private:
  bool observe(Frame* frame, perception::SegmentationResult* segmentation);
  void updateState(ActionRecord record, Frame frame_after, perception::SceneState scene_after);
  // Forgets the current target's evidence and push history (a new target, or none).
  void forgetTargetHistory();
  // The push planner's config for the current target.
  planning::PushPlannerConfig pushConfig() const;

  const InteractionConfig& config_;
  const Strategy& strategy_;
  const perception::LikelihoodModel& model_;
  RobotInterface& robot_;
  RandomGenerator& rng_;
  EpisodeObserver* observer_;

  Frame frame_;                                      // the observation the scene came from
  perception::SceneState scene_;                     // SceneState
  ActionHistory history_;                            // ActionHistory
  perception::LikelihoodAccumulator accumulator_;    // evidence of the current target
  std::vector<Eigen::Vector3d> avoid_directions_B_;  // pushes on the current target that moved nothing
  // A push of the current target's upper part moved it as one (its ratio favoured one item):
  // its levels are one item's (an L standing on its edge), so further pushes meet its near side.
  bool upper_part_moved_as_one_ = false;
  std::string selection_;                            // how the last selectTarget chose
  // Robot-failed actions in a row at one spot (target centroids within failed_spot_radius_m),
  // and the spots given up on.
  int failed_in_a_row_ = 0;
  Eigen::Vector3d last_failed_centroid_B_ = Eigen::Vector3d::Zero();
  FailedSpots failed_spots_;
  // Inward pushes that failed or moved nothing: (target centroid, direction), base frame.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> failed_inward_pushes_;
  /// The failed spot `u` lies at, or null.
  const FailedSpots::Spot* failedSpotOf(const perception::SpatialUnit& u) const;
  /// Why the units left were given up on, one clause per spot.
  std::string whyAbandoned() const;
  /// Gives up on the target's spot for good (max_give_ups_at_spot at once) without an action,
  /// for the reason `why`, and drops the target and its evidence.
  void leaveForGood(const perception::SpatialUnit& target, std::string why);
  /// Cut by the workspace's edge, with its centroid edge_unit_min_inside_m or more inside.
  bool isRecoverableEdgeUnit(const perception::SpatialUnit& u) const;
  /// Fills rec's target fate after an action that tests nothing (an empty grasp, an inward
  /// push): the target matched into `scene_after` as after a push.
  void matchAfterUntestedAction(const perception::SpatialUnit& target, const Frame& frame_after,
                                const perception::SceneState& scene_after, const std::string& what,
                                ActionRecord* rec) const;
  /// How crowded a unit is for a testing strategy with defer_boxed_in_units on: kBoxedIn (no
  /// clear start for a test push and no clear grasp), kCramped (clear pushes, each with less
  /// than min_room_ahead_m room ahead) or kRoomy. Computed once per unit of a scene
  /// (crowding_, by unit id).
  enum class Crowding { kRoomy = 0, kCramped = 1, kBoxedIn = 2 };
  Crowding crowding(const perception::SpatialUnit& u) const;
  /// The adaptive target has passed max_pushes_per_target pushes without a grasp and
  /// grasp_at_push_cap is on: it is grasped once, then reset as usual.
  bool atPushCapGrasp(const TargetState& t) const;
  mutable std::vector<std::optional<Crowding>> crowding_;
  /// Every remaining unit sits at a spot given up on max_give_ups_at_spot times.
  bool onlyAbandonedUnitsRemain() const;
  /// The units of the current scene the loop acts on: all but those cut by the workspace's
  /// edge near it (partly out of view: an arranged item reaching in, say); cut units farther
  /// inside are pushed back in. The one place that rule lives.
  std::vector<const perception::SpatialUnit*> actionableUnits() const;
  int unitsInView() const { return static_cast<int>(actionableUnits().size()); }
  bool drop_target_ = false;  // the current target sits at a spot just given up on
  int observations_ = 0;
  bool failed_ = false;
  std::string failure_reason_;
  double clock_start_s_ = 0.0;
};

std::string toString(EpisodeStatus status);
/// The summary fields of a result (not the actions), in declaration order.
nlohmann::ordered_json toJson(const EpisodeResult& result);

}  // namespace singulate::decision
