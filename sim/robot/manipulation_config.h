#pragma once
// How the simulated PR2 executes pushes, grasps and placements: speeds, the
// gripper's force limit and empty-hand threshold, the retract pose and the
// arrangement area. Loaded from a scenario's `manipulation` map.

#include <Eigen/Core>
#include <map>
#include <string>

#include "common/error.h"

namespace singulate {
class YamlFields;
}

namespace singulate::sim {

struct ManipulationConfig {
  double cartesian_speed = 0.08;         ///< m/s along straight-line motions (descents, pushes)
  double push_speed = 0.04;              ///< m/s while pushing
  double joint_speed_fraction = 0.5;     ///< of each joint's URDF velocity limit for joint-space moves
  double waypoint_spacing_m = 0.004;     ///< Cartesian path resolution
  double settle_time_s = 0.15;           ///< wait after each motion for the motors to converge
  /// Closing force limit of each finger while grasping, N. At 20 N the 1.1-1.2 cm flat
  /// toiletry items were squeezed into the table (0-8 of 20 seeds held); at 8 N all
  /// 12 test seeds held. 8 N x 2 fingers x friction 0.64 still holds 1 kg.
  double gripper_effort_n = 8.0;
  double gripper_speed = 0.05;           ///< m/s per finger
  double empty_gap_m = 0.004;            ///< fingertip gap below which the hand is empty (items are >= 1 cm)
  double lift_height_m = 0.12;           ///< lift above the table after closing
  double approach_height_m = 0.10;       ///< move above a push start or a slot before descending
  double release_height_m = 0.015;       ///< gap above the table when releasing in a slot
  Eigen::Vector2d arrangement_origin_B{0.42, -0.44};  ///< first slot (x, y), metres
  double arrangement_spacing_m = 0.08;
  int arrangement_columns = 4;  ///< along +x
  int arrangement_rows = 3;     ///< along -y

  /// Right-arm pose between actions: raised to the robot's right side, out of the
  /// camera's view and away from the table, so joint-space moves from it to a pose
  /// above the pile stay high. (The scenario's tuck is only the starting pose.)
  std::map<std::string, double> retract_joints = {
      {"r_shoulder_pan_joint", -1.6}, {"r_shoulder_lift_joint", -0.2}, {"r_upper_arm_roll_joint", -1.5},
      {"r_elbow_flex_joint", -1.6},   {"r_forearm_roll_joint", 0.0},   {"r_wrist_flex_joint", -1.0},
      {"r_wrist_roll_joint", 0.0}};

  void load(YamlFields& fields);
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

}  // namespace singulate::sim
