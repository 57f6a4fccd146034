#pragma once
// Grasp planning (paper Sec. IV): a top-down grasp at the unit's centroid, the
// fingers closing across the footprint's narrow axis, from a pre-grasp pose
// above; the descent depth comes from the unit's height. A unit wider than the
// open gripper is still planned (the grasp-only strategy attempts it) and flagged.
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
  double pregrasp_height_m = 0.10;       ///< pre-grasp pose above the grasp position
  double grasp_depth_fraction = 0.5;     ///< tool frame descends to this fraction of the unit's height
  double min_grasp_height_m = 0.013;     ///< never lower than this above the table (the fingertips reach 1 cm below the tool frame)
  double max_grasp_height_m = 0.05;      ///< never higher than this above the table

  void load(YamlFields& fields);
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

/// Plans a top-down grasp of unit `target_id`; `max_opening_m` is the gripper's widest gap.
/// Throws InputError for an unknown target id or an invalid config.
GraspPlan planGrasp(const perception::SceneState& scene, int target_id, const GraspPlannerConfig& config,
                    double max_opening_m);

}  // namespace singulate::planning
