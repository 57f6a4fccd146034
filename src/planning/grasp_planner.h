#pragma once
// Grasp planning (paper Sec. IV): a top-down grasp of a spatial unit from a pre-grasp
// pose above it. Three methods (GraspPlannerConfig::method):
//   seen_points (default): the grasp point, closing axis and depth are chosen from the
//     unit's own seen points, with both pads clear of every seen point
//     (planning/seen_points_grasp.h). It is the default because the footprint's centre of
//     an L, T or cross can lie off the material, and its footprint's extent says nothing of
//     where the fingers meet material or land.
//   footprint: across the footprint's narrow axis, centred on the footprint's extent along
//     it, the depth from the unit's height; where a pad would come down on another unit's
//     seen points the axis turns in 15 deg steps until both land clear.
//   centroid: the paper-style plan, at the centroid across the narrow axis, nothing
//     checked (the paper does not describe its "common grasping action planner"); for
//     fidelity runs.
// seen_points falls back to footprint for a unit without points; when no candidate is clear
// (GraspPlan::why_not_clear says why) it plans the least blocked seen-points candidate or the
// footprint plan, whichever has fewer seen points under its pads. A unit wider than the open gripper is still
// planned (the grasp-only strategy attempts it) and flagged.
//
// Frames: base frame B, metres.

#include <string>

#include "common/error.h"
#include "perception/segmentation.h"
#include "planning/seen_points_grasp.h"
#include "robot/robot_interface.h"

namespace singulate::planning {

struct GraspPlannerConfig {
  double pregrasp_height_m = kDefaultPregraspHeightM;  ///< pre-grasp pose above the grasp position
  double grasp_depth_fraction = 0.5;     ///< tool frame descends to this fraction of the unit's height
  double min_grasp_height_m = 0.013;     ///< never lower than this above the table (the fingertips reach 1 cm below the tool frame)
  double max_grasp_height_m = 0.05;      ///< never higher than this above the table
  /// "seen_points", "footprint" or "centroid" (see above).
  std::string method = "seen_points";
  /// The seen_points method's search and costs (its depth settings are the three above).
  SeenPointsGraspParams seen_points;
  /// With a robot to ask: the clear seen-points candidates checked for the arm's reach,
  /// cheapest first, until one is reachable. Near the edge of the arm's reach the unit's
  /// centre can be out of reach while its near end is not. 0: reach is not checked.
  int max_reach_checks = 40;

  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("pregrasp_height_m", pregrasp_height_m);
    f("grasp_depth_fraction", grasp_depth_fraction);
    f("min_grasp_height_m", min_grasp_height_m);
    f("max_grasp_height_m", max_grasp_height_m);
    f("method", method);
    f("max_reach_checks", max_reach_checks);
    f("seen_points", seen_points);
  }
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

/// Plans a top-down grasp of unit `target_id`; `max_opening_m` is the gripper's widest gap.
/// The other units' points_B are the obstacles the fingers must not land on. With `robot`,
/// the plan is one its arm reaches (see max_reach_checks), or GraspPlan::why_unreachable
/// says why none is. Throws InputError for an unknown target id or an invalid config.
GraspPlan planGrasp(const perception::SceneState& scene, int target_id, const GraspPlannerConfig& config,
                    double max_opening_m, const RobotInterface* robot = nullptr);

}  // namespace singulate::planning
