#include "decision/episode_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/file_io.h"
#include "common/paths.h"
#include "common/yaml_fields.h"

namespace singulate::decision {
namespace {

// Loads one nested config section and reports its unknown keys.
template <typename Config>
void loadSection(YamlFields& parent, const char* key, Config* config) {
  YamlFields child = parent.child(key);
  config->load(child);
  child.finish();
}

// Loads a whole document (file or overrides) on top of *config; type problems go to *problems.
void loadDocument(const YAML::Node& root, const std::string& source, InteractionConfig* config, Problems* problems) {
  YamlFields y(root, source, "", problems);
  config->load(y);
  y.finish();
}

// Sets map[parts[i]][parts[i+1]]... = value, creating maps on the way. False when a
// key on the way already holds a value or the leaf already holds a map. Nodes are passed by copy, which shares them
// (yaml-cpp assignment of a Node variable would write through instead).
bool insertOverride(YAML::Node map, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value) {
  const YAML::Node& read_only = map;
  const bool present = static_cast<bool>(read_only[parts[i]]);
  if (i + 1 == parts.size()) {
    if (present && read_only[parts[i]].IsMap()) return false;
    map[parts[i]] = value;  // a repeated key: the last one wins, as usual on command lines
    return true;
  }
  if (!present) {
    map[parts[i]] = YAML::Node(YAML::NodeType::Map);
  } else if (!read_only[parts[i]].IsMap()) {
    return false;
  }
  return insertOverride(map[parts[i]], parts, i + 1, value);
}

// {x, y, z} of a vector, for the dump.
nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); }

}  // namespace

const std::vector<std::string>& strategyNames() {
  static const std::vector<std::string> names = {"grasp-only", "fixed", "adaptive"};
  return names;
}

void InteractionConfig::load(YamlFields& y) {
  y.read("strategy", &strategy);
  y.read("pushes_before_grasp", &pushes_before_grasp);
  y.read("ratio_threshold", &ratio_threshold);
  y.read("min_pushes_adaptive", &min_pushes_adaptive);
  y.read("max_pushes_per_target", &max_pushes_per_target);
  y.read("grasp_at_push_cap", &grasp_at_push_cap);
  y.read("max_failed_actions_at_spot", &max_failed_actions_at_spot);
  y.read("failed_spot_radius_m", &failed_spot_radius_m);
  y.read("max_give_ups_at_spot", &max_give_ups_at_spot);
  y.read("max_freeing_pushes", &max_freeing_pushes);
  y.read("edge_unit_min_inside_m", &edge_unit_min_inside_m);
  y.read("defer_boxed_in_units", &defer_boxed_in_units);
  y.read("min_room_ahead_m", &min_room_ahead_m);
  y.read("max_actions", &max_actions);
  y.read("perception_time_per_observation_s", &perception_time_per_observation_s);
  y.read("likelihood_model", &likelihood_model);
  loadSection(y, "push_planner", &push);
  loadSection(y, "grasp_planner", &grasp);
  YamlFields p = y.child("perception");
  loadSection(p, "segmentation", &perception.segmentation);
  loadSection(p, "push_evaluation", &perception.push_evaluation);
  p.finish();
}

void InteractionConfig::validate(Problems* p, const std::string& file) const {
  const auto& names = strategyNames();
  p->check(std::find(names.begin(), names.end(), strategy) != names.end(), file, "strategy",
           fmt::format("expected 'grasp-only', 'fixed' or 'adaptive', got '{}'", strategy));
  // Counts bound the actions of an episode; max_actions bounds them all.
  p->checkRange(pushes_before_grasp, 0, 100, file, "pushes_before_grasp");
  p->check(ratio_threshold > 0 && ratio_threshold <= 1e6, file, "ratio_threshold",
           fmt::format("must be in (0, 1e6], got {}", ratio_threshold));
  p->checkRange(min_pushes_adaptive, 0, 100, file, "min_pushes_adaptive");
  p->checkRange(max_failed_actions_at_spot, 1, 1000, file, "max_failed_actions_at_spot");
  p->check(max_freeing_pushes >= 0 && max_freeing_pushes <= 10, file, "max_freeing_pushes",
           fmt::format("must be in [0, 10], got {}", max_freeing_pushes));
  p->check(min_room_ahead_m >= 0 && min_room_ahead_m <= 0.1, file, "min_room_ahead_m",
           fmt::format("must be in [0, 0.1] m (0: off), got {}", min_room_ahead_m));
  p->check(edge_unit_min_inside_m >= -1 && edge_unit_min_inside_m <= 0.5, file, "edge_unit_min_inside_m",
           fmt::format("must be in [-1, 0.5] m (negative: never), got {}", edge_unit_min_inside_m));
  p->checkRange(max_give_ups_at_spot, 1, 1000, file, "max_give_ups_at_spot");
  p->checkRange(failed_spot_radius_m, 0, 0.2, file, "failed_spot_radius_m", "m");
  if (p->checkRange(max_pushes_per_target, 1, 100, file, "max_pushes_per_target")) {
    // A target is reset after max_pushes_per_target + 1 pushes, before any later grasp:
    // a strategy that needs more pushes than that would never grasp.
    p->check(pushes_before_grasp <= max_pushes_per_target + 1, file, "pushes_before_grasp",
             fmt::format("must be at most max_pushes_per_target + 1 = {} or the fixed strategy never grasps, got {}",
                         max_pushes_per_target + 1, pushes_before_grasp));
    p->check(min_pushes_adaptive <= max_pushes_per_target + 1, file, "min_pushes_adaptive",
             fmt::format("must be at most max_pushes_per_target + 1 = {} or the adaptive strategy never grasps, got {}",
                         max_pushes_per_target + 1, min_pushes_adaptive));
  }
  p->checkRange(max_actions, 1, 5000, file, "max_actions");
  p->checkRange(perception_time_per_observation_s, 0, 60, file, "perception_time_per_observation_s", "s");
  p->check(!likelihood_model.empty(), file, "likelihood_model", "must name a likelihood model file, got ''");
  push.validate(p, file, "push_planner");
  grasp.validate(p, file, "grasp_planner");
  perception.segmentation.validate(p, file, "perception.segmentation");
  perception.push_evaluation.validate(p, file, "perception.push_evaluation");
}

void applyOverrides(InteractionConfig* config, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return;
  const std::string cli = "<cli>";
  Problems problems;
  // Build one YAML map {a: {b: value}} from "a.b=value" strings.
  YAML::Node root(YAML::NodeType::Map);
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      problems.add(cli, o, "expected an override of the form dotted.key=value");
      continue;
    }
    const std::string key = o.substr(0, eq);
    const std::string value = o.substr(eq + 1);
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
      const std::size_t dot = key.find('.', start);
      parts.push_back(key.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (std::any_of(parts.begin(), parts.end(), [](const std::string& s) { return s.empty(); })) {
      problems.add(cli, key, "empty component in the dotted key");
      continue;
    }
    if (value.empty()) {
      problems.add(cli, key, "empty value");
      continue;
    }
    YAML::Node value_node;
    try {
      value_node = parseYaml(value, cli);
    } catch (const InputError& e) {
      const Problem& why = e.problems().front();
      problems.add(cli, why.field.empty() ? key : key + "." + why.field,
                   fmt::format("malformed value '{}': {}", value, why.message));
      continue;
    }
    if (!insertOverride(root, parts, 0, value_node)) {
      problems.add(cli, key, "conflicts with another override of the same or a parent key");
    }
  }
  problems.throwIfAny();
  // Load on top of the current values, then validate the whole result; *config
  // changes only when everything is fine.
  InteractionConfig result = *config;
  loadDocument(root, cli, &result, &problems);
  problems.throwIfAny();
  result.validate(&problems, cli);
  problems.throwIfAny();
  *config = std::move(result);
}

InteractionConfig parseInteractionConfig(const std::string& text, const std::string& source,
                                         const std::vector<std::string>& overrides) {
  const YAML::Node root = parseYaml(text, source);
  Problems problems;
  InteractionConfig config;
  loadDocument(root, source, &config, &problems);
  problems.throwIfAny();  // type problems first: validating half-read values would only add noise
  config.validate(&problems, source);
  problems.throwIfAny();
  applyOverrides(&config, overrides);
  return config;
}

InteractionConfig loadInteractionConfig(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) {
    InteractionConfig config;
    Problems problems;
    config.validate(&problems, "<defaults>");
    problems.throwIfAny();
    applyOverrides(&config, overrides);
    return config;
  }
  return parseInteractionConfig(readInputFile(path, "interaction config file"), path, overrides);
}

std::filesystem::path likelihoodModelPath(const InteractionConfig& config) { return dataPath(config.likelihood_model); }

perception::LikelihoodModel loadLikelihoodModel(const InteractionConfig& config) {
  try {
    return perception::LikelihoodModel::load(likelihoodModelPath(config).string());
  } catch (const InputError& e) {
    std::vector<Problem> problems = e.problems();
    for (Problem& p : problems) {
      if (p.field.empty()) p.field = "likelihood_model";
    }
    throw InputError(std::move(problems));
  }
}

nlohmann::ordered_json toJson(const InteractionConfig& c) {
  nlohmann::ordered_json j;
  j["strategy"] = c.strategy;
  j["pushes_before_grasp"] = c.pushes_before_grasp;
  j["ratio_threshold"] = c.ratio_threshold;
  j["min_pushes_adaptive"] = c.min_pushes_adaptive;
  j["max_pushes_per_target"] = c.max_pushes_per_target;
  j["grasp_at_push_cap"] = c.grasp_at_push_cap;
  j["max_failed_actions_at_spot"] = c.max_failed_actions_at_spot;
  j["failed_spot_radius_m"] = c.failed_spot_radius_m;
  j["max_give_ups_at_spot"] = c.max_give_ups_at_spot;
  j["max_freeing_pushes"] = c.max_freeing_pushes;
  j["edge_unit_min_inside_m"] = c.edge_unit_min_inside_m;
  j["defer_boxed_in_units"] = c.defer_boxed_in_units;
  j["min_room_ahead_m"] = c.min_room_ahead_m;
  j["max_actions"] = c.max_actions;
  j["perception_time_per_observation_s"] = c.perception_time_per_observation_s;
  j["likelihood_model"] = c.likelihood_model;

  const planning::PushPlannerConfig& pp = c.push;
  j["push_planner"] = {{"boundary_samples", pp.boundary_samples},
                       {"max_push_length_m", pp.max_push_length_m},
                       {"min_push_length_m", pp.min_push_length_m},
                       {"push_height_fraction", pp.push_height_fraction},
                       {"min_push_height_m", pp.min_push_height_m},
                       {"gripper_clearance_m", pp.gripper_clearance_m},
                       {"start_offset_m", pp.start_offset_m},
                       {"clearance_horizon_m", pp.clearance_horizon_m},
                       {"backward_weight", pp.backward_weight},
                       {"repeat_penalty_angle_deg", pp.repeat_penalty_angle_deg},
                       {"repeat_penalty_m", pp.repeat_penalty_m},
                       {"check_reach", pp.check_reach},
                       {"reach_margin_m", pp.reach_margin_m},
                       {"inward_reach_out_m", pp.inward_reach_out_m},
                       {"inward_push_length_m", pp.inward_push_length_m},
                       {"contact_band_m", pp.contact_band_m},
                       {"contact_depth_m", pp.contact_depth_m},
                       {"keep_in_reach", pp.keep_in_reach},
                       {"reach_keep_margin_m", pp.reach_keep_margin_m},
                       {"aim_offset_m", pp.aim_offset_m},
                       {"upper_part_min_step_m", pp.upper_part_min_step_m},
                       {"upper_part_clearance_m", pp.upper_part_clearance_m}};
  const planning::GraspPlannerConfig& gp = c.grasp;
  j["grasp_planner"] = {{"pregrasp_height_m", gp.pregrasp_height_m},
                        {"grasp_depth_fraction", gp.grasp_depth_fraction},
                        {"min_grasp_height_m", gp.min_grasp_height_m},
                        {"max_grasp_height_m", gp.max_grasp_height_m},
                        {"method", gp.method}};
  const planning::SeenPointsGraspParams& sp = gp.seen_points;
  j["grasp_planner"]["seen_points"] = {{"yaw_steps", sp.yaw_steps},
                                       {"offset_step_m", sp.offset_step_m},
                                       {"core_half_width_m", sp.core_half_width_m},
                                       {"min_core_points", sp.min_core_points},
                                       {"contact_depth_m", sp.contact_depth_m},
                                       {"max_contact_offset_m", sp.max_contact_offset_m},
                                       {"min_contact_width_m", sp.min_contact_width_m},
                                       {"contact_cost_per_m", sp.contact_cost_per_m},
                                       {"unseen_landing_cost", sp.unseen_landing_cost},
                                       {"max_unseen_landing_fraction", sp.max_unseen_landing_fraction},
                                       {"visibility_cell_rad", sp.visibility_cell_rad},
                                       {"occlusion_margin_m", sp.occlusion_margin_m},
                                       {"unseen_neighbour_radius_m", sp.unseen_neighbour_radius_m},
                                       {"preferred_margin_m", sp.preferred_margin_m},
                                       {"min_margin_m", sp.min_margin_m},
                                       {"pad_clearance_m", sp.pad_clearance_m},
                                       {"max_blocking_points", sp.max_blocking_points},
                                       {"centroid_cost_per_m", sp.centroid_cost_per_m},
                                       {"width_cost", sp.width_cost},
                                       {"turn_cost", sp.turn_cost},
                                       {"margin_cost_per_m", sp.margin_cost_per_m}};

  const perception::SegmentationConfig& s = c.perception.segmentation;
  nlohmann::ordered_json seg = {{"workspace_min_B", vec(s.workspace_min_B)},
                                {"workspace_max_B", vec(s.workspace_max_B)},
                                {"plane_distance_threshold", s.plane_distance_threshold},
                                {"plane_iterations", s.plane_iterations},
                                {"plane_sample_points", s.plane_sample_points},
                                {"plane_max_tilt_deg", s.plane_max_tilt_deg},
                                {"plane_min_inlier_fraction", s.plane_min_inlier_fraction},
                                {"min_height_above_plane", s.min_height_above_plane},
                                {"cluster_tolerance", s.cluster_tolerance},
                                {"min_cluster_points", s.min_cluster_points},
                                {"max_cluster_points", s.max_cluster_points},
                                {"min_cluster_area_m2", s.min_cluster_area_m2},
                                {"min_cluster_width_m", s.min_cluster_width_m},
                                {"workspace_edge_margin_m", s.workspace_edge_margin_m},
                                {"clustering", perception::toString(s.clustering)}};
  const perception::PushEvaluationConfig& e = c.perception.push_evaluation;
  nlohmann::ordered_json ev;
  ev["matching"] = {{"stationary_distance", e.matching.stationary_distance},
                    {"stationary_quantisation_steps", e.matching.stationary_quantisation_steps},
                    {"disparity_step_px", e.matching.disparity_step_px},
                    {"baseline_m", e.matching.baseline_m},
                    {"stationary_color_distance", e.matching.stationary_color_distance},
                    {"stationary_window_px", e.matching.stationary_window_px},
                    {"stationary_min_fraction", e.matching.stationary_min_fraction},
                    {"max_match_distance", e.matching.max_match_distance},
                    {"merged_min_fraction", e.matching.merged_min_fraction},
                    {"pair_moved_units", e.matching.pair_moved_units},
                    {"pair_max_distance_m", e.matching.pair_max_distance_m},
                    {"pair_size_ratio", e.matching.pair_size_ratio},
                    {"moved_size_ratio", e.matching.moved_size_ratio},
                    {"follow_expected_shift", e.matching.follow_expected_shift}};
  ev["sparse"] = {{"max_corners", e.sparse.max_corners},
                  {"quality_level", e.sparse.quality_level},
                  {"min_corner_distance_px", e.sparse.min_corner_distance_px},
                  {"harris_block_size", e.sparse.harris_block_size},
                  {"harris_k", e.sparse.harris_k},
                  {"mask_erosion_px", e.sparse.mask_erosion_px},
                  {"lk_window_px", e.sparse.lk_window_px},
                  {"lk_pyramid_levels", e.sparse.lk_pyramid_levels},
                  {"lk_max_iterations", e.sparse.lk_max_iterations},
                  {"lk_epsilon", e.sparse.lk_epsilon},
                  {"forward_backward_max_px", e.sparse.forward_backward_max_px},
                  {"flow_from_centroid_shift", e.sparse.flow_from_centroid_shift}};
  ev["ransac"] = {{"max_candidates", e.ransac.max_candidates},
                  {"iterations", e.ransac.iterations},
                  {"inlier_threshold", e.ransac.inlier_threshold},
                  {"min_inliers", e.ransac.min_inliers},
                  {"min_sample_spread", e.ransac.min_sample_spread},
                  {"planar_hypotheses", e.ransac.planar_hypotheses}};
  ev["dense"] = {{"match_radius", e.dense.match_radius}, {"color_threshold", e.dense.color_threshold}};
  ev["shape"] = {{"yaw_candidates", e.shape.yaw_candidates},
                 {"num_perturbations", e.shape.num_perturbations},
                 {"max_perturbation_deg", e.shape.max_perturbation_deg},
                 {"max_candidates", e.shape.max_candidates}};
  ev["registration"] = perception::toString(e.registration);
  ev["min_sparse_pairs"] = e.min_sparse_pairs;
  ev["split"] = {{"tight_radius", e.split.tight_radius}, {"min_residual_points", e.split.min_residual_points}};
  ev["levels"] = {{"cell_m", e.levels.cell_m},
                  {"join_step_m", e.levels.join_step_m},
                  {"min_region_area_m2", e.levels.min_region_area_m2},
                  {"min_points_per_cell", e.levels.min_points_per_cell}};
  ev["visibility"] = {{"enabled", e.visibility.enabled},
                      {"occlusion_margin_m", e.visibility.occlusion_margin_m},
                      {"min_judged_fraction", e.visibility.min_judged_fraction}};
  ev["refinement"] = {{"max_tilt_deg", e.refinement.max_tilt_deg},
                      {"icp_iterations", e.refinement.icp_iterations},
                      {"max_correspondence_m", e.refinement.max_correspondence_m},
                      {"voxel_m", e.refinement.voxel_m},
                      {"refine_top", e.refinement.refine_top},
                      {"yaw_scan_deg", e.refinement.yaw_scan_deg},
                      {"yaw_scan_step_deg", e.refinement.yaw_scan_step_deg},
                      {"yaw_scan_min_gain", e.refinement.yaw_scan_min_gain}};
  j["perception"] = {{"segmentation", seg}, {"push_evaluation", ev}};
  return j;
}

std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string configHash(const InteractionConfig& config) {
  return fmt::format("{:016x}", fnv1a64(toJson(config).dump()));
}

}  // namespace singulate::decision
