#pragma once
// A scripted fake robot for decision tests (no simulator): a world of boxes on a
// table, rendered into frames by tests/perception/synthetic_scene. Boxes with the
// same group id touch and move together (one spatial unit of several items).
//   push:  the group of the box nearest the push line moves by scale * length along
//          the push; a group scripted to split at its n-th push comes apart instead.
//   grasp: the group nearest the grasp point is lifted when the next scripted
//          outcome is "succeed" (the default when the script is empty).
//   reach: a push or grasp with a pose beyond max_reach_x_m fails and moves nothing.
// Frames: base frame B, metres.

#include <deque>
#include <map>
#include <string>
#include <vector>

#include "robot/robot_interface.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::testing {

class ScriptedRobot : public RobotInterface {
 public:
  /// `groups[i]` is the group of box i (empty: every box its own group).
  explicit ScriptedRobot(SyntheticScene scene, std::vector<int> groups = {});

  Frame observe() override;
  ActionReport push(const PushPlan& plan) override;
  GraspReport grasp(const GraspPlan& plan) override;
  PlaceReport place() override;
  double clockSeconds() const override { return clock_s_; }
  double maxGripperOpening() const override { return 0.09; }
  /// Reachable: every pose the plan needs lies at x <= max_reach_x_m.
  std::string whyUnreachable(const PushPlan& plan) const override;
  std::string whyUnreachable(const GraspPlan& plan) const override;

  // Script.
  std::deque<bool> grasp_succeeds;   ///< front is the next grasp's outcome; empty = succeed
  std::map<int, int> split_at_push;  ///< group -> the push of that group at which it splits
  double push_scale = 1.0;           ///< boxes move scale * plan length (0: pushes move nothing)
  std::deque<bool> slips_before_place;  ///< front: the next held item slips out before the slot; empty = never
  double max_reach_x_m = 1e9;        ///< the arm reaches no pose beyond this x
  int failing_pushes = 0;            ///< this many next pushes report kFailed and move nothing
  Eigen::Vector2d empty_grasp_shift_B = Eigen::Vector2d::Zero();  ///< an empty grasp shifts the group under it, m
  double push_duration_s = 10.0, grasp_duration_s = 12.0, place_duration_s = 8.0, observe_duration_s = 1.0;

  // What happened.
  std::vector<std::string> calls;                  ///< "observe", "push", "grasp", "place" in order
  std::vector<int> items_per_grasp;                ///< boxes lifted by each grasp (0 = empty)
  std::vector<int> pushed_group;                   ///< group moved by each push (-1 = none)
  std::vector<Eigen::Vector3d> push_directions_B;  ///< direction of every push plan received
  int boxesOnTable() const { return static_cast<int>(scene_.boxes.size()); }
  const SyntheticScene& world() const { return scene_; }

 private:
  int nearestBox(const Eigen::Vector2d& p_B) const;
  SyntheticScene scene_;
  std::vector<int> groups_;
  std::map<int, int> group_pushes_;
  int next_group_ = 1000;
  int holding_ = 0;
  std::vector<SyntheticBox> held_;  ///< the boxes of the last successful grasp
  int held_group_ = 0;
  double clock_s_ = 0.0;
};

}  // namespace singulate::testing
