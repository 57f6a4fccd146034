#pragma once
// The simulated PR2 behind the core's RobotInterface: its right arm executes
// push and grasp plans in the Bullet world through KDL inverse kinematics and
// the joint motors, its head Kinect observes, and every motion's duration
// accrues on the robot clock (simulated seconds). Nothing here reports ground
// truth; the oracle (sim/world/oracle.h) does that for metrics and tests.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/random.h"
#include "robot/robot_interface.h"
#include "sim/robot/arm_kinematics.h"
#include "sim/robot/manipulation_config.h"
#include "sim/world/scene.h"
#include "sim/world/scene_camera.h"

namespace singulate::sim {

class SimulatedPr2 : public RobotInterface {
 public:
  /// `noise_seed` seeds the Kinect noise of every observation.
  SimulatedPr2(Scene& scene, const ManipulationConfig& config, std::uint64_t noise_seed);
  ~SimulatedPr2() override;

  Frame observe() override;
  ActionReport push(const PushPlan& plan) override;
  GraspReport grasp(const GraspPlan& plan) override;
  PlaceReport place() override;
  double clockSeconds() const override { return clock_s_; }
  double maxGripperOpening() const override { return 0.09; }
  /// IK from the retract pose (where the planners plan) through the action's poses in order:
  /// push: above the start, the start, the end; grasp: the pre-grasp pose, the grasp.
  std::string whyUnreachable(const PushPlan& plan) const override;
  std::string whyUnreachable(const GraspPlan& plan) const override;
  /// Where top-down grasps (pre-grasp pose and grasp, 3 cm above the table, closing radially
  /// and tangentially) solve, about the shoulder pan joint at bearings 30 degrees apart from
  /// -60 to 90: each edge bisected to 1 cm from a reachable mid-range radius. Solved once, on
  /// the first call, with the same IK and seed as whyUnreachable.
  TableReach tableReach() const override;

  /// The gap the gripper opens to for `plan`: the plan's opening, else the unit's width plus
  /// grasp_opening_margin_m, else fully; never wider than the gripper.
  double graspOpening(const GraspPlan& plan) const;
  /// What stopped each descent of the last grasp, pressing down ("r_gripper_l_finger_tip_link
  /// touches item 3 (box_checker)"); empty when every descent reached the grasp pose.
  const std::vector<std::string>& lastGraspLandings() const { return grasp_landings_; }
  /// The tool frame's pose in the base frame, from the simulated arm.
  Eigen::Isometry3d toolPose() const;
  /// Fingertip gap now (sum of the two finger joints), metres.
  double fingertipGap() const;
  /// Moves the arm to the retract pose, out of the camera's view of the table.
  ActionReport retract();
  /// An unguarded joint-space move of the arm to `q_arm` (chain order: kinematics().jointNames())
  /// at the configured joint speeds. For tools and tests: actions move through push, grasp, place.
  ActionReport moveArmJoints(const Eigen::VectorXd& q_arm);
  /// Top-down tool orientation whose fingers close along `closing_yaw_rad`.
  static Eigen::Matrix3d topDownRotation(double closing_yaw_rad);
  /// Arrangement slots (x, y) in the order they are filled.
  std::vector<Eigen::Vector2d> arrangementSlots() const;
  /// The slot the next place() tries first: the next unused one, then one set aside after a
  /// high set-down; -1 when none is left.
  int nextSlot() const;
  /// Called by place() just before the fingers open in a slot (for trials that watch the release).
  void setReleaseObserver(std::function<void()> observer) { release_observer_ = std::move(observer); }
  SceneCamera& camera() { return *camera_; }
  /// Physics steps simulated, and steps the arm moved kinematically (see
  /// ManipulationConfig::kinematic_free_moves), since construction.
  long simulatedSteps() const { return simulated_steps_; }
  long kinematicSteps() const { return kinematic_steps_; }
  /// simulatedSteps() split by what the arm was doing ("pushing", "lifting after a push", ...;
  /// retries share their phase), to find where an episode's physics goes.
  const std::map<std::string, long>& simulatedStepsByPhase() const { return simulated_steps_by_phase_; }
  const ArmKinematics& kinematics() const { return *arm_; }

 private:
  // Motion primitives; each returns an empty string on success, else the reason.
  std::string moveJoints(const Eigen::VectorXd& q_target);
  /// Guarded moves stop at the first contact of the robot with the table or an
  /// item (the arm's force sensing) and return kContact, so a descent never
  /// presses an item into the table.
  enum class Guard {
    kNone,
    kAnyContact,  ///< stop at any contact
    kPressing,    ///< stop at a contact with a near-vertical normal (pressing down on something)
    kSetDown,     ///< stop when the held item rests on something (the load leaves the fingers)
  };
  std::string moveLinear(const Eigen::Isometry3d& X_B_tool_target, double speed, Guard guard = Guard::kNone);
  static constexpr const char* kContact = "contact";
  Eigen::VectorXd measuredArmJoints() const;
  /// Arm joint values (chain order) keyed by joint name, as RobotMultibody takes them.
  std::map<std::string, double> armJointMap(const Eigen::VectorXd& q) const;
  /// Sets the commanded arm joints and the motor targets.
  void commandArm(const Eigen::VectorXd& q);
  /// Steps `steps` physics steps moving the command linearly to q_target; a guarded
  /// move stops at the first contact, holds there and returns false.
  bool interpolateTo(const Eigen::VectorXd& q_target, int steps, Guard guard);
  /// Moves the tool top-down with closing yaw `yaw` to `height` above p_B: from the
  /// retract side through the staging point, over the table at transfer height.
  std::string moveAbove(const Eigen::Vector3d& p_B, double yaw, double height);
  bool handOverTable() const;
  /// Straight up to height z (base frame) unless the tool is already that high.
  std::string riseTo(double z);
  /// Rises to transfer height, or to 3/4 or 1/2 of it where the arm cannot reach higher
  /// from here; false when it cannot even rise to half (the hand stays where it was).
  bool riseAsHighAsReachable();
  void setGripper(double gap, double effort);
  /// Sets both fingers' force limit, N, leaving their targets.
  void setFingerEffort(double effort);
  /// Steps the physics for `seconds` of robot time.
  void run(double seconds);
  /// The motors' settle time after a motion: skipped (the clock still advances) when the
  /// arm moved kinematically onto its target and may still do so.
  void settle();
  /// Whether the next arm step (guarded or not) may be made kinematically: every item at rest
  /// and the arm's links clear of every item and the table.
  bool canMoveKinematically() const;
  /// Puts the arm exactly on its command, at rest, and advances the clock one step without physics.
  void moveKinematically();
  /// Advances the world's and the robot's clocks `steps` steps without physics.
  void skipSteps(int steps);
  Eigen::Isometry3d X_BT() const;  ///< torso_lift_link (the arm chain's base) in B

  Scene& scene_;
  ManipulationConfig config_;
  std::unique_ptr<SceneCamera> camera_;
  std::unique_ptr<ArmKinematics> arm_;
  RandomGenerator noise_rng_;
  Eigen::VectorXd q_cmd_;      ///< commanded arm joint positions (chain order)
  Eigen::VectorXd q_retract_;  ///< the scenario's arm pose, out of view
  Eigen::VectorXd velocity_limits_;
  double clock_s_ = 0.0;
  long simulated_steps_ = 0;
  long kinematic_steps_ = 0;
  std::map<std::string, long> simulated_steps_by_phase_;
  bool arm_at_command_ = false;  ///< the arm is on q_cmd_, at rest: put there, or the last step was kinematic
  std::string last_contact_;     ///< what the last guarded move touched, for its failure reason
  std::vector<std::string> grasp_landings_;  ///< see lastGraspLandings()
  /// The links the arm moves (shoulder to fingertips): guarded moves watch only these, so an
  /// item resting against the base or the torso does not stop every move.
  std::set<std::string> arm_links_;
  std::set<std::string> finger_links_;  ///< the links that hold an item
  std::function<void()> release_observer_;
  std::string phase_ = "idle";  ///< what the arm is doing, for simulation error messages
  int next_slot_ = 0;           ///< slots before it are used or out of reach
  /// Slots where an item was set down well above its picking height and taken on to the next
  /// slot, to try again once every other slot is used: an item that slipped down in the hand
  /// sets down as high as one resting on something in the slot, and the slot may be free.
  std::vector<int> set_aside_slots_;
  /// Tool height above the table where the gripper last closed on something.
  double held_tool_height_m_ = 0.02;
  Eigen::Vector3d held_centroid_T_ = Eigen::Vector3d::Zero();  ///< the held unit's seen centroid in the tool frame
  mutable std::optional<TableReach> table_reach_;              ///< see tableReach()
};

}  // namespace singulate::sim
