#include "tools/singulate/batch_manifest.h"

#include <LinearMath/btScalar.h>
#include <fmt/format.h>
#include <pcl/pcl_config.h>
#include <spdlog/version.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <opencv2/core/version.hpp>
#include <set>

#include "common/error.h"
#include "common/file_io.h"
#include "common/hash.h"
#include "decision/episode_config.h"
#include "metrics/batch_results.h"
#include "sim/episode/episode_runner.h"
#include "sim/scenario/scenario.h"
#include "tools/singulate/run_provenance.h"

namespace singulate::cli {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

ordered_json dependencyVersions() {
  ordered_json d;
  d["bullet"] = fmt::format("{}.{}", BT_BULLET_VERSION / 100, BT_BULLET_VERSION % 100);
  d["pcl"] = PCL_VERSION_PRETTY;
  d["opencv"] = CV_VERSION;
  d["eigen"] = fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  d["nlohmann_json"] =
      fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH);
  d["fmt"] = fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  d["spdlog"] = fmt::format("{}.{}.{}", SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH);
  d["cli11"] = CLI11_VERSION;
  return d;
}

ordered_json makeManifest(const BatchDefinition& def, int shard_index, int shard_count) {
  Problems problems;
  problems.check(!def.scenario_files.empty(), "<cli>", "--scenarios", "at least one scenario file is needed");
  problems.check(!def.strategies.empty(), "<cli>", "--strategies", "at least one strategy is needed");
  problems.checkRange(def.episodes, 1, 100000, "<cli>", "--episodes");
  problems.check(def.time_limit_s >= 0 && def.time_limit_s <= 86400, "<cli>", "--time-limit",
                 fmt::format("must be in [0, 86400] s (0: no limit), got {}", def.time_limit_s));
  const auto& names = decision::strategyNames();
  std::set<std::string> seen_strategies;
  for (const std::string& s : def.strategies) {
    problems.check(std::find(names.begin(), names.end(), s) != names.end(), "<cli>", "--strategies",
                   fmt::format("unknown strategy '{}' (grasp-only, fixed, adaptive)", s));
    problems.check(seen_strategies.insert(s).second, "<cli>", "--strategies", fmt::format("'{}' given twice", s));
  }
  for (const std::string& o : def.overrides) {
    const std::string key = o.substr(0, o.find('='));
    problems.check(key != "strategy", "<cli>", "--set",
                   "'" + o + "': the strategy is chosen with --strategies, not --set");
  }
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    problems.add("<cli>", "--shard", fmt::format("{}/{} is not K/N with 0 <= K < N", shard_index, shard_count));
  }
  problems.throwIfAny();

  // Scenarios: loaded (validated) here, recorded by portable path and text hash.
  ordered_json scenarios = ordered_json::array();
  std::set<std::string> scenario_names;
  for (const std::string& file : def.scenario_files) {
    const sim::ScenarioSpec spec = sim::loadScenario(fs::absolute(file).string());
    if (!scenario_names.insert(spec.name).second) {
      throw InputError(file, "name", fmt::format("scenario name '{}' appears twice in --scenarios", spec.name));
    }
    scenarios.push_back({{"name", spec.name},
                         {"file", sim::portableScenarioFile(spec)},
                         {"hash", hashHex(readFileOrEmpty(file))},
                         {"seed", spec.seed}});
  }

  // The resolved config of each strategy (bad --config/--set fail here, before any episode).
  ordered_json config_hashes = ordered_json::object();
  ordered_json model_hashes = ordered_json::object();
  for (const std::string& s : def.strategies) {
    std::vector<std::string> overrides = {"strategy=" + s};
    overrides.insert(overrides.end(), def.overrides.begin(), def.overrides.end());
    const decision::InteractionConfig config = decision::loadInteractionConfig(def.config_file, overrides);
    config_hashes[s] = decision::configHash(config);
    const fs::path model = decision::likelihoodModelPath(config);
    if (!fs::exists(model)) throw InputError(model.string(), "likelihood_model", "file does not exist");
    model_hashes[s] = hashHex(readFileOrEmpty(model));
  }

  ordered_json m;
  m["format"] = metrics::kBatchFormat;
  m["batch"] = {{"scenarios", scenarios},
                {"strategies", def.strategies},
                {"episodes", def.episodes},
                {"config_file", def.config_file},
                {"overrides", def.overrides},
                {"config_hashes", config_hashes},
                {"likelihood_model_hashes", model_hashes},
                {"time_limit_s", def.time_limit_s},
                {"seed_rule", "deriveSeed(scenario seed, episode index)"}};
  m["shard"] = {{"index", shard_index}, {"count", shard_count}};
  m["build"] = {{"software_version", sim::softwareVersion()},
                {"git_commit", SINGULATE_GIT_COMMIT},
                {"executable_hash", executableHash()},  // --resume refuses to mix builds
                {"dependencies", dependencyVersions()}};
  return m;
}

}  // namespace singulate::cli
