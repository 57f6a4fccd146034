#pragma once
// A batch's manifest.json: what the batch is (scenarios with their hashes, strategies,
// episodes, the resolved configs' and models' hashes) and which build ran it (version,
// commit, executable hash, library versions). --resume and shard merges compare it.

#include <nlohmann/json.hpp>

#include "tools/singulate/batch_runner.h"

namespace singulate::cli {

/// The manifest this definition and this build give (format, batch, shard, build).
/// Validates the definition (InputError naming the flag: --scenarios, --strategies,
/// --episodes, --set, --config, --time-limit).
nlohmann::ordered_json makeManifest(const BatchDefinition& def, int shard_index, int shard_count);

/// Versions of the libraries this binary was compiled against (from their headers).
nlohmann::ordered_json dependencyVersions();

}  // namespace singulate::cli
