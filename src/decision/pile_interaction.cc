#include "decision/pile_interaction.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <tuple>

#include "perception/push_evaluation.h"
#include "perception/unit_matching.h"
#include "planning/grasp_planner.h"
#include "planning/push_planner.h"

namespace singulate::decision {
namespace {

// The unit of `after` sharing the most pixels with `target` (both scenes from the same
// camera); 0 when none shares any. Used when nothing moved, where ids may be renumbered.
int largestOverlap(const perception::SpatialUnit& target, const perception::SceneState& after) {
  int best = 0;
  std::size_t best_overlap = 0;
  for (const perception::SpatialUnit& u : after.units) {
    std::vector<int> common;
    std::set_intersection(target.pixel_indices.begin(), target.pixel_indices.end(), u.pixel_indices.begin(),
                          u.pixel_indices.end(), std::back_inserter(common));
    if (common.size() > best_overlap) {
      best_overlap = common.size();
      best = u.id;
    }
  }
  return best;
}

// Fills fate fields for "nothing moved": the target is the unit at its old pixels.
void keepByOverlap(const perception::SpatialUnit& target, const perception::SceneState& after, ActionRecord* rec,
                   const std::string& why) {
  const int id = largestOverlap(target, after);
  if (id == 0) {
    rec->target_fate = TargetFate::kVanished;
    rec->fate_reason = why + "; no unit covers the target's pixels any more";
  } else {
    rec->target_fate = TargetFate::kKept;
    rec->target_after_id = id;
    rec->fate_reason = why + "; the target is the unit at its old pixels";
  }
}

}  // namespace

PileInteraction::PileInteraction(const InteractionConfig& config, const Strategy& strategy,
                                 const perception::LikelihoodModel& model, RobotInterface& robot, RandomGenerator& rng,
                                 EpisodeObserver* observer)
    : config_(config),
      strategy_(strategy),
      model_(model),
      robot_(robot),
      rng_(rng),
      observer_(observer),
      failed_spots_(config.failed_spot_radius_m) {
  Problems problems;
  config_.validate(&problems, "<interaction config>");
  problems.throwIfAny();
}

bool PileInteraction::observe(Frame* frame, perception::SegmentationResult* segmentation) {
  *frame = robot_.observe();
  *segmentation = perception::segmentScene(*frame, config_.perception.segmentation, rng_);
  const int index = observations_++;
  if (observer_) observer_->onObservation(index, *frame, *segmentation);
  if (segmentation->status != perception::SegmentationStatus::kOk) {
    failed_ = true;
    failure_reason_ =
        fmt::format("observation {}: {}: {}", index, perception::toString(segmentation->status), segmentation->reason);
    return false;
  }
  return true;
}

bool PileInteraction::getCurrentState() {
  perception::SegmentationResult segmentation;
  if (!observe(&frame_, &segmentation)) return false;
  scene_ = std::move(segmentation.scene);
  crowding_.clear();
  return true;
}

bool PileInteraction::taskIncomplete() const {
  // The arrangement task ends when no spatial unit remains on the table (Sec. IV);
  // the action cap, a perception failure and units the robot cannot act on end it early.
  return !failed_ && unitsInView() > 0 && history_.numActions() < config_.max_actions && !onlyAbandonedUnitsRemain();
}

bool PileInteraction::isRecoverableEdgeUnit(const perception::SpatialUnit& u) const {
  if (!u.cut_by_workspace || config_.edge_unit_min_inside_m < 0) return false;
  const Eigen::Array2d c = u.centroid_B.head<2>().array();
  const double inside = std::min((c - scene_.workspace_min_B.array()).minCoeff(),
                                 (scene_.workspace_max_B.array() - c).minCoeff());
  return inside >= config_.edge_unit_min_inside_m;
}

std::vector<const perception::SpatialUnit*> PileInteraction::actionableUnits() const {
  std::vector<const perception::SpatialUnit*> units;
  for (const perception::SpatialUnit& u : scene_.units) {
    if (!u.cut_by_workspace || isRecoverableEdgeUnit(u)) units.push_back(&u);
  }
  return units;
}

const FailedSpots::Spot* PileInteraction::failedSpotOf(const perception::SpatialUnit& u) const {
  return failed_spots_.at(u.centroid_B);
}

bool PileInteraction::onlyAbandonedUnitsRemain() const {
  const std::vector<const perception::SpatialUnit*> units = actionableUnits();
  if (units.empty()) return false;
  for (const perception::SpatialUnit* u : units) {
    const FailedSpots::Spot* spot = failedSpotOf(*u);
    if (!spot || spot->times_given_up < config_.max_give_ups_at_spot) return false;
  }
  return true;
}

std::string PileInteraction::whyAbandoned() const {
  std::string out;
  std::vector<const FailedSpots::Spot*> listed;
  for (const perception::SpatialUnit* u : actionableUnits()) {
    const FailedSpots::Spot* spot = failedSpotOf(*u);
    if (!spot || std::find(listed.begin(), listed.end(), spot) != listed.end()) continue;
    listed.push_back(spot);
    out += fmt::format("{}at ({:.3f}, {:.3f}) m, given up on {} times: {}", out.empty() ? "" : "; ",
                       spot->centroid_B.x(), spot->centroid_B.y(), spot->times_given_up, spot->why);
  }
  return out;
}

PileInteraction::Crowding PileInteraction::crowding(const perception::SpatialUnit& u) const {
  if (!config_.defer_boxed_in_units || !strategy_.continuesTesting() || u.cut_by_workspace) return Crowding::kRoomy;
  const std::size_t i = static_cast<std::size_t>(u.id);
  if (crowding_.size() <= i) crowding_.resize(i + 1);
  if (!crowding_[i]) {
    const planning::PushRoom room = planning::pushRoom(scene_, u.id, config_.push);
    if (room.clear_starts == 0 &&
        !planning::planGrasp(scene_, u.id, config_.grasp, robot_.maxGripperOpening()).why_not_clear.empty()) {
      crowding_[i] = Crowding::kBoxedIn;
    } else if (room.clear_starts > 0 && room.most_room_ahead_m < config_.min_room_ahead_m) {
      crowding_[i] = Crowding::kCramped;
    } else {
      crowding_[i] = Crowding::kRoomy;
    }
  }
  return *crowding_[i];
}

bool PileInteraction::continueTestingLastTarget() const {
  const TargetState& t = history_.target;
  const std::vector<const perception::SpatialUnit*> units = actionableUnits();
  const auto target = std::find_if(units.begin(), units.end(),
                                   [&](const perception::SpatialUnit* u) { return u->id == t.unit_id; });
  if (!strategy_.continuesTesting() || t.unit_id == 0 || (t.pushes_on_target > config_.max_pushes_per_target &&
                                                            !atPushCapGrasp(t)) ||
      drop_target_ || target == units.end()) {
    return false;
  }
  // A target boxed in or cramped by its neighbours waits for them, unless it is to be grasped now.
  return strategy_.confidentOfSingulation(t) || crowding(**target) == Crowding::kRoomy ||
         highestUtilityTarget() == t.unit_id;
}

int PileInteraction::highestUtilityTarget() const {
  // The smallest unit by footprint area is the likeliest single item. Cramped units (no
  // push with room ahead) and, after them, boxed-in ones (no clear push start) wait for
  // their neighbours; units cut by the workspace's edge (pushed back in first) come after
  // the fully seen ones; and units at spots given up on after all others, the least given
  // up on first, so each gets its turn.
  const auto key = [&](const perception::SpatialUnit& u) {
    const FailedSpots::Spot* spot = failedSpotOf(u);
    return std::make_tuple(spot ? spot->times_given_up : 0, crowding(u), u.cut_by_workspace, u.footprint_area_m2,
                           u.size(), u.id);
  };
  const perception::SpatialUnit* best = nullptr;
  for (const perception::SpatialUnit* u : actionableUnits()) {
    if (!best || key(*u) < key(*best)) best = u;
  }
  return best ? best->id : 0;
}

int PileInteraction::selectTarget() {
  if (continueTestingLastTarget()) {
    selection_ = "continue";
    return history_.target.unit_id;
  }
  // Say why the last target, if any, is dropped.
  if (history_.target.unit_id != 0) {
    if (!strategy_.continuesTesting()) {
      history_.reset_reason = "the strategy always selects the smallest unit";
    } else if (drop_target_) {
      history_.reset_reason = fmt::format("{} actions in a row at this spot failed or changed nothing",
                                          config_.max_failed_actions_at_spot);
    } else if (history_.target.pushes_on_target > config_.max_pushes_per_target) {
      history_.reset_reason = fmt::format("more than {} pushes on the target", config_.max_pushes_per_target);
    } else if (const perception::SpatialUnit* t = scene_.find(history_.target.unit_id);
               t && crowding(*t) != Crowding::kRoomy) {
      history_.reset_reason = crowding(*t) == Crowding::kBoxedIn
                                  ? "boxed in (no clear push start): another unit first"
                                  : "cramped (every push would shove a neighbour): another unit first";
    } else {
      history_.reset_reason = "the target is not in the scene";
    }
  }
  // A new target: fresh counters and evidence.
  drop_target_ = false;
  history_.target = TargetState{};
  history_.target.unit_id = highestUtilityTarget();
  forgetTargetHistory();
  selection_ = "highest_utility";
  return history_.target.unit_id;
}

bool PileInteraction::atPushCapGrasp(const TargetState& t) const {
  return config_.grasp_at_push_cap && strategy_.decidesOnEvidence() && t.grasps_on_target == 0 &&
         t.pushes_on_target > config_.max_pushes_per_target;
}

ActionKind PileInteraction::selectAction() const {
  const TargetState& t = history_.target;
  return strategy_.confidentOfSingulation(t) || atPushCapGrasp(t) ? ActionKind::kGrasp : ActionKind::kPush;
}

bool PileInteraction::evaluateAction(int target_id, ActionKind action) {
  const perception::SpatialUnit& target = perception::requireUnit(scene_, target_id);
  ActionRecord rec;
  rec.step = history_.numActions();
  rec.kind = action;
  rec.selection = selection_;
  rec.reason = action == ActionKind::kGrasp ? "confident" : "testing";
  if (action == ActionKind::kGrasp && atPushCapGrasp(history_.target) &&
      !strategy_.confidentOfSingulation(history_.target)) {
    rec.reason = fmt::format("more than {} pushes, none splitting it: grasping once", config_.max_pushes_per_target);
  }
  rec.target_unit_id = target_id;
  rec.target_points = target.size();
  rec.target_footprint_area_m2 = target.footprint_area_m2;
  rec.target_centroid_B = target.centroid_B;
  rec.observation_before = observations_ - 1;

  // A unit cut by the workspace's edge is only pushed back inward, whatever the strategy:
  // neither a grasp nor a test is planned on a partly seen unit. With no inward push the
  // spot is given up on for good.
  if (target.cut_by_workspace) {
    std::vector<Eigen::Vector3d> failed_here;
    for (const auto& [centroid_B, direction_B] : failed_inward_pushes_) {
      if (failed_spots_.sameSpot(centroid_B, target.centroid_B)) {
        failed_here.push_back(direction_B);
      }
    }
    planning::PushPlanResult plan = planning::planInwardPush(scene_, target_id, config_.push, failed_here, &robot_);
    if (plan.status != planning::PlanStatus::kOk) {
      leaveForGood(target, "cut by the workspace's edge and no inward push: " + plan.reason);
      return true;
    }
    rec.kind = ActionKind::kPush;
    rec.inward_push = true;
    rec.reason = "cut by the workspace's edge; pushing it back in";
    rec.push_plan = plan.plan;
  }
  // Plan the push; with no feasible push there is nothing left to test with, so the
  // complete action is tried instead (it perturbs the unit too, as in grasp-only).
  if (action == ActionKind::kPush && !rec.inward_push) {
    planning::PushPlanResult plan = planning::planPush(scene_, target_id, pushConfig(), avoid_directions_B_, &robot_);
    if (plan.status == planning::PlanStatus::kOk) {
      rec.push_plan = plan.plan;
    } else {
      rec.kind = ActionKind::kGrasp;
      rec.reason = "no feasible push (" + plan.reason + "), grasping instead";
    }
  }
  // A confident grasp with no clear plan: push the unit away from its neighbours first.
  if (action == ActionKind::kGrasp && !rec.inward_push) {
    rec.grasp_plan = planning::planGrasp(scene_, target_id, config_.grasp, robot_.maxGripperOpening(), &robot_);
    if (!rec.grasp_plan->why_not_clear.empty() && strategy_.continuesTesting() &&
        history_.target.freeing_pushes < config_.max_freeing_pushes &&
        history_.target.pushes_on_target < config_.max_pushes_per_target) {
      planning::PushPlanResult plan = planning::planPush(scene_, target_id, pushConfig(), avoid_directions_B_, &robot_);
      if (plan.status == planning::PlanStatus::kOk) {
        rec.kind = ActionKind::kPush;
        rec.freeing_push = true;
        rec.reason = "the grasp is not clear (" + rec.grasp_plan->why_not_clear + "); pushing to free the unit";
        rec.push_plan = plan.plan;
        rec.grasp_plan.reset();
      }
    }
  }

  // A grasp the arm cannot reach is not sent: the kinematics do not change between tries, so
  // every try would fail until the futile-action rule gave the spot up; it is given up now.
  if (rec.kind == ActionKind::kGrasp) {
    if (!rec.grasp_plan) {
      rec.grasp_plan = planning::planGrasp(scene_, target_id, config_.grasp, robot_.maxGripperOpening(), &robot_);
    }
    if (!rec.grasp_plan->why_unreachable.empty()) {
      leaveForGood(target, "out of the arm's reach: " + rec.grasp_plan->why_unreachable);
      return true;
    }
  }

  Frame frame_after;
  perception::SegmentationResult after;
  if (rec.kind == ActionKind::kPush) {
    // Push, look again, and evaluate the push on the two frames.
    if (observer_) observer_->onActionPlanned(rec);
    rec.robot_report = robot_.push(*rec.push_plan);
    const bool ok = observe(&frame_after, &after);
    rec.observation_after = observations_ - 1;
    if (!ok) {
      rec.target_fate = TargetFate::kVanished;
      rec.fate_reason = failure_reason_;
      updateState(std::move(rec), std::move(frame_after), std::move(after.scene));
      return false;
    }
    if (rec.inward_push) {
      matchAfterUntestedAction(target, frame_after, after.scene, "inward push", &rec);
      updateState(std::move(rec), std::move(frame_after), std::move(after.scene));
      return true;
    }
    rec.push_evaluation =
        perception::evaluatePush(frame_, scene_, frame_after, after.scene, target_id,
                                 config_.perception.push_evaluation, model_, rng_, rec.push_plan->expectedShift_B());
    const perception::PushEvaluation& e = *rec.push_evaluation;
    rec.push_ratio = e.likelihood_ratio;
    switch (e.outcome) {
      case perception::PushOutcome::kTopologyChange:
        rec.target_fate = TargetFate::kTopologyChange;
        rec.fate_reason = e.topology_reason.empty() ? e.reason : e.topology_reason;
        break;
      case perception::PushOutcome::kEvaluated:
      case perception::PushOutcome::kNoTransform:
        rec.target_fate = TargetFate::kKept;
        rec.target_after_id = e.target_after_id;
        rec.fate_reason = e.reason;
        break;
      case perception::PushOutcome::kNoMotion:
        keepByOverlap(target, after.scene, &rec, "the push moved nothing");
        rec.moved_nothing = rec.robot_report.status == ActionStatus::kDone;
        break;
    }
  } else {
    // Grasp; whatever the hand holds is counted and placed in the arrangement area.
    if (observer_) observer_->onActionPlanned(rec);
    const GraspReport report = robot_.grasp(*rec.grasp_plan);
    rec.grasp_report = report;
    rec.robot_report = report;
    if (report.holding) rec.place_report = robot_.place();
    // Counted once delivered: an item that slipped out on the way is back on the table.
    rec.counted = report.holding && rec.place_report->delivered;
    const bool ok = observe(&frame_after, &after);
    rec.observation_after = observations_ - 1;
    if (!ok) {
      rec.target_fate = rec.counted ? TargetFate::kRemoved : TargetFate::kVanished;
      rec.fate_reason = failure_reason_;
      updateState(std::move(rec), std::move(frame_after), std::move(after.scene));
      return false;
    }
    if (rec.counted) {
      rec.target_fate = TargetFate::kRemoved;
      rec.fate_reason = "grasped and counted";
    } else {
      // An empty grasp may still have disturbed the pile: match the target as after a push.
      matchAfterUntestedAction(target, frame_after, after.scene, "empty grasp", &rec);
    }
  }
  updateState(std::move(rec), std::move(frame_after), std::move(after.scene));
  return true;
}

void PileInteraction::matchAfterUntestedAction(const perception::SpatialUnit& target, const Frame& frame_after,
                                               const perception::SceneState& scene_after, const std::string& what,
                                               ActionRecord* rec) const {
  // After a push the target is looked for where the push was to leave it; a grasp has no such place.
  const Eigen::Vector2d expected_shift_B =
      rec->kind == ActionKind::kPush && rec->push_plan ? rec->push_plan->expectedShift_B() : Eigen::Vector2d::Zero();
  const perception::UnitMatchResult m =
      perception::matchUnits(frame_, scene_, frame_after, scene_after, target.id,
                             config_.perception.push_evaluation.matching, expected_shift_B);
  switch (m.outcome) {
    case perception::MatchOutcome::kTopologyChange:
      rec->target_fate = TargetFate::kTopologyChange;
      rec->fate_reason = what + "; " + m.reason;
      break;
    case perception::MatchOutcome::kSingleMoved:
      rec->target_fate = TargetFate::kKept;
      rec->target_after_id = m.target_after_id;
      rec->fate_reason = what + "; " + m.reason;
      break;
    case perception::MatchOutcome::kNoMotion:
      keepByOverlap(target, scene_after, rec, what + " moved nothing");
      rec->moved_nothing = rec->robot_report.status == ActionStatus::kDone;
      break;
  }
}

void PileInteraction::leaveForGood(const perception::SpatialUnit& target, std::string why) {
  spdlog::info("unit {} at ({:.3f}, {:.3f}) m left alone: {}", target.id, target.centroid_B.x(), target.centroid_B.y(),
               why);
  history_.reset_reason = why;
  failed_spots_.giveUp(target.centroid_B, config_.max_give_ups_at_spot, std::move(why));
  history_.target = TargetState{};
  forgetTargetHistory();
}

void PileInteraction::forgetTargetHistory() {
  accumulator_.reset();
  avoid_directions_B_.clear();
  upper_part_moved_as_one_ = false;
}

planning::PushPlannerConfig PileInteraction::pushConfig() const {
  planning::PushPlannerConfig push = config_.push;
  if (upper_part_moved_as_one_) push.upper_part_min_step_m = 0.0;
  return push;
}

void PileInteraction::updateState(ActionRecord rec, Frame frame_after, perception::SceneState scene_after) {
  TargetState& t = history_.target;
  // Counters and evidence of the target.
  if (rec.kind == ActionKind::kPush) {
    ++t.pushes_on_target;
    ++t.pushes_since_last_grasp;
    t.freeing_pushes += rec.freeing_push;
    if (rec.push_evaluation) {
      perception::accumulate(*rec.push_evaluation, &accumulator_);
      if (rec.push_evaluation->likelihood_ratio) ++t.evaluated_pushes;
      if (rec.push_plan->upper_part && rec.push_evaluation->likelihood_ratio.value_or(0.0) > 1.0) {
        upper_part_moved_as_one_ = true;
      }
    }
    // Steer the next push on this target (or spot, for an inward push) away from a direction that did nothing.
    if (rec.robot_report.status == ActionStatus::kFailed || rec.moved_nothing) {
      avoid_directions_B_.push_back(rec.push_plan->direction_B);
      if (rec.inward_push) failed_inward_pushes_.emplace_back(rec.target_centroid_B, rec.push_plan->direction_B);
    }
  } else {
    ++t.grasps_on_target;
    t.pushes_since_last_grasp = 0;
  }
  t.last_action = rec.kind;

  // Give up on a spot where the robot keeps failing (out of reach, say) or keeps changing
  // nothing (the same empty grasp on a wedged box), whatever the target.
  if (rec.robot_report.status == ActionStatus::kFailed || rec.moved_nothing) {
    const bool same_spot =
        failed_in_a_row_ > 0 && failed_spots_.sameSpot(rec.target_centroid_B, last_failed_centroid_B_);
    failed_in_a_row_ = same_spot ? failed_in_a_row_ + 1 : 1;
    last_failed_centroid_B_ = rec.target_centroid_B;
    if (failed_in_a_row_ >= config_.max_failed_actions_at_spot) {
      failed_spots_.giveUp(rec.target_centroid_B, 1,
                           fmt::format("{} futile actions in a row", config_.max_failed_actions_at_spot));
      failed_in_a_row_ = 0;
      drop_target_ = true;
    }
  } else {
    failed_in_a_row_ = 0;
  }
  t.log_ratio = accumulator_.logRatio();
  t.ratio = std::exp(t.log_ratio);

  // The target is followed into the new scene, or reset. A unit pushed back in from the
  // workspace's edge is chosen afresh: it was not tested.
  if (rec.target_fate == TargetFate::kKept && !rec.inward_push) {
    t.unit_id = rec.target_after_id;
    history_.reset_reason.clear();
  } else {
    history_.reset_reason =
        rec.inward_push ? "pushed back in from the workspace's edge" : toString(rec.target_fate) + ": " + rec.fate_reason;
    t = TargetState{};
    forgetTargetHistory();
  }
  rec.target_after = t;
  rec.robot_clock_s = robot_.clockSeconds() - clock_start_s_;

  // The new scene state replaces the old one.
  frame_ = std::move(frame_after);
  scene_ = std::move(scene_after);
  crowding_.clear();
  history_.records.push_back(std::move(rec));
  if (observer_) observer_->onAction(history_.records.back());
}

EpisodeResult PileInteraction::run() {
  clock_start_s_ = robot_.clockSeconds();
  // Fig. 3: initial state, then target, action, evaluation, update until done.
  if (getCurrentState()) {
    while (taskIncomplete()) {
      const int target = selectTarget();
      const ActionKind action = selectAction();
      if (!evaluateAction(target, action)) break;
    }
  }

  EpisodeResult r;
  r.actions = history_.records;
  for (const ActionRecord& a : r.actions) {
    const bool done = a.robot_report.status == ActionStatus::kDone;
    if (!done) ++r.failed_actions;
    if (a.kind == ActionKind::kPush && done) ++r.pushes;
    if (a.kind == ActionKind::kGrasp && done) ++r.grasp_attempts;
    if (a.counted) ++r.items_counted;
  }
  r.observations = observations_;
  r.units_remaining = unitsInView();
  r.units_cut_by_workspace = static_cast<int>(scene_.units.size()) - r.units_remaining;
  r.robot_clock_s = robot_.clockSeconds() - clock_start_s_;
  r.perception_time_s = observations_ * config_.perception_time_per_observation_s;
  r.robot_time_s = r.robot_clock_s + r.perception_time_s;
  if (failed_) {
    r.status = EpisodeStatus::kFailed;
    r.reason = failure_reason_;
  } else if (r.units_remaining == 0) {
    r.status = EpisodeStatus::kComplete;
    r.reason = fmt::format("no spatial units remain after {} actions", r.actions.size());
    if (r.units_cut_by_workspace > 0) {
      r.reason += fmt::format(" ({} cut by the edge of the camera's workspace left alone)", r.units_cut_by_workspace);
    }
  } else if (onlyAbandonedUnitsRemain()) {
    r.status = EpisodeStatus::kIncomplete;
    r.reason = fmt::format("the robot could not act on the {} units left on the table ({})", r.units_remaining,
                           whyAbandoned());
  } else {
    r.status = EpisodeStatus::kIncomplete;
    r.reason =
        fmt::format("action cap of {} reached with {} units on the table", config_.max_actions, r.units_remaining);
  }
  return r;
}

std::string toString(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kComplete:
      return "complete";
    case EpisodeStatus::kIncomplete:
      return "incomplete";
    case EpisodeStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

nlohmann::ordered_json toJson(const EpisodeResult& r) {
  nlohmann::ordered_json j;
  j["status"] = toString(r.status);
  j["reason"] = r.reason;
  j["actions"] = r.actions.size();
  j["items_counted"] = r.items_counted;
  j["pushes"] = r.pushes;
  j["grasp_attempts"] = r.grasp_attempts;
  j["failed_actions"] = r.failed_actions;
  j["observations"] = r.observations;
  j["units_remaining"] = r.units_remaining;
  j["units_cut_by_workspace"] = r.units_cut_by_workspace;
  j["robot_clock_s"] = r.robot_clock_s;
  j["perception_time_s"] = r.perception_time_s;
  j["robot_time_s"] = r.robot_time_s;
  return j;
}

}  // namespace singulate::decision
