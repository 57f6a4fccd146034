#pragma once
// Push planning (paper Sec. IV): a straight push of the gripper through the
// target's centroid (or beside it: aim_offset_m; or through its upper part, above the
// lower part's top, when its top has levels: upper_part_min_step_m), in the direction
// that moves the target away from the other units. Candidate directions come from points sampled
// on the target's footprint boundary, each pushing from that point through the
// centroid; a direction scores well when the footprint has a large forward
// clearance (free distance to other units, or to the edge of the workspace the
// camera sees, ahead) and a small backward clearance. Given a robot that knows its
// table reach, the reach's edge counts as such an edge too (keep_in_reach). The
// gripper's start position, behind the boundary point, must be collision-free. The
// length is the distance from the boundary point to the centroid (or the aim
// point), capped (optionally to the room ahead: clearance_margin_m). The plan does not model rotations or surface
// properties, as in the paper.
//
// Given a robot, the planner also asks it whether the arm can execute the push and
// whether it could still act on the target where the push leaves it (grasp it, and
// push it back), and takes the best-scoring candidate that passes: a push that leaves
// items beyond the arm's reach strands them, and the episode ends with units the robot
// cannot act on.
//
// Frames: base frame B, metres; the table plane comes from the scene.

#include <string>
#include <vector>

#include "common/error.h"
#include "perception/segmentation.h"
#include "robot/robot_interface.h"

namespace singulate::planning {

struct PushPlannerConfig {
  int boundary_samples = 24;            ///< candidate boundary points on the footprint
  double max_push_length_m = 0.04;      ///< cap on the push length (the paper's pushes moved items 1-4 cm)
  double min_push_length_m = 0.01;      ///< shorter pushes are lengthened to this
  /// When not negative, a push stops this short of its forward clearance (down to
  /// min_push_length_m), so the target does not run into the unit ahead. Off (negative), as
  /// in the paper: in the simulated piles the shortened pushes ended in more merges and splits
  /// of the target, not fewer, and cost pushes.
  double clearance_margin_m = -1.0;
  double push_height_fraction = 0.5;    ///< tool height above the table as a fraction of the unit's height
  double min_push_height_m = 0.012;     ///< never lower than this above the table (fingers clear the table)
  double gripper_clearance_m = 0.03;    ///< free radius the gripper needs around its start position
  double start_offset_m = 0.02;         ///< start this far behind the boundary point
  double clearance_horizon_m = 0.3;     ///< clearances are measured up to this distance
  double backward_weight = 0.5;         ///< score = forward - backward_weight * backward
  /// Directions within this angle of a previous failed push on the same target are penalised.
  double repeat_penalty_angle_deg = 20.0;
  double repeat_penalty_m = 0.05;       ///< score penalty for such a direction
  /// Ask the robot (when one is given) that the push, and a grasp and a push back of the
  /// target where it leaves it, are within the arm's reach.
  bool check_reach = true;
  /// The grasp after the push is checked this much further from the robot (radially from
  /// B's origin) than the push's nominal end: items drift while pushed, and one left at the
  /// very edge of the reach was beyond it (100 failed grasps in one 40-episode adaptive batch).
  double reach_margin_m = 0.02;

  /// Inward pushes (planInwardPush) of units cut by the workspace's edge: the part beyond the
  /// edge is unseen, so the gripper starts this far beyond the unit's seen rear, m ...
  double inward_reach_out_m = 0.04;
  /// ... and pushes the unit this far inward once it touches it, m.
  double inward_push_length_m = 0.06;
  /// The push height is push_height_fraction of the height of what the gripper meets first:
  /// the target's points within contact_band_m of the push line (half the fingers' width plus
  /// a little) and up to contact_depth_m past the boundary point it pushes from. 0: the
  /// unit's overall height, whatever lies on the line.
  double contact_band_m = 0.015;
  double contact_depth_m = 0.03;
  /// With the reach checks on, the robot's table reach (RobotInterface::tableReach) bounds the
  /// clearances as the workspace's edge does: the room ahead of a push ends where the target's
  /// centroid would come within reach_keep_margin_m of the reach's edge, and a target near the
  /// edge is pushed away from it (the backward clearance is small there). Off: only the push's
  /// own end is checked, and pushes may carry items outward a little at a time.
  bool keep_in_reach = true;
  double reach_keep_margin_m = 0.03;
  /// When not negative, likewise where any vertex of the target's footprint would come within
  /// this of the reach's edge: a unit of several items has items far from its centroid, which
  /// pushes that keep the centroid in reach can leave beyond it. Off (negative): in the
  /// simulated piles it cost pushes (about 0.4 more per counted item) for no clear gain in
  /// items counted.
  double reach_keep_footprint_margin_m = -1.0;
  /// Pushes aimed beside the centroid: each candidate pushes from its boundary point toward a
  /// point this far beside the centroid (square to the line to it), to the right and to the
  /// left on alternate samples, so the candidates offer both. It is meant to push one of two
  /// items lying side by side more than the other; in the simulated piles it costs pushes and
  /// the parts do not move apart more often, so it is off. 0: every push through the centroid,
  /// as in the paper.
  double aim_offset_m = 0.0;
  /// Pushes of the upper part: when the target's top shows levels (surface_levels.h, at its
  /// default config) and the highest stands at least upper_part_min_step_m above the next one
  /// down, every candidate pushes toward the highest level's centre with the tool point
  /// upper_part_clearance_m above the next level's top. The fingers reach 1 cm below the tool
  /// point, so they pass over the lower part and meet only the upper one. Items stacked, or
  /// standing side by side at different heights, move as one under a push at their near side
  /// (contact_band_m), however often it is repeated; pushed above the lower one, the upper one
  /// moves alone. 0: off, every push meets the near side.
  double upper_part_min_step_m = 0.012;
  double upper_part_clearance_m = 0.015;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("boundary_samples", boundary_samples);
    f("max_push_length_m", max_push_length_m);
    f("min_push_length_m", min_push_length_m);
    f("clearance_margin_m", clearance_margin_m);
    f("push_height_fraction", push_height_fraction);
    f("min_push_height_m", min_push_height_m);
    f("gripper_clearance_m", gripper_clearance_m);
    f("start_offset_m", start_offset_m);
    f("clearance_horizon_m", clearance_horizon_m);
    f("backward_weight", backward_weight);
    f("repeat_penalty_angle_deg", repeat_penalty_angle_deg);
    f("repeat_penalty_m", repeat_penalty_m);
    f("check_reach", check_reach);
    f("reach_margin_m", reach_margin_m);
    f("inward_reach_out_m", inward_reach_out_m);
    f("inward_push_length_m", inward_push_length_m);
    f("contact_band_m", contact_band_m);
    f("contact_depth_m", contact_depth_m);
    f("keep_in_reach", keep_in_reach);
    f("reach_keep_margin_m", reach_keep_margin_m);
    f("reach_keep_footprint_margin_m", reach_keep_footprint_margin_m);
    f("aim_offset_m", aim_offset_m);
    f("upper_part_min_step_m", upper_part_min_step_m);
    f("upper_part_clearance_m", upper_part_clearance_m);
  }
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

enum class PlanStatus {
  kOk,
  kNoFeasiblePlan,  ///< every candidate start collides with another unit or is out of reach (reason says why)
};

struct PushPlanResult {
  PlanStatus status = PlanStatus::kOk;
  std::string reason;
  PushPlan plan;
  int candidates_considered = 0;
  int candidates_feasible = 0;   ///< clear of the other units
  int candidates_unreachable = 0;  ///< clear, but rejected by the robot's reach check (best first, until one passes)
};

/// Plans a push of unit `target_id` of `scene`. `avoid_directions_B` are unit
/// directions of earlier pushes on this target to steer away from (the action
/// history). `robot`, when given, answers the reach checks (see above); without one, or
/// with check_reach off, every clear candidate counts as reachable.
/// Throws InputError for an unknown target id or an invalid config.
PushPlanResult planPush(const perception::SceneState& scene, int target_id, const PushPlannerConfig& config,
                        const std::vector<Eigen::Vector3d>& avoid_directions_B = {},
                        const RobotInterface* robot = nullptr);

/// What room planPush's candidates around a unit have, asking no robot. The candidates are
/// the pushes through the centroid, whatever aim_offset_m: the room describes the unit's
/// surroundings, not where in it a push aims.
struct PushRoom {
  int clear_starts = 0;            ///< candidate starts clear of the other units
  /// The largest forward clearance (to the other units and the workspace's edge, up to
  /// clearance_horizon_m) over those candidates; 0 when none is clear. Near 0, every push
  /// of the unit shoves a neighbour along, and most such pushes merge or split units.
  double most_room_ahead_m = 0.0;
};
/// Throws InputError on the inputs planPush refuses.
PushRoom pushRoom(const perception::SceneState& scene, int target_id, const PushPlannerConfig& config);

/// How many of planPush's candidate starts around unit `target_id` are clear of the other
/// units (no robot asked). 0: the unit is boxed in, and no test push of it can be planned
/// until a neighbour moves. Throws InputError on the inputs planPush refuses.
int clearPushStarts(const perception::SceneState& scene, int target_id, const PushPlannerConfig& config);

/// Plans a push of unit `target_id`, cut by the workspace's edge, back inward: along the
/// inward normal of the box sides it touches (or up to 40 degrees off it), starting
/// inward_reach_out_m beyond its seen rear (its unseen part lies beyond the edge) and moving
/// it inward_push_length_m. The start must clear the other units and the arm must reach the
/// push. Directions less than repeat_penalty_angle_deg from one in `avoid_directions_B` (inward
/// pushes here that failed) are skipped. Throws InputError on the inputs planPush refuses.
PushPlanResult planInwardPush(const perception::SceneState& scene, int target_id, const PushPlannerConfig& config,
                              const std::vector<Eigen::Vector3d>& avoid_directions_B = {},
                              const RobotInterface* robot = nullptr);

}  // namespace singulate::planning
