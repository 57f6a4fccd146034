#pragma once
// A RobotModel instantiated as a fixed-base Bullet btMultiBody.
//
// Links joined by fixed joints are merged into one rigid body (their shapes into
// one compound, their inertias combined), so the multibody has one link per
// movable joint; every URDF link frame can still be queried. Each movable joint
// gets a position motor (force-limited by the URDF effort) and, where the URDF
// has limits, a joint-limit constraint. Adjacent links never collide; other
// self-collision is off by default.

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/robot/robot_model.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointMotor;
class btCollisionShape;
class btCollisionObject;

namespace singulate::sim {

struct RobotBuildOptions {
  bool self_collision = false;  ///< collide non-adjacent links of the robot with each other
  double motor_kp = 1.0;
  double motor_kd = 1.0;
  double time_step = 1.0 / 240.0;  ///< converts effort limits into per-step impulses
  int collision_group = 2;         ///< Bullet broadphase group of the robot's colliders
  int collision_mask = -1;
  /// Joints held rigidly at these positions: built as fixed joints, so they cost
  /// nothing per step (the PR2's left arm and head never move in an episode).
  std::map<std::string, double> locked_joints;
};

class RobotMultibody {
 public:
  /// Builds the multibody and adds it to `world` with its base frame at X_WB.
  /// Throws InputError (naming the URDF and link) when a moving link has no mass.
  RobotMultibody(const RobotModel& model, btMultiBodyDynamicsWorld* world, const Eigen::Isometry3d& X_WB,
                 const RobotBuildOptions& options, const std::string& source);
  ~RobotMultibody();
  RobotMultibody(const RobotMultibody&) = delete;
  RobotMultibody& operator=(const RobotMultibody&) = delete;

  const RobotModel& model() const { return model_; }
  btMultiBody* multibody() { return multibody_; }

  /// Teleports joints to the given positions with zero velocity, and holds them there.
  void resetJoints(const std::map<std::string, double>& q);
  /// Sets motor position targets (the motors track them from the next step on).
  void setJointTargets(const std::map<std::string, double>& q);
  /// Current position of a movable joint (or a locked joint's fixed value), rad or m.
  double jointPosition(const std::string& joint) const;
  /// Limits the force or torque of one joint's motor (N or N m), e.g. a gripper's closing force.
  void setJointEffortLimit(const std::string& joint, double effort);

  /// Adds forces that cancel gravity on every moving link for the next step.
  /// The PR2's arms are counterbalanced by springs; exact compensation models that.
  void compensateGravity(double gravity);

  /// Pose of a URDF link frame in the world frame, from the current multibody state.
  Eigen::Isometry3d linkPose(const std::string& link) const;
  /// Every URDF link's pose in the world frame (index as in model().links()).
  std::vector<Eigen::Isometry3d> linkPoses() const;
  /// Every collision object of this robot (one per merged body with shapes).
  const std::vector<btCollisionObject*>& colliders() const { return colliders_; }
  /// True if the collision object belongs to this robot.
  bool owns(const btCollisionObject* object) const;
  /// URDF name of the (first) link behind one of this robot's collision objects; "" if not ours.
  std::string linkNameOf(const btCollisionObject* object) const;

 private:
  struct Body;  // one merged rigid body (base or multibody link)
  int movableIndex(const std::string& joint) const;

  const RobotModel model_;
  btMultiBodyDynamicsWorld* world_;
  btMultiBody* multibody_ = nullptr;
  std::vector<Body> bodies_;                    ///< [0] is the base; [k] is multibody link k-1
  std::vector<int> link_body_;                  ///< URDF link -> body index
  std::vector<Eigen::Isometry3d> X_BodyI_L_;    ///< URDF link frame in its body's inertial frame
  std::map<std::string, int> joint_to_mb_link_; ///< movable joint name -> multibody link index
  std::map<std::string, double> locked_;         ///< locked joint name -> its fixed position
  std::vector<btMultiBodyJointMotor*> motors_;  ///< per multibody link
  std::vector<double> joint_effort_;            ///< per multibody link, N or N m
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<btCollisionObject*> colliders_;
  std::vector<void*> constraints_;              ///< btMultiBodyConstraint*, owned
  RobotBuildOptions options_;
};

}  // namespace singulate::sim
