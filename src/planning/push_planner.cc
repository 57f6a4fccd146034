#include "planning/push_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/polygon.h"
#include "common/yaml_fields.h"
#include "perception/surface_levels.h"

namespace singulate::planning {
namespace {

using Polygon = Polygon2d;
using perception::SceneState;
using perception::SpatialUnit;

constexpr double kDegToRad = M_PI / 180.0;
// Geometric tolerance for "on the boundary" and parallel-edge tests, metres.
constexpr double kEps = 1e-9;

// Separating-axis test: do two convex polygons overlap (touching counts)?
bool convexOverlap(const Polygon& a, const Polygon& b) {
  auto separated = [](const Polygon& p, const Polygon& q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d e = p[(i + 1) % p.size()] - p[i];
      if (e.norm() < kEps) continue;
      const Eigen::Vector2d axis(-e.y(), e.x());
      double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin, qmin = pmin, qmax = -pmin;
      for (const auto& v : p) pmin = std::min(pmin, axis.dot(v)), pmax = std::max(pmax, axis.dot(v));
      for (const auto& v : q) qmin = std::min(qmin, axis.dot(v)), qmax = std::max(qmax, axis.dot(v));
      if (pmax < qmin || qmax < pmin) return true;
    }
    return false;
  };
  if (a.empty() || b.empty()) return false;
  return !separated(a, b) && !separated(b, a);
}

// Smallest t >= 0 at which the ray p + t*d enters `poly` across one of its edges; infinity if none.
// Only entering crossings count, so a ray leaving a polygon it starts in is not a hit. A
// 2-vertex footprint (a segment) is hit from either side.
double rayEnter(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const Polygon& poly) {
  double best = std::numeric_limits<double>::infinity();
  if (poly.size() < 2) return best;
  const double s = orientation(poly);
  const std::size_t edges = poly.size() == 2 ? 1 : poly.size();
  for (std::size_t i = 0; i < edges; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - a;
    const Eigen::Vector2d outward = s * Eigen::Vector2d(e.y(), -e.x());
    if (poly.size() > 2 && d.dot(outward) >= 0) continue;  // leaving or grazing
    const double denom = cross2(d, e);
    if (std::abs(denom) < kEps * kEps) continue;  // parallel
    const Eigen::Vector2d ap = a - p;
    const double t = cross2(ap, e) / denom;
    const double u = cross2(ap, d) / denom;
    if (t >= -kEps && u >= -kEps && u <= 1.0 + kEps) best = std::min(best, std::max(t, 0.0));
  }
  return best;
}

// Free distance the target footprint can translate along unit direction d before it
// touches `other`: the exact first vertex-edge contact of two convex polygons, i.e. the
// target's vertices cast along d against the other's edges and the other's vertices cast
// along -d against the target's edges. Footprints that already overlap give 0 when d points
// toward the other unit (the contact is already there) and the cast distance otherwise.
double translationClearance(const Polygon& target, const Eigen::Vector2d& target_c, const SpatialUnit& other,
                            const Eigen::Vector2d& d) {
  const Polygon& o = other.footprint_B;
  if (o.empty()) return std::numeric_limits<double>::infinity();
  if (convexOverlap(target, o) && d.dot(other.centroid_B.head<2>() - target_c) > 0) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& v : target) best = std::min(best, rayEnter(v, d, o));
  for (const auto& w : o) best = std::min(best, rayEnter(w, -d, target));
  return best;
}

// How far the footprint can translate along d before a vertex leaves the workspace box: beyond
// its edge the camera sees nothing, so the edge counts as an obstacle.
double workspaceClearance(const SceneState& scene, const Polygon& footprint, const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& v : footprint) {
    for (int a = 0; a < 2; ++a) {
      if (std::abs(d[a]) < kEps) continue;
      const double edge = d[a] > 0 ? scene.workspace_max_B[a] : scene.workspace_min_B[a];
      best = std::min(best, (edge - v[a]) / d[a]);
    }
  }
  return best;
}

// Free distance ahead of the target along d, up to `horizon`: to the nearest other unit, to the
// workspace's edge, and to where its centroid would come within `reach_margin_m` of the edge of
// the arm's `reach` (unbounded by default).
double clearanceAlong(const SceneState& scene, const SpatialUnit& target, const Eigen::Vector2d& d, double horizon,
                      const TableReach& reach = {}, double reach_margin_m = 0.0,
                      double reach_footprint_margin_m = -1.0) {
  double best = std::min(horizon, workspaceClearance(scene, target.footprint_B, d));
  best = std::min(best, reach.freeDistance(target.centroid_B.head<2>(), d, reach_margin_m, horizon));
  if (reach_footprint_margin_m >= 0 && reach.bounded()) {
    for (const Eigen::Vector2d& v : target.footprint_B) {
      best = std::min(best, reach.freeDistance(v, d, reach_footprint_margin_m, horizon));
    }
  }
  const Eigen::Vector2d c = target.centroid_B.head<2>();
  for (const SpatialUnit& u : scene.units) {
    if (u.id == target.id) continue;
    best = std::min(best, translationClearance(target.footprint_B, c, u, d));
  }
  return std::max(best, 0.0);
}

// `n` points evenly spaced by arc length along the closed polygon, the first at vertex 0.
std::vector<Eigen::Vector2d> samplePerimeter(const Polygon& poly, int n) {
  std::vector<Eigen::Vector2d> out;
  double perimeter = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) perimeter += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  if (perimeter < kEps || n <= 0) return out;
  std::size_t edge = 0;
  double edge_start = 0.0;  // arc length at the start of `edge`
  for (int k = 0; k < n; ++k) {
    const double s = perimeter * k / n;
    double len = (poly[(edge + 1) % poly.size()] - poly[edge]).norm();
    while (edge + 1 < poly.size() && edge_start + len < s) {
      edge_start += len;
      ++edge;
      len = (poly[(edge + 1) % poly.size()] - poly[edge]).norm();
    }
    const double u = len < kEps ? 0.0 : std::clamp((s - edge_start) / len, 0.0, 1.0);
    out.push_back(poly[edge] + u * (poly[(edge + 1) % poly.size()] - poly[edge]));
  }
  return out;
}

// Why the arm could not act on the target after `plan` moved it by the plan's length:
// a grasp at its new centroid (reach_margin_m further from the robot), and a push back
// from just beyond its new leading edge. Empty when both are reachable.
std::string whyPushStrandsTarget(const RobotInterface& robot, const SpatialUnit& target, const PushPlan& plan,
                                 const PushPlannerConfig& config) {
  const Eigen::Vector2d d = plan.direction_B.head<2>();
  const Eigen::Vector2d c = target.centroid_B.head<2>() + plan.length_m * d;
  const Eigen::Vector2d away = c.norm() > kEps ? Eigen::Vector2d(c.normalized()) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d c_grasp = c + config.reach_margin_m * away;
  GraspPlan grasp;  // pre-grasp at kDefaultPregraspHeightM: the grasp planner's config is not known here
  grasp.target_unit = target.id;
  grasp.grasp_B = Eigen::Vector3d(c_grasp.x(), c_grasp.y(), plan.start_B.z());
  grasp.closing_yaw_rad = std::atan2(d.y(), d.x());
  if (std::string why = robot.whyUnreachable(grasp); !why.empty()) return "a grasp after it: " + why;
  double lead = 0.0;  // the footprint's extent ahead of its centroid along d
  for (const Eigen::Vector2d& v : target.footprint_B) lead = std::max(lead, d.dot(v - target.centroid_B.head<2>()));
  PushPlan back = plan;
  const Eigen::Vector2d back_start = c + (lead + config.start_offset_m) * d;
  back.start_B = Eigen::Vector3d(back_start.x(), back_start.y(), plan.start_B.z());
  back.direction_B = -plan.direction_B;
  back.approach_m = config.start_offset_m;
  if (std::string why = robot.whyUnreachable(back); !why.empty()) return "a push back after it: " + why;
  return {};
}

// One candidate push line of planPush from a boundary point: its direction, the gripper's
// start start_offset_m behind the point, and the distance from the point to the one the line
// aims at.
struct CandidateLine {
  Eigen::Vector2d d, start;
  double to_aim_m = 0.0;
};

// planPush's candidate from boundary sample number `k`: the push from that point toward
// `centre_xy_B` (the centroid, or the upper part's centre) or, with aim_offset_m > 0, toward a
// point aim_offset_m beside it, square to the line from the sample to the centre, to the right
// for even k and to the left for odd k. Returns false for a sample at the aim point (no direction).
bool candidateFrom(const Eigen::Vector2d& centre_xy_B, const Eigen::Vector2d& boundary, int k, double aim_offset_m,
                   double start_offset_m, CandidateLine* line) {
  const Eigen::Vector2d to_centre = centre_xy_B - boundary;
  if (to_centre.norm() < 1e-6) return false;
  const Eigen::Vector2d left = Eigen::Vector2d(-to_centre.y(), to_centre.x()).normalized();
  const Eigen::Vector2d to_aim = to_centre + (k % 2 == 0 ? -1.0 : 1.0) * aim_offset_m * left;
  line->to_aim_m = to_aim.norm();
  if (line->to_aim_m < 1e-6) return false;
  line->d = to_aim / line->to_aim_m;
  line->start = boundary - start_offset_m * line->d;
  return true;
}

// Whether the gripper can stand at `start` (table-plane x, y) for a push of `target`: clear of
// every other unit's footprint by gripper_clearance_m. The ids of the units too near go to
// `blocking` (each once) when given.
bool startIsClear(const SceneState& scene, int target_id, const Eigen::Vector2d& start, const PushPlannerConfig& config,
                  std::vector<int>* blocking = nullptr) {
  bool clear = true;
  for (const SpatialUnit& u : scene.units) {
    if (u.id == target_id || distanceToConvexPolygon(start, u.footprint_B) >= config.gripper_clearance_m) continue;
    clear = false;
    if (blocking == nullptr) break;
    if (std::find(blocking->begin(), blocking->end(), u.id) == blocking->end()) blocking->push_back(u.id);
  }
  return clear;
}

// Height above the table of what the gripper meets first when it pushes from `boundary` along
// d: the highest of the target's points within contact_band_m of the push line and less than
// contact_depth_m past the boundary point. A unit of several items at several heights (a box
// on another, an L beside a tall box) is met by the part at its near side, and a push at half
// the unit's overall height passed over that part and moved nothing. The whole unit's height
// when no point falls in the band (a sparse or hand-built unit).
double contactHeight(const SceneState& scene, const SpatialUnit& target, const Eigen::Vector2d& boundary,
                     const Eigen::Vector2d& d, const PushPlannerConfig& config) {
  double highest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < target.size(); ++i) {
    const Eigen::Vector3d p = target.points_B.row(i).transpose();
    const Eigen::Vector2d r = p.head<2>() - boundary;
    const double along = d.dot(r);
    if (along < -config.contact_band_m || along > config.contact_depth_m) continue;
    if (std::abs(cross2(d, r)) > config.contact_band_m) continue;
    highest = std::max(highest, scene.table.height(p));
  }
  return std::isfinite(highest) ? std::min(highest, target.height_m) : target.height_m;
}

// The part of a unit that a push above its lower part meets (upper_part_min_step_m).
struct UpperPart {
  Eigen::Vector2d centre_xy_B = Eigen::Vector2d::Zero();  ///< the highest level's centre
  double radius_m = 0.0;                                  ///< of a disc of the highest level's area
  double tool_height_m = 0.0;                             ///< the push's tool point above the table
};

// The target's upper part, or nothing when its top has no step of upper_part_min_step_m.
std::optional<UpperPart> upperPart(const SceneState& scene, const SpatialUnit& target,
                                   const PushPlannerConfig& config) {
  if (config.upper_part_min_step_m <= 0) return std::nullopt;
  const perception::SurfaceLevels levels = perception::surfaceLevels(target, scene.table, {});
  if (levels.levels < 2 || levels.highest_m - levels.next_below_m < config.upper_part_min_step_m) return std::nullopt;
  UpperPart upper;
  upper.centre_xy_B = levels.highest_xy_B;
  upper.radius_m = std::sqrt(levels.highest_area_m2 / M_PI);
  upper.tool_height_m = std::max(levels.next_below_m + config.upper_part_clearance_m, config.min_push_height_m);
  return upper;
}

std::string validIds(const SceneState& scene) {
  std::string ids;
  for (const SpatialUnit& u : scene.units) ids += (ids.empty() ? "" : ", ") + std::to_string(u.id);
  return ids.empty() ? "none (the scene has no units)" : ids;
}

// The planners' input contracts: a valid config, a known target, a usable table plane and
// avoid directions with a horizontal part. Returns the target, and the avoid directions'
// horizontal parts of unit length in `avoid`; throws InputError naming every problem.
const SpatialUnit& checkPlanInputs(const SceneState& scene, int target_id, const PushPlannerConfig& config,
                                   const std::vector<Eigen::Vector3d>& avoid_directions_B,
                                   std::vector<Eigen::Vector2d>* avoid) {
  Problems problems;
  config.validate(&problems, "<config>", "push_planner");
  const SpatialUnit* target = scene.find(target_id);
  if (target == nullptr) {
    problems.add("<scene>", "target",
                 fmt::format("no unit with id {}; valid ids: {}", target_id, validIds(scene)));
  }
  if (!(scene.table.normal_B.z() > 1e-6)) {
    problems.add("<scene>", "table.normal_B",
                 fmt::format("must point up (z > 0), got z = {}", scene.table.normal_B.z()));
  }
  avoid->clear();
  for (std::size_t i = 0; i < avoid_directions_B.size(); ++i) {
    const Eigen::Vector2d a = avoid_directions_B[i].head<2>();
    if (!a.allFinite() || a.norm() < 1e-9) {
      problems.add("<call>", fmt::format("avoid_directions_B[{}]", i),
                   fmt::format("needs a finite, non-zero horizontal part, got ({}, {}, {})", avoid_directions_B[i].x(),
                               avoid_directions_B[i].y(), avoid_directions_B[i].z()));
    } else {
      avoid->push_back(a.normalized());
    }
  }
  problems.throwIfAny();
  return *target;
}

}  // namespace

void PushPlannerConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(boundary_samples, 3, 360, "boundary_samples");
  s.checkRange(min_push_length_m, 0.001, 0.1, "min_push_length_m", "m");
  s.check(
      clearance_margin_m >= -1 && clearance_margin_m <= 0.05, "clearance_margin_m",
      fmt::format("must be in [-1, 0.05] m (negative: the length ignores the clearance), got {}", clearance_margin_m));
  s.check(max_push_length_m >= min_push_length_m, "max_push_length_m",
          fmt::format("must be at least min_push_length_m ({}), got {}", min_push_length_m, max_push_length_m));
  s.check(push_height_fraction > 0 && push_height_fraction <= 1, "push_height_fraction",
          fmt::format("must be in (0, 1], got {}", push_height_fraction));
  s.checkRange(min_push_height_m, 0, 0.1, "min_push_height_m", "m");
  s.checkRange(gripper_clearance_m, 0, 1, "gripper_clearance_m", "m");
  s.checkRange(start_offset_m, 0.001, 0.2, "start_offset_m", "m");
  s.checkRange(clearance_horizon_m, 0.001, 2, "clearance_horizon_m", "m");
  s.checkRange(backward_weight, 0, 100, "backward_weight");
  s.checkRange(reach_margin_m, 0, 0.2, "reach_margin_m", "m");
  s.check(repeat_penalty_angle_deg >= 0 && repeat_penalty_angle_deg <= 180, "repeat_penalty_angle_deg",
          fmt::format("must be in [0, 180], got {}", repeat_penalty_angle_deg));
  s.checkRange(repeat_penalty_m, 0, 10, "repeat_penalty_m", "m");
  s.check(inward_reach_out_m >= 0 && inward_reach_out_m <= 0.2, "inward_reach_out_m",
          fmt::format("must be in [0, 0.2] m, got {}", inward_reach_out_m));
  s.check(inward_push_length_m > 0 && inward_push_length_m <= 0.2, "inward_push_length_m",
          fmt::format("must be in (0, 0.2] m, got {}", inward_push_length_m));
  s.check(contact_band_m >= 0 && contact_band_m <= 0.1, "contact_band_m",
          fmt::format("must be in [0, 0.1] m (0: the unit's whole height), got {}", contact_band_m));
  s.check(contact_depth_m > 0 && contact_depth_m <= 0.2, "contact_depth_m",
          fmt::format("must be in (0, 0.2] m, got {}", contact_depth_m));
  s.check(reach_keep_margin_m >= 0 && reach_keep_margin_m <= 0.2, "reach_keep_margin_m",
          fmt::format("must be in [0, 0.2] m, got {}", reach_keep_margin_m));
  s.check(reach_keep_footprint_margin_m >= -1 && reach_keep_footprint_margin_m <= 0.2, "reach_keep_footprint_margin_m",
          fmt::format("must be in [-1, 0.2] m (negative: the footprint is not kept in reach), got {}",
                      reach_keep_footprint_margin_m));
  s.check(aim_offset_m >= 0 && aim_offset_m <= 0.05, "aim_offset_m",
          fmt::format("must be in [0, 0.05] m (0: every push through the centroid), got {}", aim_offset_m));
  s.check(upper_part_min_step_m >= 0 && upper_part_min_step_m <= 0.2, "upper_part_min_step_m",
          fmt::format("must be in [0, 0.2] m (0: no pushes of the upper part), got {}", upper_part_min_step_m));
  s.checkRange(upper_part_clearance_m, 0, 0.1, "upper_part_clearance_m", "m");
}

PushPlanResult planPush(const SceneState& scene, int target_id, const PushPlannerConfig& config,
                        const std::vector<Eigen::Vector3d>& avoid_directions_B, const RobotInterface* robot) {
  std::vector<Eigen::Vector2d> avoid;
  const SpatialUnit* target = &checkPlanInputs(scene, target_id, config, avoid_directions_B, &avoid);

  PushPlanResult result;
  result.plan.target_unit = target_id;
  const Polygon& footprint = target->footprint_B;
  const double cos_repeat = std::cos(config.repeat_penalty_angle_deg * kDegToRad);
  const bool check_reach = robot != nullptr && config.check_reach;
  const TableReach table_reach = check_reach && config.keep_in_reach ? robot->tableReach() : TableReach{};

  // Where the pushes aim: the centroid, or the upper part's centre above the lower part's top.
  const std::optional<UpperPart> upper = upperPart(scene, *target, config);
  const Eigen::Vector2d aim_centre_B = upper ? upper->centre_xy_B : Eigen::Vector2d(target->centroid_B.head<2>());

  // Candidates: pushes from evenly spaced boundary points through (or beside) the aim's centre.
  const std::vector<Eigen::Vector2d> samples = samplePerimeter(footprint, config.boundary_samples);
  int inside_target = 0, near_other = 0;
  std::vector<int> blocking_ids;
  struct Candidate {
    double score;
    PushPlan plan;
  };
  std::vector<Candidate> clear_candidates;
  for (int k = 0; k < static_cast<int>(samples.size()); ++k) {
    CandidateLine line;
    if (!candidateFrom(aim_centre_B, samples[k], k, config.aim_offset_m, config.start_offset_m, &line))
      continue;  // no direction
    ++result.candidates_considered;
    const Eigen::Vector2d& d = line.d;
    const Eigen::Vector2d& start = line.start;

    // The gripper starts behind the boundary point; it must be outside the target and clear of the others.
    if (insideConvex(footprint, start, -1e-6)) {
      ++inside_target;
      continue;
    }
    if (!startIsClear(scene, target_id, start, config, &blocking_ids)) {
      ++near_other;
      continue;
    }
    ++result.candidates_feasible;

    // Score: room ahead, little room behind (the target moves away from its neighbours),
    // minus a penalty for repeating an earlier direction.
    const double forward = clearanceAlong(scene, *target, d, config.clearance_horizon_m, table_reach,
                                          config.reach_keep_margin_m, config.reach_keep_footprint_margin_m);
    const double backward = clearanceAlong(scene, *target, -d, config.clearance_horizon_m, table_reach,
                                           config.reach_keep_margin_m, config.reach_keep_footprint_margin_m);
    double score = forward - config.backward_weight * backward;
    for (const Eigen::Vector2d& a : avoid) {
      if (d.dot(a) >= cos_repeat - 1e-12) {
        score -= config.repeat_penalty_m;
        break;
      }
    }
    PushPlan plan;
    plan.target_unit = target_id;
    plan.direction_B = Eigen::Vector3d(d.x(), d.y(), 0.0);
    double max_length = config.max_push_length_m;
    if (config.clearance_margin_m >= 0) {
      max_length = std::clamp(forward - config.clearance_margin_m, config.min_push_length_m, max_length);
    }
    plan.length_m = std::clamp(line.to_aim_m, config.min_push_length_m, max_length);
    plan.approach_m = config.start_offset_m;  // free travel from the start to the boundary point
    double above = 0.0;
    if (upper) {
      // Over the lower part to the upper one's near edge (its level taken as a disc).
      plan.upper_part = true;
      plan.approach_m += std::max(0.0, line.to_aim_m - upper->radius_m);
      above = upper->tool_height_m;
    } else {
      const double contact =
          config.contact_band_m > 0 ? contactHeight(scene, *target, samples[k], d, config) : target->height_m;
      above = std::max(config.push_height_fraction * contact, config.min_push_height_m);
    }
    plan.start_B = Eigen::Vector3d(start.x(), start.y(), scene.table.zAt(start) + above);
    plan.forward_clearance_m = forward;
    plan.backward_clearance_m = backward;
    clear_candidates.push_back({score, plan});
  }

  // Best score first; stable, so ties go to the earlier sample and the plan is deterministic.
  std::stable_sort(clear_candidates.begin(), clear_candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::string first_unreachable;
  bool found = false;
  for (const Candidate& candidate : clear_candidates) {
    if (check_reach) {
      std::string why = robot->whyUnreachable(candidate.plan);
      if (!why.empty()) why = "the push: " + why;
      if (why.empty()) why = whyPushStrandsTarget(*robot, *target, candidate.plan, config);
      if (!why.empty()) {
        ++result.candidates_unreachable;
        if (first_unreachable.empty()) first_unreachable = why;
        continue;
      }
    }
    result.plan = candidate.plan;
    found = true;
    break;
  }

  if (!found && !clear_candidates.empty()) {
    result.status = PlanStatus::kNoFeasiblePlan;
    result.reason = fmt::format("all {} clear candidate pushes are out of the arm's reach (the best: {})",
                                clear_candidates.size(), first_unreachable);
  } else if (!found) {
    result.status = PlanStatus::kNoFeasiblePlan;
    if (result.candidates_considered == 0) {
      result.reason = fmt::format("unit {} has a degenerate footprint ({} vertices): no boundary point to push from",
                                  target_id, footprint.size());
    } else {
      std::string ids;
      for (int id : blocking_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
      result.reason = fmt::format(
          "all {} candidate starts are blocked: {} within gripper_clearance_m ({} m) of unit(s) {}, {} inside the "
          "target's footprint",
          result.candidates_considered, near_other, config.gripper_clearance_m, ids.empty() ? "-" : ids,
          inside_target);
    }
  }
  return result;
}

PushRoom pushRoom(const SceneState& scene, int target_id, const PushPlannerConfig& config) {
  std::vector<Eigen::Vector2d> avoid;
  const SpatialUnit& target = checkPlanInputs(scene, target_id, config, {}, &avoid);
  PushRoom room;
  const std::vector<Eigen::Vector2d> samples = samplePerimeter(target.footprint_B, config.boundary_samples);
  for (int k = 0; k < static_cast<int>(samples.size()); ++k) {
    CandidateLine line;
    if (!candidateFrom(target.centroid_B.head<2>(), samples[k], k, 0.0, config.start_offset_m, &line)) continue;
    if (insideConvex(target.footprint_B, line.start, -1e-6) || !startIsClear(scene, target_id, line.start, config)) {
      continue;
    }
    ++room.clear_starts;
    room.most_room_ahead_m =
        std::max(room.most_room_ahead_m, clearanceAlong(scene, target, line.d, config.clearance_horizon_m));
  }
  return room;
}

int clearPushStarts(const SceneState& scene, int target_id, const PushPlannerConfig& config) {
  return pushRoom(scene, target_id, config).clear_starts;
}

PushPlanResult planInwardPush(const SceneState& scene, int target_id, const PushPlannerConfig& config,
                              const std::vector<Eigen::Vector3d>& avoid_directions_B, const RobotInterface* robot) {
  std::vector<Eigen::Vector2d> avoid;
  const SpatialUnit* target = &checkPlanInputs(scene, target_id, config, avoid_directions_B, &avoid);

  // The inward normal of every box side within kEdgeTouchM of the footprint.
  constexpr double kEdgeTouchM = 0.01;
  const Polygon& footprint = target->footprint_B;
  Eigen::Vector2d inward = Eigen::Vector2d::Zero();
  for (int a = 0; a < 2; ++a) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector2d& v : footprint) lo = std::min(lo, v[a]), hi = std::max(hi, v[a]);
    if (lo <= scene.workspace_min_B[a] + kEdgeTouchM) inward[a] += 1.0;
    if (hi >= scene.workspace_max_B[a] - kEdgeTouchM) inward[a] -= 1.0;
  }
  PushPlanResult result;
  result.plan.target_unit = target_id;
  if (inward.norm() < kEps) {
    result.status = PlanStatus::kNoFeasiblePlan;
    result.reason = footprint.empty() ? "the unit has no footprint"
                                      : "the unit does not touch a side of the workspace (or touches opposite sides)";
    return result;
  }
  inward.normalize();

  const Eigen::Vector2d centroid = target->centroid_B.head<2>();
  const double above = std::max(config.push_height_fraction * target->height_m, config.min_push_height_m);
  const bool check_reach = robot != nullptr && config.check_reach;
  const double cos_repeat = std::cos(config.repeat_penalty_angle_deg * kDegToRad);
  std::string first_rejection;
  for (double turn_deg : {0.0, 20.0, -20.0, 40.0, -40.0}) {
    const double t = turn_deg * kDegToRad;
    const Eigen::Vector2d d(std::cos(t) * inward.x() - std::sin(t) * inward.y(),
                            std::sin(t) * inward.x() + std::cos(t) * inward.y());
    ++result.candidates_considered;
    const bool tried =
        std::any_of(avoid.begin(), avoid.end(), [&](const Eigen::Vector2d& a) { return d.dot(a) > cos_repeat + 1e-12; });
    if (tried) {
      if (first_rejection.empty()) first_rejection = fmt::format("{:+.0f} deg: failed before", turn_deg);
      continue;
    }
    double rear = 0.0;  // the seen footprint's extent behind its centroid along d
    for (const Eigen::Vector2d& v : footprint) rear = std::max(rear, -d.dot(v - centroid));
    const double approach = config.inward_reach_out_m + config.start_offset_m;
    const Eigen::Vector2d start = centroid - (rear + approach) * d;
    std::string blocked;
    std::vector<int> blocking;
    if (!startIsClear(scene, target_id, start, config, &blocking)) {
      blocked = fmt::format("the start is within gripper_clearance_m of unit {}", blocking.front());
    }
    PushPlan plan;
    plan.target_unit = target_id;
    plan.direction_B = Eigen::Vector3d(d.x(), d.y(), 0.0);
    plan.approach_m = approach;
    plan.length_m = config.inward_push_length_m;
    plan.start_B = Eigen::Vector3d(start.x(), start.y(), scene.table.zAt(start) + above);
    plan.forward_clearance_m = clearanceAlong(scene, *target, d, config.clearance_horizon_m);
    plan.backward_clearance_m = 0.0;
    if (blocked.empty()) ++result.candidates_feasible;
    if (blocked.empty() && check_reach) {
      blocked = robot->whyUnreachable(plan);
      if (!blocked.empty()) ++result.candidates_unreachable;
    }
    if (blocked.empty()) {
      result.plan = plan;
      return result;
    }
    if (first_rejection.empty()) first_rejection = fmt::format("{:+.0f} deg: {}", turn_deg, blocked);
  }
  result.status = PlanStatus::kNoFeasiblePlan;
  result.reason = fmt::format("no inward push within 40 degrees of the edge's normal is clear and reachable (first: {})",
                              first_rejection);
  return result;
}

}  // namespace singulate::planning
