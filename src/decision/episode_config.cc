#include "decision/episode_config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/config_fields.h"
#include "common/file_io.h"
#include "common/hash.h"
#include "common/paths.h"
#include "common/yaml_fields.h"

namespace singulate::decision {
namespace {

// Loads a whole document (file or overrides) on top of *config; type problems go to *problems.
void loadDocument(const YAML::Node& root, const std::string& source, InteractionConfig* config, Problems* problems) {
  YamlFields y(root, source, "", problems);
  readConfig(y, config);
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

}  // namespace

const std::vector<std::string>& strategyNames() {
  static const std::vector<std::string> names = {"grasp-only", "fixed", "adaptive"};
  return names;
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

nlohmann::ordered_json toJson(const InteractionConfig& c) { return configToJson(c); }

std::string configHash(const InteractionConfig& config) { return hashHex(toJson(config).dump()); }

}  // namespace singulate::decision
