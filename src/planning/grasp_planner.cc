#include "planning/grasp_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/yaml_fields.h"

namespace singulate::planning {
namespace {

using perception::SceneState;
using perception::SpatialUnit;

// Height of the table surface under (x, y): solves n·p + d = 0 for z.
double tableZ(const perception::TablePlane& table, const Eigen::Vector2d& p_xy) {
  const Eigen::Vector3d& n = table.normal_B;
  return -(table.offset + n.x() * p_xy.x() + n.y() * p_xy.y()) / n.z();
}

struct NarrowAxis {
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  ///< unit, across the footprint's narrowest extent
  double width_m = 0.0;                                   ///< extent of the footprint along `direction`
};

// Exact minimum width of a convex polygon: the minimum-width strip is flush with one of the
// hull's edges (rotating-calipers argument), so for each edge take the extent of the
// vertices along its normal and keep the smallest. O(n^2), fine for hull sizes.
NarrowAxis narrowAxis(const std::vector<Eigen::Vector2d>& hull) {
  NarrowAxis best;
  if (hull.size() < 2) return best;  // a point: zero width, any direction
  best.width_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-12) continue;
    const Eigen::Vector2d n = Eigen::Vector2d(-e.y(), e.x()).normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : hull) {
      lo = std::min(lo, n.dot(v));
      hi = std::max(hi, n.dot(v));
    }
    // Strictly smaller: ties (e.g. a square) keep the first edge, so the result is deterministic.
    if (hi - lo < best.width_m - 1e-12) {
      best.width_m = hi - lo;
      best.direction = n;
    }
  }
  if (!std::isfinite(best.width_m)) best = NarrowAxis{};  // every vertex coincides
  return best;
}

}  // namespace

void GraspPlannerConfig::load(YamlFields& y) {
  y.read("pregrasp_height_m", &pregrasp_height_m);
  y.read("grasp_depth_fraction", &grasp_depth_fraction);
  y.read("min_grasp_height_m", &min_grasp_height_m);
  y.read("max_grasp_height_m", &max_grasp_height_m);
}

void GraspPlannerConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path.empty() ? std::string(name) : path + "." + name; };
  p->check(pregrasp_height_m > 0, file, f("pregrasp_height_m"),
           fmt::format("must be positive, got {}", pregrasp_height_m));
  p->check(grasp_depth_fraction > 0 && grasp_depth_fraction <= 1, file, f("grasp_depth_fraction"),
           fmt::format("must be in (0, 1], got {}", grasp_depth_fraction));
  p->check(min_grasp_height_m >= 0, file, f("min_grasp_height_m"),
           fmt::format("must not be negative, got {}", min_grasp_height_m));
  p->check(max_grasp_height_m >= min_grasp_height_m, file, f("max_grasp_height_m"),
           fmt::format("must be at least min_grasp_height_m ({}), got {}", min_grasp_height_m, max_grasp_height_m));
}

GraspPlan planGrasp(const SceneState& scene, int target_id, const GraspPlannerConfig& config, double max_opening_m) {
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

  // Position: above the centroid, at a depth set by the unit's height, clamped.
  const Eigen::Vector2d c = target->centroid_B.head<2>();
  const double above = std::clamp(config.grasp_depth_fraction * target->height_m, config.min_grasp_height_m,
                                  config.max_grasp_height_m);
  plan.grasp_B = Eigen::Vector3d(c.x(), c.y(), tableZ(scene.table, c) + above);

  // Closing direction: across the footprint's narrowest extent; yaw folded into [-pi/2, pi/2)
  // since the two fingers make the direction's sign irrelevant.
  const NarrowAxis axis = narrowAxis(target->footprint_B);
  double yaw = std::atan2(axis.direction.y(), axis.direction.x());
  if (yaw >= M_PI / 2) yaw -= M_PI;
  if (yaw < -M_PI / 2) yaw += M_PI;
  plan.closing_yaw_rad = yaw;
  plan.unit_width_m = axis.width_m;
  plan.wider_than_gripper = axis.width_m > max_opening_m;
  return plan;
}

}  // namespace singulate::planning
