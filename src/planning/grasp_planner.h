#pragma once
// Grasp planning (paper Sec. IV): a top-down grasp over the unit, the fingers
// closing across the footprint's narrow axis, from a pre-grasp pose above; the
// descent depth comes from the unit's height. Where a finger would come down on
// another unit's seen points there, the closing axis is turned (steps of 15 deg)
// until both fingers land clear. The grasp is centred on the footprint's extent
// along the closing axis. A unit wider than the open gripper is still planned
// (the grasp-only strategy attempts it) and flagged.
//
// Frames: base frame B, metres.

#include <string>

#include "common/error.h"
#include "perception/segmentation.h"
#include "robot/robot_interface.h"

namespace singulate {
class YamlFields;
}

namespace singulate::planning {

struct GraspPlannerConfig {
  double pregrasp_height_m = kDefaultPregraspHeightM;  ///< pre-grasp pose above the grasp position
  double grasp_depth_fraction = 0.5;     ///< tool frame descends to this fraction of the unit's height
  double min_grasp_height_m = 0.013;     ///< never lower than this above the table (the fingertips reach 1 cm below the tool frame)
  double max_grasp_height_m = 0.05;      ///< never higher than this above the table
  /// Turn the closing axis away from neighbours under the fingers and centre on the seen
  /// extent (see above). false: the plain planner, at the centroid across the narrow axis
  /// (the paper does not describe its "common grasping action planner").
  bool avoid_neighbours = true;

  void load(YamlFields& fields);
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

/// Plans a top-down grasp of unit `target_id`; `max_opening_m` is the gripper's widest gap.
/// The other units' points_B are the obstacles the fingers must not land on.
/// Throws InputError for an unknown target id or an invalid config.
GraspPlan planGrasp(const perception::SceneState& scene, int target_id, const GraspPlannerConfig& config,
                    double max_opening_m);

}  // namespace singulate::planning
