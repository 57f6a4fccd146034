#include "sim/robot/manipulation_config.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::sim {

void ManipulationConfig::load(YamlFields& y) {
  y.read("cartesian_speed", &cartesian_speed);
  y.read("push_speed", &push_speed);
  y.read("joint_speed_fraction", &joint_speed_fraction);
  y.read("waypoint_spacing_m", &waypoint_spacing_m);
  y.read("settle_time_s", &settle_time_s);
  y.read("kinematic_free_moves", &kinematic_free_moves);
  y.read("kinematic_clearance_m", &kinematic_clearance_m);
  y.read("kinematic_rest_speed", &kinematic_rest_speed);
  y.read("kinematic_rest_angular_speed", &kinematic_rest_angular_speed);
  y.read("kinematic_rest_time_s", &kinematic_rest_time_s);
  y.read("gripper_effort_n", &gripper_effort_n);
  y.read("gripper_speed", &gripper_speed);
  y.read("empty_gap_m", &empty_gap_m);
  y.read("lift_height_m", &lift_height_m);
  y.read("approach_height_m", &approach_height_m);
  y.read("push_descent_retries", &push_descent_retries);
  y.read("staging_B", &staging_B);
  y.read("grasp_descent_retries", &grasp_descent_retries);
  y.read("grasp_opening_margin_m", &grasp_opening_margin_m);
  y.read("grasp_retry_shift_m", &grasp_retry_shift_m);
  y.read("grasp_retry_rise_m", &grasp_retry_rise_m);
  y.read("transfer_height_m", &transfer_height_m);
  y.read("transfer_speed", &transfer_speed);
  y.read("push_retry_backoff_m", &push_retry_backoff_m);
  y.read("release_height_m", &release_height_m);
  y.read("release_opening_margin_m", &release_opening_margin_m);
  y.read("arrangement_origin_B", &arrangement_origin_B);
  y.read("arrangement_spacing_m", &arrangement_spacing_m);
  y.read("arrangement_columns", &arrangement_columns);
  y.read("arrangement_rows", &arrangement_rows);
}

void ManipulationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto positive = [&](double v, const char* name) {
    p->check(v > 0, file, path + "." + name, fmt::format("must be positive, got {}", v));
  };
  positive(cartesian_speed, "cartesian_speed");
  positive(push_speed, "push_speed");
  positive(waypoint_spacing_m, "waypoint_spacing_m");
  positive(gripper_effort_n, "gripper_effort_n");
  positive(gripper_speed, "gripper_speed");
  positive(empty_gap_m, "empty_gap_m");
  positive(lift_height_m, "lift_height_m");
  positive(approach_height_m, "approach_height_m");
  positive(push_retry_backoff_m, "push_retry_backoff_m");
  positive(transfer_height_m, "transfer_height_m");
  positive(grasp_retry_shift_m, "grasp_retry_shift_m");
  positive(grasp_opening_margin_m, "grasp_opening_margin_m");
  positive(release_opening_margin_m, "release_opening_margin_m");
  positive(grasp_retry_rise_m, "grasp_retry_rise_m");
  p->check(grasp_descent_retries >= 1 && grasp_descent_retries <= 10, file, path + ".grasp_descent_retries",
           fmt::format("must be in [1, 10], got {}", grasp_descent_retries));
  positive(transfer_speed, "transfer_speed");
  positive(kinematic_clearance_m, "kinematic_clearance_m");
  positive(kinematic_rest_speed, "kinematic_rest_speed");
  positive(kinematic_rest_angular_speed, "kinematic_rest_angular_speed");
  p->check(kinematic_rest_time_s >= 0, file, path + ".kinematic_rest_time_s", "must be non-negative");
  p->check(staging_B.allFinite(), file, path + ".staging_B", "must be finite");
  p->check(push_descent_retries >= 0 && push_descent_retries <= 10, file, path + ".push_descent_retries",
           fmt::format("must be in [0, 10], got {}", push_descent_retries));
  positive(arrangement_spacing_m, "arrangement_spacing_m");
  p->check(joint_speed_fraction > 0 && joint_speed_fraction <= 1, file, path + ".joint_speed_fraction",
           fmt::format("must be in (0, 1], got {}", joint_speed_fraction));
  p->check(settle_time_s >= 0, file, path + ".settle_time_s", "must be non-negative");
  p->check(release_height_m >= 0, file, path + ".release_height_m", "must be non-negative");
  p->check(arrangement_columns >= 1 && arrangement_rows >= 1, file, path + ".arrangement_columns",
           "columns and rows must be at least 1");
}

}  // namespace singulate::sim
