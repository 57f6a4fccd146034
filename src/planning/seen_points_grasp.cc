#include "planning/seen_points_grasp.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "planning/gripper_geometry.h"
#include "planning/narrow_axis.h"

namespace singulate::planning {
namespace {

using perception::SceneState;
using perception::SpatialUnit;

// A seen point on the table: position (x, y) and height above the table plane.
struct TablePoint {
  Eigen::Vector2d xy;
  double h = 0.0;
};

std::vector<TablePoint> tablePoints(const SpatialUnit& u, const perception::TablePlane& table) {
  std::vector<TablePoint> out;
  out.reserve(static_cast<std::size_t>(u.points_B.rows()));
  for (Eigen::Index i = 0; i < u.points_B.rows(); ++i) {
    const Eigen::Vector3d p = u.points_B.row(i).transpose();
    out.push_back({p.head<2>(), table.height(p)});
  }
  return out;
}

double foldYaw(double yaw) {
  yaw = std::remainder(yaw, M_PI);  // (-pi/2, pi/2]
  if (yaw >= M_PI / 2) yaw -= M_PI;
  return yaw;
}

// What the camera could not see: a spherical depth map (angles from the camera) of every
// unit's seen points, nearest range per cell. A point is unseen when a seen point lies in
// front of it, towards the camera, in its cell or a neighbouring one.
class VisibilityMap {
 public:
  VisibilityMap(const SceneState& scene, double cell_rad) : camera_(scene.camera_B), cell_(cell_rad) {
    if (!camera_.allFinite()) return;
    for (const SpatialUnit& u : scene.units) {
      for (Eigen::Index i = 0; i < u.points_B.rows(); ++i) {
        const Eigen::Vector3d d = u.points_B.row(i).transpose() - camera_;
        const double r = d.norm();
        auto [it, inserted] = nearest_.try_emplace(key(d / r), r);
        if (!inserted) it->second = std::min(it->second, r);
      }
    }
  }
  bool known() const { return camera_.allFinite(); }
  /// True when a seen point lies more than `margin` in front of p_B along its ray.
  bool occluded(const Eigen::Vector3d& p_B, double margin) const {
    if (!known()) return false;
    const Eigen::Vector3d d = p_B - camera_;
    const double r = d.norm();
    const auto [u, v] = cell(d / r);
    for (int du = -1; du <= 1; ++du)
      for (int dv = -1; dv <= 1; ++dv) {
        const auto it = nearest_.find(pack(u + du, v + dv));
        if (it != nearest_.end() && it->second < r - margin) return true;
      }
    return false;
  }

 private:
  std::pair<long, long> cell(const Eigen::Vector3d& unit) const {
    return {std::lround(std::atan2(unit.y(), unit.x()) / cell_), std::lround(std::asin(unit.z()) / cell_)};
  }
  static long long pack(long u, long v) { return (static_cast<long long>(u) << 32) ^ (v & 0xffffffffLL); }
  long long key(const Eigen::Vector3d& unit) const {
    const auto [u, v] = cell(unit);
    return pack(u, v);
  }
  Eigen::Vector3d camera_;
  double cell_;
  std::unordered_map<long long, double> nearest_;
};

// Other units' points binned in square cells of a third of `radius`: the highest point
// within about `radius` (the 7 x 7 cells around a query) of a place on the table.
class HeightGrid {
 public:
  explicit HeightGrid(double radius) : cell_(radius / 3.0) {}
  void add(const TablePoint& p) {
    auto [it, inserted] = max_h_.try_emplace(key(p.xy), p.h);
    if (!inserted) it->second = std::max(it->second, p.h);
  }
  double maxHeightNear(const Eigen::Vector2d& xy) const {
    double h = -std::numeric_limits<double>::infinity();
    const long u = std::lround(xy.x() / cell_), v = std::lround(xy.y() / cell_);
    for (long du = -3; du <= 3; ++du)
      for (long dv = -3; dv <= 3; ++dv) {
        const auto it = max_h_.find(pack(u + du, v + dv));
        if (it != max_h_.end()) h = std::max(h, it->second);
      }
    return h;
  }

 private:
  static long long pack(long u, long v) { return (static_cast<long long>(u) << 32) ^ (v & 0xffffffffLL); }
  long long key(const Eigen::Vector2d& xy) const { return pack(std::lround(xy.x() / cell_), std::lround(xy.y() / cell_)); }
  double cell_;
  std::unordered_map<long long, double> max_h_;
};


// Why candidates were rejected, for the message when none is feasible.
struct Rejections {
  int misses_material = 0, off_line = 0, too_wide = 0, blocked = 0, unseen = 0;
};

}  // namespace

SeenPointsGrasp planSeenPointsGrasp(const SceneState& scene, const SpatialUnit& target,
                                    const SeenPointsGraspParams& params, double max_opening_m,
                                    std::vector<SeenPointsGrasp>* feasible_by_cost) {
  if (feasible_by_cost) feasible_by_cost->clear();
  const std::vector<TablePoint> own = tablePoints(target, scene.table);
  Eigen::Vector2d c0 = Eigen::Vector2d::Zero();
  for (const TablePoint& p : own) c0 += p.xy;
  c0 /= static_cast<double>(std::max<std::size_t>(own.size(), 1));
  double radius = 0.0;
  for (const TablePoint& p : own) radius = std::max(radius, (p.xy - c0).norm());

  // Whatever a pad or the palm may land on: every unit's points within reach of any grasp
  // centre on the unit (up to `radius` from c0 along and across the closing axis).
  const double reach = 2 * radius + 0.5 * max_opening_m + kPadThicknessM + kPalmHalfLengthM + kPadWidthM;
  std::vector<TablePoint> obstacles;
  HeightGrid others(params.unseen_neighbour_radius_m);
  for (const SpatialUnit& u : scene.units) {
    for (const TablePoint& p : tablePoints(u, scene.table)) {
      if ((p.xy - c0).norm() > reach) continue;
      obstacles.push_back(p);
      if (u.id != target.id) others.add(p);
    }
  }

  const VisibilityMap visibility(scene, params.visibility_cell_rad);
  const Eigen::Vector2d narrow = narrowAxis(target.footprint_B).direction;
  const double base_yaw = std::atan2(narrow.y(), narrow.x());
  const double strip_half = 0.5 * kPadWidthM + params.pad_clearance_m;
  SeenPointsGrasp best, least_blocked;
  least_blocked.blocking_points = std::numeric_limits<int>::max();
  Rejections rejected;
  int candidates = 0;
  std::vector<double> s_own(own.size()), t_own(own.size());
  std::vector<double> s_obs(obstacles.size()), t_obs(obstacles.size());
  for (int k = 0; k < params.yaw_steps; ++k) {
    // 0, +1, -1, +2, -2, ... steps from the narrow axis.
    const int step = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
    const double yaw = base_yaw + step * M_PI / params.yaw_steps;
    const double turn = std::abs(step) * 180.0 / params.yaw_steps;
    const Eigen::Vector2d a(std::cos(yaw), std::sin(yaw)), b(-a.y(), a.x());
    double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
    for (std::size_t i = 0; i < own.size(); ++i) {
      s_own[i] = a.dot(own[i].xy - c0);
      t_own[i] = b.dot(own[i].xy - c0);
      t_lo = std::min(t_lo, t_own[i]);
      t_hi = std::max(t_hi, t_own[i]);
    }
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      s_obs[i] = a.dot(obstacles[i].xy - c0);
      t_obs[i] = b.dot(obstacles[i].xy - c0);
    }
    // Closing lines through the centroid and every offset_step_m to either side, within the unit.
    std::vector<double> offsets = {0.0};
    for (double t = params.offset_step_m; t <= std::max(-t_lo, t_hi); t += params.offset_step_m) {
      if (t <= t_hi) offsets.push_back(t);
      if (-t >= t_lo) offsets.push_back(-t);
    }
    for (double t0 : offsets) {
      ++candidates;
      // The strip under the pads' width, and the material the closing line crosses.
      int core = 0;
      double strip_top = 0.0;
      for (std::size_t i = 0; i < own.size(); ++i) {
        const double dt = std::abs(t_own[i] - t0);
        if (dt > strip_half) continue;
        core += dt <= params.core_half_width_m;
        strip_top = std::max(strip_top, own[i].h);
      }
      if (core < params.min_core_points) {
        ++rejected.misses_material;
        continue;
      }
      const double tool_above = std::clamp(params.grasp_depth_fraction * strip_top, params.min_grasp_height_m,
                                           params.max_grasp_height_m);
      const double fingertip = tool_above - kFingertipReachM;
      // What the closing fingers meet: the strip's points higher than the fingertips.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (std::size_t i = 0; i < own.size(); ++i) {
        if (std::abs(t_own[i] - t0) > strip_half || own[i].h <= fingertip) continue;
        lo = std::min(lo, s_own[i]);
        hi = std::max(hi, s_own[i]);
      }
      if (!(hi >= lo)) {
        ++rejected.misses_material;
        continue;
      }
      // Where the pads first touch: the points within contact_depth_m of either end. Off the
      // closing line (a corner in the strip), the grasp twists the item out of the fingers.
      // A face across the closing axis touches along the pad's width; a corner, at a point.
      double t_sum[2] = {0, 0}, t_min[2] = {1e9, 1e9}, t_max[2] = {-1e9, -1e9};
      int t_count[2] = {0, 0};
      for (std::size_t i = 0; i < own.size(); ++i) {
        if (std::abs(t_own[i] - t0) > strip_half || own[i].h <= fingertip) continue;
        for (int e = 0; e < 2; ++e) {
          if (e == 0 ? s_own[i] <= lo + params.contact_depth_m : s_own[i] >= hi - params.contact_depth_m) {
            t_sum[e] += t_own[i] - t0;
            t_min[e] = std::min(t_min[e], t_own[i]);
            t_max[e] = std::max(t_max[e], t_own[i]);
            ++t_count[e];
          }
        }
      }
      const double contact_offset =
          std::max(std::abs(t_sum[0] / t_count[0]), std::abs(t_sum[1] / t_count[1]));
      const double contact_width = std::min(t_max[0] - t_min[0], t_max[1] - t_min[1]);
      if (contact_offset > params.max_contact_offset_m || contact_width < params.min_contact_width_m) {
        ++rejected.off_line;
        continue;
      }
      const double width = hi - lo, s_c = 0.5 * (lo + hi);
      if (width + 2 * params.min_margin_m > max_opening_m) {
        ++rejected.too_wide;
        continue;
      }
      // The widest margin (3 mm steps from the preferred one) whose pads come down clear.
      int blocking = std::numeric_limits<int>::max();
      double margin = std::min(params.preferred_margin_m, 0.5 * (max_opening_m - width));
      for (;; margin -= 0.003) {
        margin = std::max(margin, params.min_margin_m);
        const double inner = 0.5 * width + margin - params.pad_clearance_m;
        const double outer = 0.5 * width + margin + kPadThicknessM + params.pad_clearance_m;
        int n = 0;
        for (std::size_t i = 0; i < obstacles.size(); ++i) {
          const double ds = std::abs(s_obs[i] - s_c), dt = std::abs(t_obs[i] - t0);
          // Under a finger, or under the palm.
          if (ds >= inner && ds <= outer && dt <= strip_half) n += obstacles[i].h > fingertip;
          if (ds <= kPalmHalfLengthM + params.pad_clearance_m && dt <= kPalmHalfWidthM + params.pad_clearance_m) {
            n += obstacles[i].h > tool_above + kPalmAboveToolM;
          }
        }
        blocking = n;
        if (blocking <= params.max_blocking_points || margin <= params.min_margin_m) break;
      }
      // How much of the pads' landing the camera could not see (behind the unit or others).
      int unseen = 0, unseen_beside_others = 0, samples = 0;
      if (visibility.known()) {
        const double inner_face = 0.5 * width + margin;
        for (double side : {-1.0, 1.0})
          for (double ds : {0.002, 0.5 * kPadThicknessM, kPadThicknessM - 0.002})
            for (double dt : {-0.4 * kPadWidthM, 0.0, 0.4 * kPadWidthM}) {
              const Eigen::Vector2d q = c0 + (s_c + side * (inner_face + ds)) * a + (t0 + dt) * b;
              const Eigen::Vector3d q_B(q.x(), q.y(), scene.table.zAt(q) + std::max(fingertip, 0.0));
              if (visibility.occluded(q_B, params.occlusion_margin_m)) {
                ++unseen;
                // Hidden right beside another unit: most likely more of it.
                unseen_beside_others += others.maxHeightNear(q) > fingertip;
              }
              ++samples;
            }
      }
      const double unseen_fraction = samples > 0 ? static_cast<double>(unseen) / samples : 0.0;
      blocking += unseen_beside_others;
      SeenPointsGrasp g;
      g.unseen_landing_fraction = unseen_fraction;
      g.centre_xy = c0 + s_c * a + t0 * b;
      g.tool_above_table_m = tool_above;
      g.closing_yaw_rad = foldYaw(yaw);
      g.width_m = width;
      g.opening_m = width + 2 * margin;
      g.blocking_points = blocking;
      g.cost = params.centroid_cost_per_m * std::abs(t0) + params.width_cost * width / max_opening_m +
               params.turn_cost * turn / 90.0 + params.margin_cost_per_m * (params.preferred_margin_m - margin) +
               params.contact_cost_per_m * contact_offset + params.unseen_landing_cost * unseen_fraction;
      const bool blocked = blocking > params.max_blocking_points;
      const bool unseen_landing = unseen_fraction > params.max_unseen_landing_fraction;
      if (blocked || unseen_landing) {
        ++(blocked ? rejected.blocked : rejected.unseen);
        if (blocking < least_blocked.blocking_points ||
            (blocking == least_blocked.blocking_points && g.cost < least_blocked.cost)) {
          least_blocked = g;
        }
        continue;
      }
      g.feasible = true;
      if (feasible_by_cost) feasible_by_cost->push_back(g);
      if (!best.feasible || g.cost < best.cost) best = g;
    }
  }
  if (best.feasible) {
    best.candidates = candidates;
    if (feasible_by_cost) {
      // Stable: among equal costs the search order decides, as it does for `best`.
      std::stable_sort(feasible_by_cost->begin(), feasible_by_cost->end(),
                       [](const SeenPointsGrasp& a, const SeenPointsGrasp& b) { return a.cost < b.cost; });
      for (SeenPointsGrasp& g : *feasible_by_cost) g.candidates = candidates;
    }
    return best;
  }
  // least_blocked still holds int max when no candidate reached the pad check.
  SeenPointsGrasp out = least_blocked;
  out.feasible = false;
  out.candidates = candidates;
  out.why_not = fmt::format(
      "no clear grasp among {} candidates: {} closing lines miss the unit's material, {} would touch it off the "
      "closing line, {} spans exceed the gripper's {:.0f} mm opening, {} put a pad over seen points higher than the "
      "fingertips, {} land pads mostly where the camera could not see",
      candidates, rejected.misses_material, rejected.off_line, rejected.too_wide, 1000 * max_opening_m,
      rejected.blocked, rejected.unseen);
  return out;
}

}  // namespace singulate::planning
