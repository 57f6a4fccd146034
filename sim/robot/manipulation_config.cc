#include "sim/robot/manipulation_config.h"

#include <fmt/format.h>

#include <numbers>

#include "common/yaml_fields.h"

namespace singulate::sim {

void ManipulationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  // Each range bounds the work of a motion: speeds and the waypoint spacing set the physics
  // steps and IK solves per metre, heights and settle times the metres and seconds moved.
  ProblemScope scope(p, file, path);
  auto range = [&](double v, double lo, double hi, const char* name, const char* unit) {
    scope.checkRange(v, lo, hi, name, unit);
  };
  range(cartesian_speed, 0.01, 0.5, "cartesian_speed", "m/s");
  range(push_speed, 0.01, 0.5, "push_speed", "m/s");
  range(transfer_speed, 0.02, 1.0, "transfer_speed", "m/s");
  range(joint_speed_fraction, 0.05, 1, "joint_speed_fraction", "");
  range(waypoint_spacing_m, 0.001, 0.05, "waypoint_spacing_m", "m");
  range(settle_time_s, 0, 2, "settle_time_s", "s");
  range(kinematic_clearance_m, 0.005, 0.2, "kinematic_clearance_m", "m");
  range(kinematic_rest_speed, 1e-5, 0.1, "kinematic_rest_speed", "m/s");
  range(kinematic_rest_angular_speed, 1e-4, 1, "kinematic_rest_angular_speed", "rad/s");
  range(kinematic_rest_time_s, 0, 10, "kinematic_rest_time_s", "s");
  range(gripper_effort_n, 0.5, 100, "gripper_effort_n", "N");
  range(gripper_speed, 0.005, 0.2, "gripper_speed", "m/s");
  range(empty_gap_m, 0.001, 0.02, "empty_gap_m", "m");
  range(lift_height_m, 0.01, 0.5, "lift_height_m", "m");
  range(approach_height_m, 0.01, 0.5, "approach_height_m", "m");
  range(transfer_height_m, 0.01, 0.5, "transfer_height_m", "m");
  range(push_retry_backoff_m, 0.001, 0.1, "push_retry_backoff_m", "m");
  range(grasp_retry_shift_m, 0.001, 0.1, "grasp_retry_shift_m", "m");
  range(grasp_retry_rise_m, 0.001, 0.1, "grasp_retry_rise_m", "m");
  range(grasp_opening_margin_m, 0.001, 0.09, "grasp_opening_margin_m", "m");
  range(release_opening_margin_m, 0.001, 0.09, "release_opening_margin_m", "m");
  range(set_down_lowest_tool_height_m, 0.005, 0.1, "set_down_lowest_tool_height_m", "m");
  range(set_down_max_rise_m, 0.005, 0.3, "set_down_max_rise_m", "m");
  range(release_ease_effort_n, 0, 100, "release_ease_effort_n", "N");
  range(release_ease_time_s, 0, 5, "release_ease_time_s", "s");
  range(arrangement_spacing_m, 0.02, 0.3, "arrangement_spacing_m", "m");
  scope.checkRange(grasp_descent_retries, 1, 10, "grasp_descent_retries");
  scope.checkRange(push_descent_retries, 0, 10, "push_descent_retries");
  scope.checkRange(arrangement_columns, 1, 10, "arrangement_columns");
  scope.checkRange(arrangement_rows, 1, 10, "arrangement_rows");
  scope.check(staging_B.allFinite() && staging_B.cwiseAbs().maxCoeff() <= 2, "staging_B",
              "must be within 2 m of the robot base on every axis");
  scope.check(arrangement_origin_B.allFinite() && arrangement_origin_B.cwiseAbs().maxCoeff() <= 2,
              "arrangement_origin_B", "must be within 2 m of the robot base on every axis");
  // The defaults name every joint of the right arm, so a name they lack is a typo.
  const std::map<std::string, double> arm_joints = ManipulationConfig{}.retract_joints;
  std::string known;
  for (const auto& [name, value] : arm_joints) known += (known.empty() ? "" : ", ") + name;
  for (const auto& [name, q] : retract_joints) {
    const std::string field = scope.field("retract_joints." + name);
    if (p->check(arm_joints.count(name) > 0, file, field, "is not a joint of the right arm (" + known + ")")) {
      p->checkRange(q, -2 * std::numbers::pi, 2 * std::numbers::pi, file, field, "rad");
    }
  }
}

}  // namespace singulate::sim
