// `singulate config` prints every effective setting: the interaction config (with --config
// and --set applied) and a scenario's camera, noise, physics and manipulation sections, as
// JSON in the keys the YAML files take. What a run would use, without running it.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "decision/episode_config.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/scenario_loading.h"

namespace singulate::cli {
namespace {

struct ConfigOptions {
  std::string config;
  std::vector<std::string> overrides;
  std::string scenario;
};

int runConfig(const ConfigOptions& o) {
  const decision::InteractionConfig config = decision::loadInteractionConfig(o.config, o.overrides);
  const sim::ScenarioSpec spec = loadScenarioOrDefault(o.scenario);
  nlohmann::ordered_json out;
  out["interaction"] = decision::toJson(config);
  out["interaction_config_hash"] = decision::configHash(config);
  out["scenario"] = {{"name", spec.name},
                     {"camera", configToJson(spec.camera)},
                     {"noise", configToJson(spec.noise)},
                     {"physics", configToJson(spec.physics)},
                     {"manipulation", configToJson(spec.manipulation)}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

void addConfigCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<ConfigOptions>();
  CLI::App* cmd =
      app.add_subcommand("config", "Print every effective setting (interaction config and scenario sections) as JSON");
  cmd->add_option("--config", o->config, "interaction config YAML (default: all defaults)")->check(CLI::ExistingFile);
  cmd->add_option("--set", o->overrides, "config override dotted.key=value (repeatable), e.g. ratio_threshold=8");
  cmd->add_option("--scenario", o->scenario, "scenario YAML (default: the embedded default scenario)")
      ->check(CLI::ExistingFile);
  cmd->callback([o, run] { *run = [o] { return runConfig(*o); }; });
}

}  // namespace singulate::cli
