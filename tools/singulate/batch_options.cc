#include "tools/singulate/batch_options.h"

namespace singulate::cli {

void addBatchDefinitionOptions(CLI::App* cmd, BatchDefinition* def, const std::string& episodes_help) {
  cmd->add_option("--scenarios", def->scenario_files, "scenario YAML files")->required()->check(CLI::ExistingFile);
  cmd->add_option("--strategies", def->strategies, "grasp-only | fixed | adaptive (one or more)")->required();
  cmd->add_option("--episodes", def->episodes, episodes_help)->required();
  cmd->add_option("--config", def->config_file, "interaction config YAML (default: all defaults)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", def->overrides, "config override dotted.key=value (repeatable), e.g. max_actions=30");
  cmd->add_option("--time-limit", def->time_limit_s,
                  "per-episode limit on CPU seconds (wall-clock backstop 10x), 0: none (default 1800)");
}

}  // namespace singulate::cli
