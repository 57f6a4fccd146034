#pragma once
// Ground truth of a running episode, for metrics and the episode log only (never
// for decisions). Two pieces that the episode runner wires around PileInteraction:
//
// - GroundTruthRobot decorates the robot interface: it forwards every call to the
//   simulated PR2, records which items the gripper lifted right after grasp()
//   returns (PileInteraction places them before the episode observer hears about
//   the grasp), and adds up the wall time spent inside robot calls.
// - GroundTruthObserver hears the loop's callbacks: it remembers each observation's
//   label image and units, the true item ids of every action's target, and labels
//   every executed grasp with Table I (metrics::labelGrasp).
//
// Frames: base frame B, metres, as in the world.

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "decision/pile_interaction.h"
#include "metrics/grasp_outcome.h"
#include "perception/unit_matching.h"
#include "robot/robot_interface.h"
#include "sim/world/oracle.h"
#include "sim/world/world.h"

namespace singulate::sim {

/// Wall time of an episode by where it went, seconds. "physics" is the robot's
/// push, grasp and place motions; "observe" is the arm retract before each frame
/// plus the Kinect render; "perception" is segmentation and push evaluation;
/// "planning" is target selection and push/grasp planning; "runner" is this
/// module's own bookkeeping (ground truth, logs, frames on disk); "video" is drawing
/// and encoding the episode's video and contact sheet.
struct EpisodeWallTimes {
  double physics_s = 0.0;
  double observe_s = 0.0;
  double perception_s = 0.0;
  double planning_s = 0.0;
  double runner_s = 0.0;
  double video_s = 0.0;
  double other_s = 0.0;  ///< between the phases above (tiny)
  double total() const { return physics_s + observe_s + perception_s + planning_s + runner_s + video_s + other_s; }
};
nlohmann::ordered_json toJson(const EpisodeWallTimes& times);

/// Splits wall time into EpisodeWallTimes: each mark() charges the time since the last mark.
class WallTimer {
 public:
  WallTimer() : last_(std::chrono::steady_clock::now()) {}
  void mark(double EpisodeWallTimes::*bucket) {
    const auto now = std::chrono::steady_clock::now();
    times_.*bucket += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  const EpisodeWallTimes& times() const { return times_; }

 private:
  std::chrono::steady_clock::time_point last_;
  EpisodeWallTimes times_;
};

/// Forwards to `inner`; records items lifted by the last grasp. All references must
/// outlive the object.
class GroundTruthRobot final : public RobotInterface {
 public:
  GroundTruthRobot(RobotInterface& inner, const World& world, WallTimer& timer);

  /// Item states to compare the next grasp against (set when a grasp is planned).
  void setStatesBeforeGrasp(std::vector<ItemState> before) { before_ = std::move(before); }
  /// Ids of the items the last grasp lifted (oracle itemsLifted right after grasp()).
  const std::vector<int>& lastLifted() const { return lifted_; }

  Frame observe() override;
  ActionReport push(const PushPlan& plan) override;
  GraspReport grasp(const GraspPlan& plan) override;
  PlaceReport place() override;
  double clockSeconds() const override { return inner_.clockSeconds(); }
  double maxGripperOpening() const override { return inner_.maxGripperOpening(); }
  TableReach tableReach() const override { return inner_.tableReach(); }
  std::string whyUnreachable(const PushPlan& plan) const override { return inner_.whyUnreachable(plan); }
  std::string whyUnreachable(const GraspPlan& plan) const override { return inner_.whyUnreachable(plan); }

 private:
  RobotInterface& inner_;
  const World& world_;
  WallTimer& timer_;
  std::vector<ItemState> before_;
  std::vector<int> lifted_;
};

/// What the ground truth says about one action.
struct ActionTruth {
  std::vector<int> target_item_ids;  ///< items whose labels cover the target unit (oracle itemsInPixels)
  /// Item type of each target item (ItemState::type), same order as target_item_ids: the
  /// report attributes a grasp on a single-item unit to its item's type.
  std::vector<std::string> target_item_types;
  std::vector<int> lifted_item_ids;  ///< grasps: items lifted by the gripper
  std::optional<metrics::GraspOutcome> outcome;  ///< executed grasps only
  /// Items whose origin moved at least kMovedThresholdM during the action (placing included).
  std::vector<int> moved_item_ids;
  /// Displacement of the target's true items during the action, metres (same order as target_item_ids).
  std::vector<double> target_item_displacement_m;
  /// Turn of the target's true items during the action (the angle of their relative
  /// rotation), degrees, and how far their up axis tipped, degrees (same order).
  std::vector<double> target_item_rotation_deg;
  std::vector<double> target_item_tilt_deg;
  static constexpr double kMovedThresholdM = 0.003;
  /// Pushes, diagnostics of the stationary test: the unchanged-point fraction
  /// (perception::matchUnits, the loop's own matching config) of every before unit
  /// none of whose true items moved. Below stationary_min_fraction such a unit is
  /// taken for moved although it did not, and the push reads as a topology change.
  std::vector<double> still_unit_unchanged_fraction;
};

class GroundTruthObserver final : public decision::EpisodeObserver {
 public:
  /// Called after each action with its record and truth (the episode log, progress).
  using ActionSink = std::function<void(const decision::ActionRecord&, const ActionTruth&)>;
  /// Called after each observation (saving frames).
  using ObservationSink = std::function<void(int index, const Frame&, const perception::SceneState&)>;

  /// `matching` is the loop's unit matching config, for the stationary-test diagnostics.
  GroundTruthObserver(const World& world, GroundTruthRobot& robot, WallTimer& timer,
                      const perception::UnitMatchingConfig& matching, ActionSink on_action = {},
                      ObservationSink on_observation = {});

  void onObservation(int index, const Frame& frame, const perception::SegmentationResult& segmentation) override;
  void onActionPlanned(const decision::ActionRecord& record) override;
  void onAction(const decision::ActionRecord& record) override;

  /// Label of every executed grasp, in order.
  const std::vector<metrics::GraspOutcome>& grasps() const { return grasps_; }
  /// Truth of every action, in order.
  const std::vector<ActionTruth>& actions() const { return actions_; }
  /// Every final action record, in order (kept so an episode cut short can be summarised).
  const std::vector<decision::ActionRecord>& records() const { return records_; }
  /// Observations seen so far.
  int observations() const { return observations_; }

 private:
  const World& world_;
  GroundTruthRobot& robot_;
  WallTimer& timer_;
  perception::UnitMatchingConfig matching_;
  ActionSink on_action_;
  ObservationSink on_observation_;
  Frame frame_, previous_frame_;             // the last two observations
  perception::SceneState scene_, previous_scene_;  // their units
  ActionTruth pending_;                     // the action being executed
  std::vector<ItemState> before_;           // item states when it was planned
  std::vector<metrics::GraspOutcome> grasps_;
  std::vector<ActionTruth> actions_;
  std::vector<decision::ActionRecord> records_;
  int observations_ = 0;
};

/// JSON of an action's truth: target_item_ids, target_item_types, target_item_count,
/// and for grasps lifted_item_ids and outcome (Table I key).
nlohmann::ordered_json toJson(const ActionTruth& truth);

}  // namespace singulate::sim
