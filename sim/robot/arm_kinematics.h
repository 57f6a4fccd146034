#pragma once
// Kinematics of one serial chain of a RobotModel (e.g. torso_lift_link to
// r_gripper_tool_frame), through Orocos KDL: forward kinematics and
// joint-limited inverse kinematics. The chain is built from our urdfdom-backed
// RobotModel, so no ROS kdl_parser is needed.
//
// Frames: poses are of the tip link in the chain's base link frame, metres.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "sim/robot/robot_model.h"

namespace singulate::sim {

/// The PR2's right arm chain, as the simulated robot drives it.
inline constexpr const char* kPr2ArmBaseLink = "torso_lift_link";
inline constexpr const char* kPr2ToolLink = "r_gripper_tool_frame";

/// Top-down tool orientation (tool x, the approach axis, points down) whose fingers close
/// along `closing_yaw_rad` (tool y), an angle about +z from +x of the base frame.
Eigen::Matrix3d topDownToolRotation(double closing_yaw_rad);

struct IkResult {
  bool ok = false;
  std::string reason;            ///< why it failed (unreachable, joint limits, no convergence)
  Eigen::VectorXd q;             ///< joint positions (chain order), valid when ok
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  int iterations = 0;            ///< Newton iterations, over every seed and solve tried
  int fallbacks = 0;             ///< seeds where holding limits failed and NR_JL's clamping was tried
};

class ArmKinematics {
 public:
  /// Throws InputError when the links are not connected by a chain in the model.
  ArmKinematics(const RobotModel& model, const std::string& base_link, const std::string& tip_link);
  ~ArmKinematics();

  /// Movable joints of the chain, base to tip.
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  int dof() const { return static_cast<int>(joint_names_.size()); }

  /// Tip pose in the base link frame.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  /// Joint positions within limits that put the tip at X_base_tip (1 mm, 0.01 rad),
  /// starting from q_seed, then from a few fixed alternative seeds. Never throws
  /// for an unreachable pose: the result says so. Newton-Raphson on KDL's kinematics,
  /// holding joints that sit on a limit (see Impl::solve), and clamping to the limits as
  /// KDL's NR_JL does where that fails. A solve stops early once its error stalls.
  IkResult inverse(const Eigen::Isometry3d& X_base_tip, const Eigen::VectorXd& q_seed) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd lower_, upper_;
  std::vector<bool> continuous_;  ///< per chain joint: no limits, any turn of 2 pi is the same pose
};

/// A named tool position, for the reach checks.
struct TopDownPose {
  const char* name;
  Eigen::Vector3d p_B;
};

/// Solves the top-down tool poses (fingers closing along `closing_yaw_rad`) in order, the first
/// from `q_seed`, each later one from the solution before it, as a motion through them would.
/// `X_TB` maps the base frame B into the chain's base link. Empty when every pose solves, else
/// which one failed and why.
std::string whyTopDownPosesUnreachable(const ArmKinematics& arm, const Eigen::Isometry3d& X_TB,
                                       const std::vector<TopDownPose>& poses, double closing_yaw_rad,
                                       Eigen::VectorXd q_seed);

}  // namespace singulate::sim
