#include "perception/unit_matching.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "common/polygon.h"
#include "common/yaml_fields.h"
#include "perception/color.h"

namespace singulate::perception {
namespace {

// Fraction of a unit's points that the other frame still shows, unchanged, at or next
// to the same pixel. A point counts as changed only when the other frame sees past it
// (its window shows only surfaces behind it or beside it): where the other frame shows
// a surface in front, something else may just have moved over the point, and where it
// has no depth at all (shadow, edge dropout) it says nothing; such points are left out.
// A unit with no comparable point is unchanged.
double unchangedFraction(const SpatialUnit& unit, int width, const Frame& other, const UnitMatchingConfig& config) {
  if (unit.size() == 0) return 1.0;
  const CameraIntrinsics& k = other.intrinsics;
  const Eigen::Isometry3d& X_BC = other.X_BC;
  const Eigen::Isometry3d X_CB = X_BC.inverse();
  const int w = config.stationary_window_px;
  // Window offsets, the pixel itself first: a stationary point is almost always found there.
  std::vector<std::pair<int, int>> offsets{{0, 0}};
  for (int dv = -w; dv <= w; ++dv)
    for (int du = -w; du <= w; ++du)
      if (du != 0 || dv != 0) offsets.emplace_back(du, dv);
  int unchanged = 0, comparable = 0;
  for (int i = 0; i < unit.size(); ++i) {
    const int pixel = unit.pixel_indices[static_cast<std::size_t>(i)];
    const int u0 = pixel % width, v0 = pixel / width;
    const Eigen::Vector3d p_B = unit.points_B.row(i).transpose();
    const double z_point = (X_CB * p_B).z();
    const double near = config.nearDistance(z_point, k.fx);
    const double max_d2 = near * near;
    bool lab_ready = false, seen = false, covered = false, found = false;
    Eigen::Vector3f lab = Eigen::Vector3f::Zero();
    // Cheap depth test first; colour only for points at the right place.
    for (const auto& [du, dv] : offsets) {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= k.width || v >= k.height) continue;
      const double z = other.depthAt(u, v);
      if (z <= 0) continue;
      seen = true;
      if (z < z_point - near) covered = true;
      const Eigen::Vector3d q_B = X_BC * backProject(k, u, v, z);
      if ((q_B - p_B).squaredNorm() > max_d2) continue;
      const cv::Vec3b& bgr = other.rgb.at<cv::Vec3b>(v, u);
      const bool same_rgb = bgr[2] == unit.colors_rgb(i, 0) && bgr[1] == unit.colors_rgb(i, 1) && bgr[0] == unit.colors_rgb(i, 2);
      if (!same_rgb) {
        if (!lab_ready) {
          lab = rgbToLab(unit.colors_rgb(i, 0), unit.colors_rgb(i, 1), unit.colors_rgb(i, 2));
          lab_ready = true;
        }
        if (deltaE(lab, rgbToLab(bgr[2], bgr[1], bgr[0])) > config.stationary_color_distance) continue;
      }
      found = true;
      break;
    }
    if (found) {
      ++unchanged, ++comparable;
    } else if (seen && !covered) {
      ++comparable;
    }
  }
  return comparable == 0 ? 1.0 : static_cast<double>(unchanged) / comparable;
}

// The still before unit (not the target) of which the after unit holds the largest share of
// pixels, and that share; {0, 0} when it holds none.
std::pair<int, double> largestStillShare(const SceneState& before, int target_id, const SpatialUnit& after) {
  const std::size_t pixels = static_cast<std::size_t>(before.width) * static_cast<std::size_t>(before.height);
  std::vector<int> unit_at(pixels, 0);
  for (const SpatialUnit& u : before.units) {
    for (int pixel : u.pixel_indices) {
      if (pixel >= 0 && static_cast<std::size_t>(pixel) < pixels) unit_at[static_cast<std::size_t>(pixel)] = u.id;
    }
  }
  std::vector<int> held(before.units.size() + 1, 0);  // per before unit id; 0: no unit there
  for (int pixel : after.pixel_indices) {
    if (pixel < 0 || static_cast<std::size_t>(pixel) >= pixels) continue;
    ++held[static_cast<std::size_t>(unit_at[static_cast<std::size_t>(pixel)])];
  }
  std::pair<int, double> best{0, 0.0};
  for (const SpatialUnit& u : before.units) {
    if (u.id == target_id || u.size() == 0) continue;
    const double share = static_cast<double>(held[static_cast<std::size_t>(u.id)]) / u.size();
    if (share > best.second) best = {u.id, share};
  }
  return best;
}

// The after unit of `ids` whose centroid is nearest `point_B` on the table, and the distance;
// {0, inf} when there is none.
std::pair<int, double> nearestOf(const Eigen::Vector2d& point_B, const SceneState& scene, const std::vector<int>& ids) {
  std::pair<int, double> best{0, std::numeric_limits<double>::infinity()};
  for (int id : ids) {
    const double d = (scene.find(id)->centroid_B.head<2>() - point_B).norm();
    if (d < best.second) best = {id, d};
  }
  return best;
}

// The before unit of `ids` whose footprint lies nearest `unit`'s centroid (ties, as when the
// centroid lies inside several: the nearest centroid); 0 when there is none. The target's
// footprint and centroid are taken where the push was expected to leave them (shifted by
// `target_shift_B`), the others' where they were. A footprint, unlike a centroid, stays near a
// pushed small item when a large unit lies beside it.
int nearestFootprintOf(const SpatialUnit& unit, const SceneState& scene, const std::vector<int>& ids, int target_id,
                       const Eigen::Vector2d& target_shift_B) {
  std::pair<double, double> best{std::numeric_limits<double>::infinity(), 0.0};
  int best_id = 0;
  for (int id : ids) {
    const SpatialUnit& u = *scene.find(id);
    const Eigen::Vector2d shift_B = id == target_id ? target_shift_B : Eigen::Vector2d::Zero();
    const Eigen::Vector2d c = unit.centroid_B.head<2>() - shift_B;  // the centroid in the unit's before place
    const std::pair<double, double> key{distanceToConvexPolygon(c, u.footprint_B), (u.centroid_B.head<2>() - c).norm()};
    if (key < best) best = key, best_id = id;
  }
  return best_id;
}

bool similarSize(const SpatialUnit& a, const SpatialUnit& b, double ratio) {
  const auto within = [ratio](double x, double y) { return x > 0 && y > 0 && x <= ratio * y && y <= ratio * x; };
  return within(a.size(), b.size()) && within(a.footprint_area_m2, b.footprint_area_m2);
}

// Follows the target through a push that changed other units too (see UnitMatchingConfig::
// pair_moved_units). Returns the target's after unit, or 0 and why not in `why`.
int followTarget(const SceneState& before, const SceneState& after, const UnitMatchResult& r, int target_id,
                 const Eigen::Vector2d& expected_shift_B, const UnitMatchingConfig& config, std::string* why) {
  const SpatialUnit& target = *before.find(target_id);
  const Eigen::Vector2d shift_B = config.follow_expected_shift ? expected_shift_B : Eigen::Vector2d::Zero();
  const auto [a_id, d] = nearestOf(target.centroid_B.head<2>() + shift_B, after, r.moved_after_ids);
  if (a_id == 0) {
    *why = "no changed unit after the push";
    return 0;
  }
  const SpatialUnit& a = *after.find(a_id);
  if (d > config.pair_max_distance_m) {
    *why = fmt::format(
        "the changed after unit {} nearest where the target was expected is {:.3f} m away, more than "
        "pair_max_distance_m {}",
        a_id, d, config.pair_max_distance_m);
    return 0;
  }
  if (nearestFootprintOf(a, before, r.moved_before_ids, target_id, shift_B) != target_id) {
    *why = fmt::format("after unit {}, the nearest to the target, lies nearer another changed unit's footprint", a_id);
    return 0;
  }
  if (!similarSize(target, a, config.pair_size_ratio)) {
    *why = fmt::format("the target ({} points, {:.1f} cm2) and after unit {} ({} points, {:.1f} cm2) differ in size: "
                       "it split or merged",
                       target.size(), 1e4 * target.footprint_area_m2, a_id, a.size(), 1e4 * a.footprint_area_m2);
    return 0;
  }
  for (int other : r.moved_after_ids) {
    if (other != a_id &&
        nearestFootprintOf(*after.find(other), before, r.moved_before_ids, target_id, shift_B) == target_id) {
      *why = fmt::format("the target split: after units {} and {} are both nearest it", a_id, other);
      return 0;
    }
  }
  return a_id;
}

}  // namespace

double UnitMatchingConfig::nearDistance(double z_m, double fx_px) const {
  const double step = z_m * z_m * disparity_step_px / (fx_px * baseline_m);
  return std::max(stationary_distance, stationary_quantisation_steps * step);
}

void UnitMatchingConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(stationary_distance, 0.0001, 0.1, "stationary_distance", "m");
  s.checkRange(stationary_quantisation_steps, 0, 10, "stationary_quantisation_steps");
  s.checkRange(disparity_step_px, 0.001, 1, "disparity_step_px", "px");
  s.checkRange(baseline_m, 0.01, 0.5, "baseline_m", "m");
  s.checkRange(stationary_color_distance, 0, 200, "stationary_color_distance");
  s.check(stationary_window_px >= 0 && stationary_window_px <= 10, "stationary_window_px",
          fmt::format("must be in [0, 10], got {}", stationary_window_px));
  s.check(stationary_min_fraction > 0 && stationary_min_fraction <= 1, "stationary_min_fraction",
          fmt::format("must be in (0, 1], got {}", stationary_min_fraction));
  s.checkRange(max_match_distance, 0.001, 1, "max_match_distance", "m");
  s.check(merged_min_fraction > 0 && merged_min_fraction <= 1, "merged_min_fraction",
          fmt::format("must be in (0, 1], got {}", merged_min_fraction));
  s.check(pair_max_distance_m > 0 && pair_max_distance_m <= 0.5, "pair_max_distance_m",
          fmt::format("must be in (0, 0.5] m, got {}", pair_max_distance_m));
  s.check(pair_size_ratio >= 1 && pair_size_ratio <= 10, "pair_size_ratio",
          fmt::format("must be in [1, 10], got {}", pair_size_ratio));
  s.check(moved_size_ratio == 0 || (moved_size_ratio >= 1 && moved_size_ratio <= 10), "moved_size_ratio",
          fmt::format("must be 0 (no check) or in [1, 10], got {}", moved_size_ratio));
}

std::string toString(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::kNoMotion: return "no_motion";
    case MatchOutcome::kSingleMoved: return "single_moved";
    case MatchOutcome::kTopologyChange: return "topology_change";
  }
  return "?";
}

UnitMatchResult matchUnits(const Frame& before_frame, const SceneState& before_scene, const Frame& after_frame,
                           const SceneState& after_scene, int target_id, const UnitMatchingConfig& config,
                           const Eigen::Vector2d& expected_shift_B) {
  Problems problems;
  config.validate(&problems, "<config>", "matching");
  problems.throwIfAny();
  const SpatialUnit& target = requireUnit(before_scene, target_id);

  // Background subtraction both ways: before units against the after frame and back.
  UnitMatchResult r;
  for (const SpatialUnit& u : before_scene.units) {
    const double f = unchangedFraction(u, before_scene.width, after_frame, config);
    r.before_unchanged_fraction.push_back(f);
    if (f < config.stationary_min_fraction) r.moved_before_ids.push_back(u.id);
  }
  for (const SpatialUnit& u : after_scene.units) {
    const double f = unchangedFraction(u, after_scene.width, before_frame, config);
    r.after_unchanged_fraction.push_back(f);
    if (f < config.stationary_min_fraction) r.moved_after_ids.push_back(u.id);
  }

  // Decide what the changes mean for the target.
  const bool target_moved = std::find(r.moved_before_ids.begin(), r.moved_before_ids.end(), target_id) !=
                            r.moved_before_ids.end();
  if (r.moved_before_ids.empty() && r.moved_after_ids.empty()) {
    r.outcome = MatchOutcome::kNoMotion;
    r.reason = "no unit changed";
  } else if (!target_moved) {
    r.outcome = MatchOutcome::kTopologyChange;
    r.reason = fmt::format("the target did not move but other units changed (before {}, after {})",
                           r.moved_before_ids, r.moved_after_ids);
  } else if (r.moved_before_ids.size() > 1 && !config.pair_moved_units) {
    r.outcome = MatchOutcome::kTopologyChange;
    r.reason = fmt::format("{} before units changed ({}): the target merged or others moved", r.moved_before_ids.size(),
                           r.moved_before_ids);
  } else if (r.moved_after_ids.empty()) {
    r.outcome = MatchOutcome::kTopologyChange;
    r.reason = "the target vanished: no changed unit after the push";
  } else if (r.moved_after_ids.size() > 1 && !config.pair_moved_units) {
    r.outcome = MatchOutcome::kTopologyChange;
    r.reason = fmt::format("the target split or others moved: {} changed units after the push ({})",
                           r.moved_after_ids.size(), r.moved_after_ids);
  } else if (r.moved_before_ids.size() > 1 || r.moved_after_ids.size() > 1) {
    std::string why;
    const int after_id = followTarget(before_scene, after_scene, r, target_id, expected_shift_B, config, &why);
    const SpatialUnit* after = after_scene.find(after_id);
    const auto [still_id, share] = after ? largestStillShare(before_scene, target_id, *after) : std::pair<int, double>{};
    if (after_id == 0) {
      r.outcome = MatchOutcome::kTopologyChange;
      r.reason = fmt::format("{} before and {} after units changed ({}, {}) and the target is not followed: {}",
                             r.moved_before_ids.size(), r.moved_after_ids.size(), r.moved_before_ids,
                             r.moved_after_ids, why);
    } else if (share >= config.merged_min_fraction) {
      r.outcome = MatchOutcome::kTopologyChange;
      r.reason = fmt::format("the target merged with unit {}: after unit {} holds {:.0f} % of its pixels", still_id,
                             after_id, 100 * share);
    } else {
      r.outcome = MatchOutcome::kSingleMoved;
      r.target_after_id = after_id;
      r.reason = fmt::format("the target moved into after unit {} ({:.3f} m between centroids), followed among {} "
                             "before and {} after changed units",
                             after_id, (after->centroid_B - target.centroid_B).norm(), r.moved_before_ids.size(),
                             r.moved_after_ids.size());
    }
  } else {
    const SpatialUnit& after = *after_scene.find(r.moved_after_ids.front());
    const double d = (after.centroid_B - target.centroid_B).norm();
    // A target pushed against a still unit becomes one changed after unit with it; only the
    // target's part moved, so the after unit's motion says nothing about the target alone.
    const auto [still_id, share] = largestStillShare(before_scene, target_id, after);
    if (share >= config.merged_min_fraction) {
      r.outcome = MatchOutcome::kTopologyChange;
      r.reason = fmt::format("the target merged with unit {}: after unit {} holds {:.0f} % of its pixels", still_id,
                             after.id, 100 * share);
    } else if (d > config.max_match_distance) {
      r.outcome = MatchOutcome::kTopologyChange;
      r.reason = fmt::format("the only changed after unit {} is {:.3f} m from the target, more than {} m", after.id, d,
                             config.max_match_distance);
    } else if (config.moved_size_ratio > 0 && !similarSize(target, after, config.moved_size_ratio)) {
      r.outcome = MatchOutcome::kTopologyChange;
      r.reason = fmt::format(
          "the target ({} points, {:.1f} cm2) became after unit {} ({} points, {:.1f} cm2), more than {} times "
          "smaller or larger: it shed or gained a part",
          target.size(), target.footprint_area_m2 * 1e4, after.id, after.size(), after.footprint_area_m2 * 1e4,
          config.moved_size_ratio);
    } else {
      r.outcome = MatchOutcome::kSingleMoved;
      r.target_after_id = after.id;
      r.reason = fmt::format("only the target moved, into after unit {} ({:.3f} m between centroids)", after.id, d);
    }
  }
  return r;
}

}  // namespace singulate::perception
