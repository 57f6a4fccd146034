#pragma once
// How the simulated PR2 executes pushes, grasps and placements: speeds, the
// gripper's force limit and empty-hand threshold, the retract pose and the
// arrangement area. Loaded from a scenario's `manipulation` map.

#include <Eigen/Core>
#include <map>
#include <string>

#include "common/error.h"

namespace singulate::sim {

struct ManipulationConfig {
  double cartesian_speed = 0.08;         ///< m/s along straight-line motions (descents, pushes)
  /// m/s while pushing. Still quasi-static: at 8 cm/s an item sliding on the table (friction
  /// >= 0.5) stops within 1 mm of where the fingers stop. Pushing slower costs wall time and
  /// gives no better pushes.
  double push_speed = 0.08;
  double joint_speed_fraction = 0.5;     ///< of each joint's URDF velocity limit for joint-space moves
  double waypoint_spacing_m = 0.004;     ///< Cartesian path resolution (IK per waypoint; 1 cm lost the path near the reach)
  double settle_time_s = 0.15;           ///< wait after each motion for the motors to converge
  /// Every arm step is made kinematically while every item is at rest and the arm's links are
  /// more than kinematic_clearance_m from every item and the table: the arm follows its
  /// commanded path exactly and the clock advances without a physics step, since stepping
  /// would move nothing but the arm (a guarded move has nothing to touch). Pushes, anything
  /// near or holding an item, and any step while an item moves are simulated. Robot time is
  /// unchanged; wall time is not. The clearance is several steps' travel of the hand.
  /// "At rest" must be strict: looser thresholds (say 1 cm/s, 0.1 rad/s and 0.2 s) freeze items
  /// that are still settling, which changes where the next push moves them and makes the
  /// strategies need more pushes per counted item.
  bool kinematic_free_moves = true;
  double kinematic_clearance_m = 0.02;
  double kinematic_rest_speed = 0.001;         ///< m/s: an item slower than this is at rest...
  double kinematic_rest_angular_speed = 0.01;  ///< rad/s: ...and slower than this...
  double kinematic_rest_time_s = 1.0;          ///< ...and below the sleeping speeds this long
  /// Closing force limit of each finger while grasping, N. At 20 N the 1.1-1.2 cm flat
  /// toiletry items are squeezed into the table and slip out; at 8 N they hold.
  /// 8 N x 2 fingers x friction 0.64 still holds 1 kg.
  double gripper_effort_n = 8.0;
  double gripper_speed = 0.05;           ///< m/s per finger
  double empty_gap_m = 0.004;            ///< fingertip gap below which the hand is empty (items are >= 1 cm)
  double lift_height_m = 0.12;           ///< lift above the table after closing
  double approach_height_m = 0.10;       ///< move above a push start or a slot before descending
  /// Transfers between the retract pose and the table go through this staging point
  /// (x, y) at transfer_height_m above the table, and travel over the table in straight
  /// lines at that height: a joint-space move straight from the retract pose can dip the
  /// hand to a few centimetres above the table and press an item into it.
  Eigen::Vector2d staging_B{0.40, -0.45};
  double transfer_height_m = 0.20;       ///< above the table top (items are at most ~10 cm tall)
  double transfer_speed = 0.25;          ///< m/s along transfers at transfer height
  /// A push whose descent touches something rises and retries this many times, each
  /// start further back along the push by push_retry_backoff_m. The footprint seen by
  /// the camera can be smaller than the item (occluded or overhanging parts), so a descent
  /// a couple of centimetres behind the seen boundary often touches the target itself.
  int push_descent_retries = 2;
  double push_retry_backoff_m = 0.015;
  /// A grasp descent that lands a finger on top of something rises grasp_retry_rise_m,
  /// shifts grasp_retry_shift_m towards that finger and descends again, up to this
  /// many descents in all; then it closes where it is.
  int grasp_descent_retries = 3;
  /// The gripper opens to the unit's width plus this (at most fully), metres.
  double grasp_opening_margin_m = 0.03;
  double grasp_retry_shift_m = 0.012;
  double grasp_retry_rise_m = 0.03;
  /// A placement comes down over its slot until the held item rests on the table, but the
  /// tool no lower than this above the table (the lowest a grasp closes at).
  double set_down_lowest_tool_height_m = 0.013;
  /// A set-down felt with the tool more than this above the height the item was picked from
  /// rests on something in the slot, not on the table: the placement tries the next slot once,
  /// and that slot is tried again after every unused one (the item may only have slipped down
  /// in the hand).
  double set_down_max_rise_m = 0.03;
  /// Releasing opens the fingers this much wider than the held item, not fully: fully
  /// open (9 cm) at full effort, a finger can strike the item in the next slot 8 cm away and
  /// throw it off the table.
  double release_opening_margin_m = 0.02;
  /// Before opening, the fingers' force limit drops to this for release_ease_time_s, so the
  /// set-down item settles on the table between loose fingers.
  double release_ease_effort_n = 2.0;
  double release_ease_time_s = 0.3;
  /// 12 slots, as many as the largest shipped pile has items, all reachable top-down;
  /// the last row 10 cm inside the table's edge (a row 2 cm from it drops items that
  /// overhang it). A fifth column at x = 0.72 m would be at the edge of the reach: the arm
  /// retracting from it sweeps the first row off the table.
  Eigen::Vector2d arrangement_origin_B{0.40, -0.44};  ///< first slot (x, y), metres
  double arrangement_spacing_m = 0.08;
  int arrangement_columns = 4;  ///< along +x
  int arrangement_rows = 3;     ///< along -y

  /// Right-arm pose between actions: raised to the robot's right side, out of the
  /// camera's view and away from the table, so joint-space moves from it to a pose
  /// above the pile stay high. (The scenario's tuck is only the starting pose.) In YAML a
  /// map of joint names to radians: the joints named replace their values, the others keep
  /// these. Every name must be a joint of the right arm.
  std::map<std::string, double> retract_joints = {
      {"r_shoulder_pan_joint", -1.6}, {"r_shoulder_lift_joint", -0.2}, {"r_upper_arm_roll_joint", -1.5},
      {"r_elbow_flex_joint", -1.6},   {"r_forearm_roll_joint", 0.0},   {"r_wrist_flex_joint", -1.0},
      {"r_wrist_roll_joint", 0.0}};
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("cartesian_speed", cartesian_speed);
    f("push_speed", push_speed);
    f("joint_speed_fraction", joint_speed_fraction);
    f("waypoint_spacing_m", waypoint_spacing_m);
    f("settle_time_s", settle_time_s);
    f("kinematic_free_moves", kinematic_free_moves);
    f("kinematic_clearance_m", kinematic_clearance_m);
    f("kinematic_rest_speed", kinematic_rest_speed);
    f("kinematic_rest_angular_speed", kinematic_rest_angular_speed);
    f("kinematic_rest_time_s", kinematic_rest_time_s);
    f("gripper_effort_n", gripper_effort_n);
    f("gripper_speed", gripper_speed);
    f("empty_gap_m", empty_gap_m);
    f("lift_height_m", lift_height_m);
    f("approach_height_m", approach_height_m);
    f("push_descent_retries", push_descent_retries);
    f("staging_B", staging_B);
    f("grasp_descent_retries", grasp_descent_retries);
    f("grasp_opening_margin_m", grasp_opening_margin_m);
    f("grasp_retry_shift_m", grasp_retry_shift_m);
    f("grasp_retry_rise_m", grasp_retry_rise_m);
    f("transfer_height_m", transfer_height_m);
    f("transfer_speed", transfer_speed);
    f("push_retry_backoff_m", push_retry_backoff_m);
    f("set_down_lowest_tool_height_m", set_down_lowest_tool_height_m);
    f("set_down_max_rise_m", set_down_max_rise_m);
    f("release_ease_effort_n", release_ease_effort_n);
    f("release_ease_time_s", release_ease_time_s);
    f("release_opening_margin_m", release_opening_margin_m);
    f("arrangement_origin_B", arrangement_origin_B);
    f("arrangement_spacing_m", arrangement_spacing_m);
    f("arrangement_columns", arrangement_columns);
    f("arrangement_rows", arrangement_rows);
    f("retract_joints", retract_joints);
  }
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

}  // namespace singulate::sim
