#include "planning/grasp_planner.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "common/yaml_fields.h"
#include "planning/gripper_geometry.h"
#include "planning/narrow_axis.h"

namespace singulate::planning {
namespace {

using perception::SceneState;
using perception::SpatialUnit;



// Where the open fingers come down, as the executor opens them (gripper_geometry.h): the
// pads' inner faces stop 1.5 cm beyond the unit's extent (the executor opens to the unit's
// width + 3 cm, at most fully).
constexpr double kFingerMarginM = 0.015;
constexpr double kFingerThicknessM = kPadThicknessM;
constexpr double kFingerWidthM = kPadWidthM;
constexpr double kFingerReachM = kFingertipReachM;
// Points this close to a pad count as under it (depth noise, the hand's tracking error).
constexpr double kPadClearanceM = 0.005;
// Closing directions tried: the narrow axis, then turned by +-15, +-30, ... 90 deg.
constexpr int kYawSteps = 12;

// Extent [lo, hi] of the hull along a unit direction.
std::pair<double, double> extentAlong(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& a) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : hull) {
    lo = std::min(lo, a.dot(v));
    hi = std::max(hi, a.dot(v));
  }
  return {lo, hi};
}

// A candidate closing direction: where the fingers land and what is under them.
struct FingerPlacement {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< closing axis, unit
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();    ///< grasp centre, base frame (x, y)
  double width_m = 0.0;                                   ///< the unit's extent along `direction`
  int blocked_points = 0;  ///< other units' points under the pads, higher than the fingertips reach down to
};

// The fingers close along `a` about the middle of the unit's extent along `a` (level with
// the centroid across it); counts the other units' points a descending pad would land on.
FingerPlacement placeFingers(const SceneState& scene, const SpatialUnit& target, const Eigen::Vector2d& a,
                             double fingertip_z_above_table, double max_opening_m) {
  FingerPlacement f;
  f.direction = a;
  const Eigen::Vector2d b(-a.y(), a.x());
  const auto [lo, hi] = extentAlong(target.footprint_B, a);
  f.width_m = hi - lo;
  const Eigen::Vector2d c = target.centroid_B.head<2>();
  f.centre_xy = c + (0.5 * (lo + hi) - a.dot(c)) * a;
  const double margin = std::max(0.0, std::min(kFingerMarginM, 0.5 * (max_opening_m - f.width_m)));
  // Each pad spans [inner, inner + thickness] outwards from the centre along a, +-width/2 across.
  const double inner = 0.5 * f.width_m + margin;
  for (const SpatialUnit& u : scene.units) {
    if (u.id == target.id) continue;
    for (Eigen::Index i = 0; i < u.points_B.rows(); ++i) {
      const Eigen::Vector3d p = u.points_B.row(i).transpose();
      const Eigen::Vector2d d = p.head<2>() - f.centre_xy;
      const double s = std::abs(a.dot(d)), t = std::abs(b.dot(d));
      if (s < inner - kPadClearanceM || s > inner + kFingerThicknessM + kPadClearanceM) continue;
      if (t > 0.5 * kFingerWidthM + kPadClearanceM) continue;
      if (p.z() - scene.table.zAt(p.head<2>()) > fingertip_z_above_table) ++f.blocked_points;
    }
  }
  return f;
}

}  // namespace

void GraspPlannerConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(pregrasp_height_m, 0.02, 0.3, "pregrasp_height_m", "m");
  s.check(grasp_depth_fraction > 0 && grasp_depth_fraction <= 1, "grasp_depth_fraction",
          fmt::format("must be in (0, 1], got {}", grasp_depth_fraction));
  s.checkRange(min_grasp_height_m, 0, 0.1, "min_grasp_height_m", "m");
  s.check(max_grasp_height_m >= min_grasp_height_m && max_grasp_height_m <= 0.3, "max_grasp_height_m",
          fmt::format("must be in [min_grasp_height_m = {}, 0.3] m, got {}", min_grasp_height_m, max_grasp_height_m));
  s.check(method == "seen_points" || method == "footprint" || method == "centroid", "method",
          fmt::format("must be seen_points, footprint or centroid, got '{}'", method));
  // Each reach check is a few inverse-kinematics solves: the range bounds their number per plan.
  s.check(max_reach_checks >= 0 && max_reach_checks <= 500, "max_reach_checks",
          fmt::format("must be in [0, 500], got {}", max_reach_checks));
  const SeenPointsGraspParams& sp = seen_points;
  ProblemScope in_seen_points(p, file, s.field("seen_points"));
  // The search's ranges bound its work: at most 72 directions x 500 offsets per unit.
  in_seen_points.check(sp.yaw_steps >= 1 && sp.yaw_steps <= 72, "yaw_steps",
                       fmt::format("must be in [1, 72], got {}", sp.yaw_steps));
  in_seen_points.check(sp.offset_step_m >= 0.001 && sp.offset_step_m <= 0.05, "offset_step_m",
                       fmt::format("must be in [0.001, 0.05] m, got {}", sp.offset_step_m));
  in_seen_points.check(sp.core_half_width_m > 0 && sp.core_half_width_m <= 0.02, "core_half_width_m",
                       fmt::format("must be in (0, 0.02] m, got {}", sp.core_half_width_m));
  in_seen_points.check(sp.min_core_points >= 1 && sp.min_core_points <= 1000, "min_core_points",
                       fmt::format("must be in [1, 1000], got {}", sp.min_core_points));
  in_seen_points.check(sp.contact_depth_m > 0 && sp.contact_depth_m <= 0.02, "contact_depth_m",
                       fmt::format("must be in (0, 0.02] m, got {}", sp.contact_depth_m));
  in_seen_points.check(sp.max_contact_offset_m >= 0 && sp.max_contact_offset_m <= 0.02, "max_contact_offset_m",
                       fmt::format("must be in [0, 0.02] m, got {}", sp.max_contact_offset_m));
  in_seen_points.check(
      sp.min_contact_width_m >= 0 && sp.min_contact_width_m <= kPadWidthM, "min_contact_width_m",
      fmt::format("must be in [0, {}] m (the pad's width), got {}", kPadWidthM, sp.min_contact_width_m));
  in_seen_points.check(sp.max_unseen_landing_fraction >= 0 && sp.max_unseen_landing_fraction <= 1,
                       "max_unseen_landing_fraction",
                       fmt::format("must be in [0, 1], got {}", sp.max_unseen_landing_fraction));
  in_seen_points.check(sp.visibility_cell_rad >= 0.001 && sp.visibility_cell_rad <= 0.05, "visibility_cell_rad",
                       fmt::format("must be in [0.001, 0.05] rad, got {}", sp.visibility_cell_rad));
  in_seen_points.check(sp.occlusion_margin_m >= 0 && sp.occlusion_margin_m <= 0.1, "occlusion_margin_m",
                       fmt::format("must be in [0, 0.1] m, got {}", sp.occlusion_margin_m));
  in_seen_points.check(sp.unseen_neighbour_radius_m >= 0.002 && sp.unseen_neighbour_radius_m <= 0.05,
                       "unseen_neighbour_radius_m",
                       fmt::format("must be in [0.002, 0.05] m, got {}", sp.unseen_neighbour_radius_m));
  in_seen_points.check(sp.min_margin_m > 0 && sp.min_margin_m <= 0.03, "min_margin_m",
                       fmt::format("must be in (0, 0.03] m, got {}", sp.min_margin_m));
  in_seen_points.check(
      sp.preferred_margin_m >= sp.min_margin_m && sp.preferred_margin_m <= 0.04, "preferred_margin_m",
      fmt::format("must be in [min_margin_m ({}), 0.04] m, got {}", sp.min_margin_m, sp.preferred_margin_m));
  in_seen_points.check(
      sp.pad_clearance_m >= 0 && sp.pad_clearance_m < sp.min_margin_m, "pad_clearance_m",
      fmt::format("must be in [0, min_margin_m ({})) m, so a pad never counts the unit it closes on, got {}",
                  sp.min_margin_m, sp.pad_clearance_m));
  in_seen_points.check(sp.max_blocking_points >= 0 && sp.max_blocking_points <= 1000, "max_blocking_points",
                       fmt::format("must be in [0, 1000], got {}", sp.max_blocking_points));
  for (const auto& [name, v] : {std::pair<const char*, double>{"centroid_cost_per_m", sp.centroid_cost_per_m},
                                {"width_cost", sp.width_cost},
                                {"turn_cost", sp.turn_cost},
                                {"margin_cost_per_m", sp.margin_cost_per_m},
                                {"contact_cost_per_m", sp.contact_cost_per_m},
                                {"unseen_landing_cost", sp.unseen_landing_cost}}) {
    in_seen_points.check(v >= 0 && v <= 1e4, name, fmt::format("must be in [0, 1e4], got {}", v));
  }
}

namespace {

// The plan of one seen-points candidate.
void applySeenPointsGrasp(const SceneState& scene, const SeenPointsGrasp& g, double max_opening_m, GraspPlan* plan) {
  plan->grasp_B << g.centre_xy, scene.table.zAt(g.centre_xy) + g.tool_above_table_m;
  plan->closing_yaw_rad = g.closing_yaw_rad;
  plan->unit_width_m = g.width_m;
  plan->opening_m = std::min(g.opening_m, max_opening_m);
}

// The plan as planned, with why the arm cannot reach it when a robot is asked and it cannot.
GraspPlan checkedReach(GraspPlan plan, const GraspPlannerConfig& config, const RobotInterface* robot) {
  if (robot && config.max_reach_checks > 0) plan.why_unreachable = robot->whyUnreachable(plan);
  return plan;
}

}  // namespace

GraspPlan planGrasp(const SceneState& scene, int target_id, const GraspPlannerConfig& config, double max_opening_m,
                    const RobotInterface* robot) {
  // Input contracts: a valid config, a known target with a footprint, a usable table plane.
  Problems problems;
  config.validate(&problems, "<config>", "grasp_planner");
  const SpatialUnit* target = scene.find(target_id);
  if (target == nullptr) {
    std::string ids;
    for (const SpatialUnit& u : scene.units) ids += (ids.empty() ? "" : ", ") + std::to_string(u.id);
    problems.add("<scene>", "target",
                 fmt::format("no unit with id {}; valid ids: {}", target_id,
                             ids.empty() ? "none (the scene has no units)" : ids));
  } else if (target->footprint_B.empty()) {
    problems.add("<scene>", "target", fmt::format("unit {} has an empty footprint", target_id));
  }
  if (!(scene.table.normal_B.z() > 1e-6)) {
    problems.add("<scene>", "table.normal_B",
                 fmt::format("must point up (z > 0), got z = {}", scene.table.normal_B.z()));
  }
  if (!(max_opening_m > 0)) {
    problems.add("<call>", "max_opening_m", fmt::format("must be positive, got {}", max_opening_m));
  }
  problems.throwIfAny();

  GraspPlan plan;
  plan.target_unit = target_id;
  plan.pregrasp_height_m = config.pregrasp_height_m;
  plan.unit_centroid_B = target->centroid_B;

  std::optional<SeenPointsGrasp> least_blocked;
  if (config.method == "seen_points" && target->size() > 0) {
    SeenPointsGraspParams params = config.seen_points;
    params.grasp_depth_fraction = config.grasp_depth_fraction;
    params.min_grasp_height_m = config.min_grasp_height_m;
    params.max_grasp_height_m = config.max_grasp_height_m;
    std::vector<SeenPointsGrasp> feasible;
    const SeenPointsGrasp g = planSeenPointsGrasp(scene, *target, params, max_opening_m, &feasible);
    spdlog::debug("grasp plan for unit {} from its {} seen points: {} of {} candidates; centre ({:.3f}, {:.3f}), "
                  "yaw {:.0f} deg, width {:.1f} mm, opening {:.1f} mm, tool {:.1f} mm above the table, {} points "
                  "under the pads, {:.0f} % of their landing unseen, cost {:.3f}{}",
                  target_id, target->size(), g.feasible ? "the best" : "none clear", g.candidates, g.centre_xy.x(),
                  g.centre_xy.y(), g.closing_yaw_rad * 180 / M_PI, 1000 * g.width_m, 1000 * g.opening_m,
                  1000 * g.tool_above_table_m, g.blocking_points, 100 * g.unseen_landing_fraction, g.cost, g.why_not.empty() ? "" : ": " + g.why_not);
    if (g.feasible) {
      applySeenPointsGrasp(scene, g, max_opening_m, &plan);
      if (!robot || config.max_reach_checks == 0) return plan;
      // The cheapest clear candidate the arm reaches.
      const std::size_t checks = std::min(feasible.size(), static_cast<std::size_t>(config.max_reach_checks));
      std::string why_cheapest;
      for (std::size_t k = 0; k < checks; ++k) {
        GraspPlan candidate = plan;
        applySeenPointsGrasp(scene, feasible[k], max_opening_m, &candidate);
        const std::string why = robot->whyUnreachable(candidate);
        if (why.empty()) {
          if (k > 0) {
            spdlog::debug(
                "grasp plan for unit {}: the {} cheapest clear candidates are out of the arm's reach; "
                "taking the next, at ({:.3f}, {:.3f}), yaw {:.0f} deg",
                target_id, k, feasible[k].centre_xy.x(), feasible[k].centre_xy.y(),
                feasible[k].closing_yaw_rad * 180 / M_PI);
          }
          return candidate;
        }
        if (k == 0) why_cheapest = why;
      }
      plan.why_unreachable =
          fmt::format("none of the {} cheapest of {} clear grasps is in the arm's reach (the cheapest: {})", checks,
                      feasible.size(), why_cheapest);
      return plan;
    }
    // None clear: the least blocked seen-points candidate or the footprint plan, whichever
    // puts fewer seen points under its pads (below), with the reason.
    plan.why_not_clear = g.why_not;
    if (g.candidates > 0 && g.blocking_points < std::numeric_limits<int>::max()) least_blocked = g;
  }

  // Depth: set by the unit's height, clamped.
  const double above = std::clamp(config.grasp_depth_fraction * target->height_m, config.min_grasp_height_m,
                                  config.max_grasp_height_m);

  // Closing direction: across the footprint's narrowest extent, unless a finger would come
  // down on a neighbour there. In a pile that is the usual cause of an empty grasp: a pad
  // lands on the neighbour's top and the hand closes there, often above the target's top,
  // and the same blocked plan comes back grasp after grasp. So turn the closing axis in
  // steps away from the narrow one and take the first direction whose pads are clear and
  // whose extent the gripper spans; none clear: the least blocked.
  const NarrowAxis axis = narrowAxis(target->footprint_B);
  const double base_yaw = std::atan2(axis.direction.y(), axis.direction.x());
  const double fingertip_z = above - kFingerReachM;
  FingerPlacement best;
  bool have_best = false;
  int narrow_blocked = 0, turned_deg = 0;
  const bool avoid_neighbours = config.method != "centroid";
  const int yaw_steps = avoid_neighbours ? kYawSteps : 1;
  for (int k = 0; k < yaw_steps; ++k) {
    // 0, +15, -15, +30, -30, ..., +90 deg (the sign of a direction does not matter).
    const int step = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
    const double yaw = base_yaw + step * M_PI / kYawSteps;
    const FingerPlacement f =
        placeFingers(scene, *target, Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), fingertip_z, max_opening_m);
    if (k == 0) narrow_blocked = f.blocked_points;
    if (k > 0 && f.width_m > max_opening_m) continue;  // only the narrow axis is tried on a too-wide unit
    if (!have_best || f.blocked_points < best.blocked_points) {
      best = f;
      have_best = true;
      turned_deg = step * 180 / kYawSteps;
    }
    if (best.blocked_points == 0) break;
  }
  if (narrow_blocked > 0) {
    spdlog::debug("grasp plan for unit {}: {} points of other units under the fingers across the narrow axis; "
                  "closing axis turned {} deg, {} points under the fingers there",
                  target_id, narrow_blocked, turned_deg, best.blocked_points);
  }
  // Position: above the middle of the unit's extent along the closing axis, level with the
  // centroid across it, so both fingers clear the seen extent by the same margin.
  if (!avoid_neighbours) best.centre_xy = target->centroid_B.head<2>();
  if (least_blocked && least_blocked->blocking_points < best.blocked_points) {
    applySeenPointsGrasp(scene, *least_blocked, max_opening_m, &plan);
    return checkedReach(plan, config, robot);
  }
  plan.grasp_B << best.centre_xy, scene.table.zAt(best.centre_xy) + above;
  // Yaw folded into [-pi/2, pi/2) since the two fingers make the direction's sign irrelevant.
  double yaw = std::atan2(best.direction.y(), best.direction.x());
  if (yaw >= M_PI / 2) yaw -= M_PI;
  if (yaw < -M_PI / 2) yaw += M_PI;
  plan.closing_yaw_rad = yaw;
  plan.unit_width_m = best.width_m;
  plan.wider_than_gripper = best.width_m > max_opening_m;
  return checkedReach(plan, config, robot);
}

}  // namespace singulate::planning
