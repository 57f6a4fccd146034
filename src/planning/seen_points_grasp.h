#pragma once
// Grasp planning from the target unit's seen points: the closing line and grasp point are
// chosen among many, each checked against what the camera saw.
//
// A candidate is a closing direction a (yaw_steps directions over 180 deg, from the
// footprint's narrow axis) and a strip of the pads' width slid across the unit (offset t
// along b = z x a, in offset_step_m steps). In that strip:
//   - the closing line must cross the unit's material (points within core_half_width_m of it);
//   - the descent depth comes from the highest point of the unit in the strip (the part the
//     fingers close on), as a fraction of its height, clamped;
//   - the fingers close on the unit's points that stand higher than the fingertips; their
//     extent along a is the width to span, and the grasp is centred on it (the fingers are
//     symmetric about the tool frame); where the pads first touch (the points at either end
//     of the span) must lie near the closing line, or the grasp twists the item away, and
//     spread across the pad (a face, not a corner, or the item slips);
//   - the open pads, width + 2 x margin apart, must come down on table or free space: no
//     seen point of any unit (the target's own included) under a pad higher than the
//     fingertips, nor under the palm higher than its bottom (gripper_geometry.h). The margin
//     starts at preferred_margin_m and shrinks to min_margin_m to fit between neighbours;
//   - where the pads land may be hidden from the camera behind a unit (scene.camera_B): what
//     is there is unknown, so the unseen fraction of the landing costs, a landing mostly
//     unseen is not clear, and an unseen landing point right beside another unit counts as
//     blocked;
// Feasible candidates are ranked by a cost: the distance from the unit's centroid to the
// closing line (tipping torque), the width against the opening, the turn away from the narrow
// axis, the margin given up, the first contacts' offset from the closing line and the unseen
// part of the landing. When none is feasible, the least blocked one is returned with the
// reason none was.
//
// Frames: base frame B, metres, radians.

#include <string>
#include <vector>

#include "perception/segmentation.h"

namespace singulate::planning {

struct SeenPointsGraspParams {
  int yaw_steps = 12;                  ///< closing directions over 180 deg
  double offset_step_m = 0.005;        ///< step of the closing line across the unit
  double core_half_width_m = 0.005;    ///< the closing line crosses material within this
  int min_core_points = 4;             ///< ...that many of the unit's points
  double contact_depth_m = 0.003;      ///< the pads first touch the points this close to the span's ends
  double max_contact_offset_m = 0.006; ///< ...whose mean lies at most this far across from the closing line
  double min_contact_width_m = 0.008;  ///< ...and which span at least this much across it at each end
  double preferred_margin_m = 0.015;   ///< each open pad's inner face beyond the width, preferred
  double min_margin_m = 0.003;         ///< ... and at least
  double pad_clearance_m = 0.002;      ///< points this close to a pad count as under it
  int max_blocking_points = 0;         ///< points under the pads tolerated as noise
  double grasp_depth_fraction = 0.5;   ///< tool frame at this fraction of the strip's height
  double min_grasp_height_m = 0.013;   ///< above the table, at least
  double max_grasp_height_m = 0.05;    ///< above the table, at most
  double centroid_cost_per_m = 100.0;  ///< cost of the centroid's distance from the closing line
  double width_cost = 1.0;             ///< cost of width / max opening
  double turn_cost = 0.3;              ///< cost of a 90 deg turn away from the narrow axis
  double margin_cost_per_m = 30.0;     ///< cost of margin given up below preferred_margin_m
  double contact_cost_per_m = 100.0;   ///< cost of the first contacts' offset from the closing line
  double unseen_landing_cost = 2.0;    ///< cost of pads landing wholly where the camera could not see
  double max_unseen_landing_fraction = 0.5;  ///< more of the landing unseen: not a clear grasp
  double visibility_cell_rad = 0.004;  ///< angular cell of the visibility map (2 Kinect pixels)
  double occlusion_margin_m = 0.01;    ///< a landing point is unseen behind a seen point this much nearer
  /// An unseen landing point within about this of another unit's points higher than the
  /// fingertips counts as blocked: hidden beside a unit, it is most likely more of it.
  double unseen_neighbour_radius_m = 0.006;

  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("yaw_steps", yaw_steps);
    f("offset_step_m", offset_step_m);
    f("core_half_width_m", core_half_width_m);
    f("min_core_points", min_core_points);
    f("contact_depth_m", contact_depth_m);
    f("max_contact_offset_m", max_contact_offset_m);
    f("min_contact_width_m", min_contact_width_m);
    f("contact_cost_per_m", contact_cost_per_m);
    f("unseen_landing_cost", unseen_landing_cost);
    f("max_unseen_landing_fraction", max_unseen_landing_fraction);
    f("visibility_cell_rad", visibility_cell_rad);
    f("occlusion_margin_m", occlusion_margin_m);
    f("unseen_neighbour_radius_m", unseen_neighbour_radius_m);
    f("preferred_margin_m", preferred_margin_m);
    f("min_margin_m", min_margin_m);
    f("pad_clearance_m", pad_clearance_m);
    f("max_blocking_points", max_blocking_points);
    f("centroid_cost_per_m", centroid_cost_per_m);
    f("width_cost", width_cost);
    f("turn_cost", turn_cost);
    f("margin_cost_per_m", margin_cost_per_m);
  }
};

/// One planned candidate, in the planner's terms.
struct SeenPointsGrasp {
  bool feasible = false;
  std::string why_not;  ///< why no candidate was feasible (empty when feasible)
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();  ///< grasp centre, base frame
  double tool_above_table_m = 0.0;                      ///< tool frame's height above the table
  double closing_yaw_rad = 0.0;                         ///< folded into [-pi/2, pi/2)
  double width_m = 0.0;                                 ///< extent the fingers close on
  double opening_m = 0.0;                               ///< gap the fingers open to
  /// Seen points under the pads or the palm; int max when no candidate got as far as the
  /// pads (every closing line missed the material, touched off the line or was too wide).
  int blocking_points = 0;
  double unseen_landing_fraction = 0.0;                 ///< of the pads' landing the camera could not see
  double cost = 0.0;
  int candidates = 0;  ///< candidates evaluated
};

/// Plans a grasp of `target` among the scene's units from the seen points (see above). The
/// target must have points; `max_opening_m` is the gripper's widest gap. When
/// `feasible_by_cost` is given it receives every feasible candidate, cheapest first (the
/// returned grasp is its front), for a caller that checks more than the camera can (reach).
SeenPointsGrasp planSeenPointsGrasp(const perception::SceneState& scene, const perception::SpatialUnit& target,
                                    const SeenPointsGraspParams& params, double max_opening_m,
                                    std::vector<SeenPointsGrasp>* feasible_by_cost = nullptr);

}  // namespace singulate::planning
