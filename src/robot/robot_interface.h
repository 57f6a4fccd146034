#pragma once
// What the core sees of a robot: it observes frames, executes push and grasp
// plans, places what it holds, and keeps a clock. The simulated PR2 (sim/) and a
// real robot implement the same interface; nothing in it exposes ground truth.
//
// Frames: every pose and vector is in the robot base frame B (x forward, z up), metres.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "frame/frame.h"
#include "robot/table_reach.h"

namespace singulate {

/// A straight-line push of the gripper in the plane of the table (paper Sec. IV).
struct PushPlan {
  int target_unit = 0;                                       ///< spatial unit id in the observed scene
  Eigen::Vector3d start_B = Eigen::Vector3d::Zero();         ///< tool-frame position where the push starts, m
  Eigen::Vector3d direction_B = Eigen::Vector3d::UnitX();    ///< unit push direction, horizontal
  double approach_m = 0.0;   ///< free travel from start_B until the gripper reaches the unit's footprint
  double length_m = 0.0;     ///< how far the unit should move once touched (the robot travels approach_m + length_m)
  double forward_clearance_m = 0.0;   ///< free distance ahead of the target along the push (planner's score)
  double backward_clearance_m = 0.0;  ///< free distance behind the target (planner's score)
  /// The push aims at the unit's upper part, above its lower part's top (push_planner.h):
  /// approach_m then runs over the lower part to the upper one.
  bool upper_part = false;

  /// Where the push should move the unit on the table: length_m along the direction.
  Eigen::Vector2d expectedShift_B() const { return length_m * direction_B.head<2>(); }
};

/// The pre-grasp pose's default height above the grasp: the grasp planner's default, and what
/// reach checks assume for grasps nobody planned yet (a pile's items, a target after a push).
inline constexpr double kDefaultPregraspHeightM = 0.10;

/// A top-down grasp (paper Sec. IV: the completion action).
struct GraspPlan {
  int target_unit = 0;
  Eigen::Vector3d grasp_B = Eigen::Vector3d::Zero();  ///< tool-frame position at the bottom of the descent, m
  double closing_yaw_rad = 0.0;  ///< direction the fingers close along, angle about +z from +x of B
  double pregrasp_height_m = kDefaultPregraspHeightM;  ///< height of the pre-grasp pose above grasp_B
  double unit_width_m = 0.0;     ///< the footprint's extent along the closing direction
  bool wider_than_gripper = false;  ///< planned anyway (the grasp-only strategy attempts it), flagged
  /// Gap the fingers open to before descending, m; 0: the robot chooses (the unit's width
  /// plus its margin).
  double opening_m = 0.0;
  /// Why no grasp with both pads clear was found (empty when one was): the plan is planned
  /// anyway (grasp_planner.h says how).
  std::string why_not_clear;
  /// Why the arm reaches none of the grasps the planner considered, when it was asked to check
  /// (empty when the plan is reachable or reach was not checked): the plan is the best
  /// unreachable one, for the caller to act on, not to send.
  std::string why_unreachable;
  /// The centroid of the target unit's seen points, when the plan came from a seen unit: a
  /// robot that holds the unit places it with this point, not the hand, over the slot.
  std::optional<Eigen::Vector3d> unit_centroid_B;
};

enum class ActionStatus {
  kDone,    ///< executed as planned
  kFailed,  ///< not executed or aborted (reason says why: unreachable, collision, ...)
};

struct ActionReport {
  ActionStatus status = ActionStatus::kDone;
  std::string reason;      ///< empty when done
  double duration_s = 0.0;  ///< robot time the action took
};

struct PlaceReport : ActionReport {
  /// The hand still held something when it reached the arrangement area. False when the
  /// item slipped out on the way: it fell back onto the table and must not be counted.
  bool delivered = true;
};

struct GraspReport : ActionReport {
  double fingertip_gap_m = 0.0;  ///< gap between the fingertips after closing and lifting
  bool holding = false;          ///< the fingers stopped short of closed: something is in the hand
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// Moves the arm out of the camera's view of the table and returns one frame.
  virtual Frame observe() = 0;
  virtual ActionReport push(const PushPlan& plan) = 0;
  /// Open, descend, close (force-limited), lift. Reports the fingertip gap.
  virtual GraspReport grasp(const GraspPlan& plan) = 0;
  /// Carries what the gripper holds to the next free slot of the arrangement area and releases it.
  virtual PlaceReport place() = 0;
  /// Robot time since the start, seconds (motion time; perception time is the caller's).
  virtual double clockSeconds() const = 0;
  /// Whether the arm can take every pose the plan needs, asked by the planners before they
  /// commit to a plan: empty when it can, else why not. Kinematics only (no collision check,
  /// no ground truth), from the pose the arm observes in.
  virtual std::string whyUnreachable(const PushPlan& plan) const = 0;
  virtual std::string whyUnreachable(const GraspPlan& plan) const = 0;
  /// Widest fingertip gap, metres.
  virtual double maxGripperOpening() const = 0;
  /// Where on the table the arm can grasp top-down, for the push planner to keep items there
  /// (kinematics only, like whyUnreachable). Unbounded unless the robot knows its reach.
  virtual TableReach tableReach() const { return {}; }
};

}  // namespace singulate
