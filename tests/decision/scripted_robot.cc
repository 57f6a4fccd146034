#include "tests/decision/scripted_robot.h"

#include <algorithm>
#include <limits>
#include <string>
#include <numeric>

namespace singulate::testing {

ScriptedRobot::ScriptedRobot(SyntheticScene scene, std::vector<int> groups)
    : scene_(std::move(scene)), groups_(std::move(groups)) {
  if (groups_.empty()) {
    groups_.resize(scene_.boxes.size());
    std::iota(groups_.begin(), groups_.end(), 0);
  }
}

Frame ScriptedRobot::observe() {
  calls.push_back("observe");
  clock_s_ += observe_duration_s;
  return renderScene(scene_);
}

int ScriptedRobot::nearestBox(const Eigen::Vector2d& p_B) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
    const double d = (scene_.boxes[i].X_BO.translation().head<2>() - p_B).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

ActionReport ScriptedRobot::push(const PushPlan& plan) {
  calls.push_back("push");
  clock_s_ += push_duration_s;
  push_directions_B.push_back(plan.direction_B);
  const std::string unreachable = whyUnreachable(plan);
  if (failing_pushes > 0 || !unreachable.empty()) {
    if (unreachable.empty()) --failing_pushes;
    pushed_group.push_back(-1);
    ActionReport failed;
    failed.status = ActionStatus::kFailed;
    failed.reason = unreachable.empty() ? "scripted failure" : unreachable;
    return failed;
  }
  // The box the push runs into: nearest to the point a little ahead of the start.
  const Eigen::Vector3d ahead_B = plan.start_B + plan.direction_B * (plan.length_m + 0.02);
  const int hit = nearestBox(ahead_B.head<2>());
  if (hit < 0 || push_scale == 0.0) {
    pushed_group.push_back(-1);
    return {};
  }
  const int group = groups_[static_cast<std::size_t>(hit)];
  pushed_group.push_back(group);
  const Eigen::Vector2d d = plan.direction_B.head<2>().normalized() * plan.length_m * push_scale;
  const int n = ++group_pushes_[group];
  auto split = split_at_push.find(group);
  if (split != split_at_push.end() && split->second == n) {
    // The group comes apart: the hit box moves with the push, every other box of the
    // group slides 8 cm away from it, and each becomes its own group.
    const Eigen::Vector2d c = scene_.boxes[static_cast<std::size_t>(hit)].X_BO.translation().head<2>();
    for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
      if (groups_[i] != group) continue;
      if (static_cast<int>(i) == hit) {
        scene_.boxes[i] = movedBox(scene_.boxes[i], d.x(), d.y(), 0.0);
      } else {
        const Eigen::Vector2d away = (scene_.boxes[i].X_BO.translation().head<2>() - c).normalized() * 0.08;
        scene_.boxes[i] = movedBox(scene_.boxes[i], away.x(), away.y(), 0.0);
      }
      groups_[i] = next_group_++;
    }
    return {};
  }
  for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
    if (groups_[i] == group) scene_.boxes[i] = movedBox(scene_.boxes[i], d.x(), d.y(), 0.0);
  }
  return {};
}

GraspReport ScriptedRobot::grasp(const GraspPlan& plan) {
  calls.push_back("grasp");
  clock_s_ += grasp_duration_s;
  GraspReport report;
  bool succeed = true;
  if (!grasp_succeeds.empty()) {
    succeed = grasp_succeeds.front();
    grasp_succeeds.pop_front();
  }
  const int hit = nearestBox(plan.grasp_B.head<2>());
  if (const std::string why = whyUnreachable(plan); !why.empty()) {
    items_per_grasp.push_back(0);
    report.status = ActionStatus::kFailed;
    report.reason = why;
    return report;
  }
  if (!succeed || hit < 0) {
    items_per_grasp.push_back(0);
    if (hit >= 0 && !empty_grasp_shift_B.isZero()) {
      const int group = groups_[static_cast<std::size_t>(hit)];
      for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
        if (groups_[i] == group)
          scene_.boxes[i] = movedBox(scene_.boxes[i], empty_grasp_shift_B.x(), empty_grasp_shift_B.y(), 0.0);
      }
    }
    return report;
  }
  // Lift the whole group of the box under the gripper.
  const int group = groups_[static_cast<std::size_t>(hit)];
  SyntheticScene kept = scene_;
  kept.boxes.clear();
  std::vector<int> kept_groups;
  int lifted = 0;
  held_.clear();
  held_group_ = group;
  for (std::size_t i = 0; i < scene_.boxes.size(); ++i) {
    if (groups_[i] == group) {
      ++lifted;
      held_.push_back(scene_.boxes[i]);
    } else {
      kept.boxes.push_back(scene_.boxes[i]);
      kept_groups.push_back(groups_[i]);
    }
  }
  scene_ = std::move(kept);
  groups_ = std::move(kept_groups);
  holding_ = lifted;
  items_per_grasp.push_back(lifted);
  report.holding = true;
  report.fingertip_gap_m = 0.04;
  return report;
}

std::string ScriptedRobot::whyUnreachable(const PushPlan& plan) const {
  const Eigen::Vector3d end = plan.start_B + (plan.approach_m + plan.length_m) * plan.direction_B;
  const double x = std::max(plan.start_B.x(), end.x());
  return x > max_reach_x_m ? "push beyond the scripted reach at x = " + std::to_string(x) : std::string();
}

std::string ScriptedRobot::whyUnreachable(const GraspPlan& plan) const {
  return plan.grasp_B.x() > max_reach_x_m ? "grasp beyond the scripted reach at x = " + std::to_string(plan.grasp_B.x())
                                           : std::string();
}

PlaceReport ScriptedRobot::place() {
  calls.push_back("place");
  clock_s_ += place_duration_s;
  holding_ = 0;
  PlaceReport report;
  if (!slips_before_place.empty()) {
    report.delivered = !slips_before_place.front();
    slips_before_place.pop_front();
  }
  if (!report.delivered) {
    // The held boxes fall back where they were picked from.
    for (const SyntheticBox& b : held_) {
      scene_.boxes.push_back(b);
      groups_.push_back(held_group_);
    }
  }
  held_.clear();
  return report;
}

}  // namespace singulate::testing
