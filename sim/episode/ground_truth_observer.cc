#include "sim/episode/ground_truth_observer.h"

#include <algorithm>
#include <cmath>

namespace singulate::sim {

nlohmann::ordered_json toJson(const EpisodeWallTimes& t) {
  nlohmann::ordered_json j;
  j["physics_s"] = t.physics_s;
  j["observe_s"] = t.observe_s;
  j["perception_s"] = t.perception_s;
  j["planning_s"] = t.planning_s;
  j["runner_s"] = t.runner_s;
  j["video_s"] = t.video_s;
  j["other_s"] = t.other_s;
  j["total_s"] = t.total();
  return j;
}

GroundTruthRobot::GroundTruthRobot(RobotInterface& inner, const World& world, WallTimer& timer)
    : inner_(inner), world_(world), timer_(timer) {}

Frame GroundTruthRobot::observe() {
  timer_.mark(&EpisodeWallTimes::other_s);
  Frame frame = inner_.observe();
  timer_.mark(&EpisodeWallTimes::observe_s);
  return frame;
}

ActionReport GroundTruthRobot::push(const PushPlan& plan) {
  timer_.mark(&EpisodeWallTimes::other_s);
  ActionReport report = inner_.push(plan);
  timer_.mark(&EpisodeWallTimes::physics_s);
  return report;
}

GraspReport GroundTruthRobot::grasp(const GraspPlan& plan) {
  timer_.mark(&EpisodeWallTimes::other_s);
  GraspReport report = inner_.grasp(plan);
  timer_.mark(&EpisodeWallTimes::physics_s);
  // Measured now: the loop places whatever is held before it reports the grasp.
  lifted_ = itemsLifted(world_, before_);
  timer_.mark(&EpisodeWallTimes::runner_s);
  return report;
}

PlaceReport GroundTruthRobot::place() {
  timer_.mark(&EpisodeWallTimes::other_s);
  PlaceReport report = inner_.place();
  timer_.mark(&EpisodeWallTimes::physics_s);
  return report;
}

GroundTruthObserver::GroundTruthObserver(const World& world, GroundTruthRobot& robot, WallTimer& timer,
                                         const perception::UnitMatchingConfig& matching, ActionSink on_action,
                                         ObservationSink on_observation)
    : world_(world),
      robot_(robot),
      timer_(timer),
      matching_(matching),
      on_action_(std::move(on_action)),
      on_observation_(std::move(on_observation)) {}

void GroundTruthObserver::onObservation(int index, const Frame& frame,
                                        const perception::SegmentationResult& segmentation) {
  // Since the frame came back: segmentation.
  timer_.mark(&EpisodeWallTimes::perception_s);
  ++observations_;
  previous_frame_ = std::move(frame_);
  previous_scene_ = std::move(scene_);
  frame_ = frame;  // cv::Mat shares the pixels; the loop never writes into a frame
  scene_ = segmentation.scene;
  if (on_observation_) on_observation_(index, frame, scene_);
  timer_.mark(&EpisodeWallTimes::runner_s);
}

void GroundTruthObserver::onActionPlanned(const decision::ActionRecord& record) {
  // Since the last action was reported: target selection and planning.
  timer_.mark(&EpisodeWallTimes::planning_s);
  pending_ = ActionTruth{};
  // The target's true items, from the labels of the observation it was segmented from.
  if (const perception::SpatialUnit* unit = scene_.find(record.target_unit_id); unit && frame_.hasLabels()) {
    pending_.target_item_ids = itemsInPixels(frame_.labels, unit->pixel_indices);
  }
  before_ = world_.items();
  // Their types, for per-type metrics (labels are item ids, so every id is in the world).
  for (int id : pending_.target_item_ids) pending_.target_item_types.push_back(world_.item(id).type);
  robot_.setStatesBeforeGrasp(before_);
  timer_.mark(&EpisodeWallTimes::runner_s);
}

void GroundTruthObserver::onAction(const decision::ActionRecord& record) {
  // Since the observation after the action: push evaluation or unit matching.
  timer_.mark(&EpisodeWallTimes::perception_s);
  ActionTruth truth = std::move(pending_);
  pending_ = ActionTruth{};
  // Only executed grasps are attempts (Table II counts them the same way).
  if (record.kind == decision::ActionKind::kGrasp) {
    truth.lifted_item_ids = robot_.lastLifted();
    if (record.robot_report.status == ActionStatus::kDone) {
      truth.outcome = metrics::labelGrasp(static_cast<int>(truth.target_item_ids.size()),
                                          static_cast<int>(truth.lifted_item_ids.size()));
      grasps_.push_back(*truth.outcome);
    }
  }
  // Which items the action really moved.
  for (const ItemState& b : before_) {
    const double d = (world_.item(b.id).X_BM.translation() - b.X_BM.translation()).norm();
    if (d >= ActionTruth::kMovedThresholdM) truth.moved_item_ids.push_back(b.id);
    if (std::find(truth.target_item_ids.begin(), truth.target_item_ids.end(), b.id) != truth.target_item_ids.end()) {
      truth.target_item_displacement_m.push_back(std::round(d * 1e5) / 1e5);
      const Eigen::Matrix3d R_rel = world_.item(b.id).X_BM.linear() * b.X_BM.linear().transpose();
      const double turn = Eigen::AngleAxisd(R_rel).angle();
      const double tilt = std::acos(std::clamp((R_rel * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
      truth.target_item_rotation_deg.push_back(std::round(turn * 180.0 / M_PI * 100) / 100);
      truth.target_item_tilt_deg.push_back(std::round(tilt * 180.0 / M_PI * 100) / 100);
    }
  }
  // Pushes: how stationary the units that truly stayed still looked to the perception.
  if (record.kind == decision::ActionKind::kPush && previous_frame_.hasLabels() && frame_.hasLabels() &&
      previous_scene_.find(record.target_unit_id) && record.observation_after == record.observation_before + 1) {
    const perception::UnitMatchResult m =
        perception::matchUnits(previous_frame_, previous_scene_, frame_, scene_, record.target_unit_id, matching_);
    for (const perception::SpatialUnit& u : previous_scene_.units) {
      const std::vector<int> ids = itemsInPixels(previous_frame_.labels, u.pixel_indices);
      const bool still = !ids.empty() && std::none_of(ids.begin(), ids.end(), [&](int id) {
        return std::find(truth.moved_item_ids.begin(), truth.moved_item_ids.end(), id) != truth.moved_item_ids.end();
      });
      const auto index = static_cast<std::size_t>(u.id - 1);
      if (still && index < m.before_unchanged_fraction.size()) {
        truth.still_unit_unchanged_fraction.push_back(std::round(m.before_unchanged_fraction[index] * 1e4) / 1e4);
      }
    }
  }
  actions_.push_back(truth);
  records_.push_back(record);
  if (on_action_) on_action_(record, truth);
  timer_.mark(&EpisodeWallTimes::runner_s);
}

nlohmann::ordered_json toJson(const ActionTruth& truth) {
  nlohmann::ordered_json j;
  j["target_item_ids"] = truth.target_item_ids;
  j["target_item_types"] = truth.target_item_types;
  j["target_item_count"] = truth.target_item_ids.size();
  if (!truth.lifted_item_ids.empty() || truth.outcome) j["lifted_item_ids"] = truth.lifted_item_ids;
  if (truth.outcome) j["outcome"] = metrics::toString(*truth.outcome);
  j["moved_item_ids"] = truth.moved_item_ids;
  j["target_item_displacement_m"] = truth.target_item_displacement_m;
  j["target_item_rotation_deg"] = truth.target_item_rotation_deg;
  j["target_item_tilt_deg"] = truth.target_item_tilt_deg;
  if (!truth.still_unit_unchanged_fraction.empty()) j["still_unit_unchanged_fraction"] = truth.still_unit_unchanged_fraction;
  return j;
}

}  // namespace singulate::sim
