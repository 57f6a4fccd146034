#pragma once
// Shared by subcommands: the scenario from --scenario, or the embedded default.

#include <optional>
#include <string>

#include "sim/scenario/scenario.h"

namespace singulate::cli {

inline sim::ScenarioSpec loadScenarioOrDefault(const std::string& path) {
  return path.empty() ? sim::defaultScenario() : sim::loadScenario(path);
}

}  // namespace singulate::cli
