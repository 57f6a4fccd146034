#pragma once
// The Bullet world of one workcell: floor, table, the robot multibody and the
// items. Frames: the world frame is the robot base frame B (the robot stands at
// the origin), z up, metres. Every step checks for blow-ups and throws
// SimulationError instead of continuing from a broken state.

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sim/objects/item_type.h"
#include "sim/robot/robot_model.h"
#include "sim/robot/robot_multibody.h"
#include "sim/scenario/physics_config.h"
#include "sim/scenario/scenario.h"

class btMultiBodyDynamicsWorld;

namespace singulate::sim {

/// Kinematic state of one item. Ground truth: for the simulator, metrics and tests only.
struct ItemState {
  int id = 0;                 ///< 1-based; also the item's label in label images
  std::string type;
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();  ///< mesh (body) frame in the base frame
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();           ///< linear velocity, m/s
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();           ///< angular velocity, rad/s
  bool sleeping = false;
};

class World {
 public:
  World(const PhysicsConfig& physics, const TableSpec& table);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds the robot with its base frame at the world origin and its joints at `q0`;
  /// joints in `locked` are built rigid at their given positions.
  RobotMultibody& addRobot(const RobotModel& model, const std::string& source, const std::map<std::string, double>& q0,
                           const std::map<std::string, double>& locked = {});
  /// Adds an item at pose X_BM at rest; returns its id (1, 2, ...).
  int addItem(const ItemType& type, const Eigen::Isometry3d& X_BM);

  /// Advances `steps` physics steps. Throws SimulationError on a blow-up.
  void step(int steps = 1);
  /// Advances the clock by `steps` physics steps without any dynamics: for moves that touch
  /// nothing while the pile is at rest, where stepping would change nothing but the arm
  /// (which the caller then sets kinematically).
  void skipSteps(int steps);
  /// Simulated seconds since the world was made.
  double time() const { return time_s_; }
  const PhysicsConfig& physics() const { return physics_; }
  const TableSpec& table() const { return table_; }
  double tableTop() const { return table_.height; }

  int itemCount() const;
  ItemState item(int id) const;
  std::vector<ItemState> items() const;
  const ItemType& itemType(int id) const;
  /// Teleports or kicks an item (tests, fault injection). Wakes it up.
  void setItemPose(int id, const Eigen::Isometry3d& X_BM);
  void setItemVelocity(int id, const Eigen::Vector3d& v_B, const Eigen::Vector3d& w_B);

  /// True when any robot link touches a body that is not the robot (the table or
  /// an item): the simulated counterpart of the arm's force sensing, used for
  /// guarded moves. It says nothing about which item is touched.
  /// With min_normal_z > 0 only contacts whose normal is at least that close to vertical
  /// count: the robot pressing down on something (or being pressed up), not brushing a side.
  /// With `links` non-empty only contacts of those links count (by URDF link name; links
  /// merged over fixed joints answer to the name of the first): a guarded arm move watches
  /// the arm, not the base an item may lean against.
  bool robotInContact(double min_normal_z = 0.0, const std::set<std::string>& links = {}) const;
  /// The first such contact in words ("r_gripper_l_finger_link touches item 3 (box_stripes)",
  /// "... touches the table"), or "" when there is none. For failure reasons and logs.
  std::string robotContactDescription(double min_normal_z = 0.0, const std::set<std::string>& links = {}) const;

  /// True when an item that one of the robot's `holding_links` touches also rests on something
  /// that is neither the robot nor another such item (the table, or an item below it slower
  /// than `max_support_speed`, m/s) at a contact whose normal is at least `min_normal_z` close
  /// to vertical: a held item has been set down. The simulated counterpart of the wrist
  /// feeling the load taken off the fingers.
  bool heldItemSetDown(const std::set<std::string>& holding_links, double min_normal_z, double max_support_speed) const;

  /// True when every item is asleep, or slower than both speeds (m/s, rad/s) and below the
  /// sleeping speeds for at least `min_still_s`: the pile is at rest. The time keeps an item
  /// at the top of a bounce or at the balance point of a tip, slow for an instant, in motion.
  bool itemsAtRest(double max_linear_speed, double max_angular_speed, double min_still_s) const;
  /// True when the collision shapes of the robot's `links` (all links when empty) are more than
  /// `clearance` metres from every item and from the table: an arm move from here cannot touch
  /// anything before it has travelled `clearance`. Distances are Bullet's closest points
  /// between the shapes, margins included, measured only where the bounding boxes are closer.
  bool linksClear(const std::set<std::string>& links, double clearance) const;

  RobotMultibody* robot() { return robot_.get(); }
  const RobotMultibody* robot() const { return robot_.get(); }
  btMultiBodyDynamicsWorld* bullet();

  /// Throws SimulationError if any body is non-finite, too fast, through the
  /// table, below the floor or far outside the workcell. Called by step().
  void checkForBlowUp() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PhysicsConfig physics_;
  TableSpec table_;
  std::unique_ptr<RobotMultibody> robot_;
  double time_s_ = 0.0;
};

}  // namespace singulate::sim
