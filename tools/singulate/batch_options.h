#pragma once
// The command-line options that define a batch, shared by `singulate batch` and
// `singulate sweep` so the two spell, check and document them the same way.

#include <CLI/CLI.hpp>

#include <string>

#include "tools/singulate/batch_runner.h"

namespace singulate::cli {

/// Adds --scenarios, --strategies, --episodes, --config, --set and --time-limit to `cmd`,
/// writing into `def`. `episodes_help` says what one episode count is per.
void addBatchDefinitionOptions(CLI::App* cmd, BatchDefinition* def, const std::string& episodes_help);

}  // namespace singulate::cli
