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
  double gripper_effort_n = 20.0;        ///< closing force limit of each finger while grasping, N
  double gripper_speed = 0.05;           ///< m/s per finger
  double empty_gap_m = 0.004;            ///< fingertip gap below which the hand is empty (items are >= 1 cm)
  double lift_height_m = 0.12;           ///< lift above the table after closing
  double approach_height_m = 0.10;       ///< move above a push start or a slot before descending
  double release_height_m = 0.015;       ///< gap above the table when releasing in a slot
  Eigen::Vector2d arrangement_origin_B{0.42, -0.44};  ///< first slot (x, y), metres
  double arrangement_spacing_m = 0.08;
  int arrangement_columns = 4;  ///< along +x
  int arrangement_rows = 3;     ///< along -y

  void load(YamlFields& fields);
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

}  // namespace singulate::sim
