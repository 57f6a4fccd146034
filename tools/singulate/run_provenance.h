#pragma once
// What `singulate run --out DIR` writes into DIR/run.json so that the episode can be
// re-run exactly (`singulate replay DIR`): the inputs as given (scenario file, seed,
// config file, overrides), their hashes, and the build (the executable's hash).
//
// run.json is provenance, like timing.json: it holds absolute paths, so it is not one
// of the byte-identical outputs (episode.jsonl, summary.json).

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/hash.h"

namespace singulate::cli {

struct RunProvenance {
  std::string scenario_file;           ///< absolute path; empty for the embedded default
  std::string scenario_as_given;       ///< the path as given on the command line (summary.json's scenario.file)
  std::string scenario_hash;           ///< fnv1a64 of the scenario's text, 16 hex digits
  std::uint64_t seed = 0;              ///< the pile seed the episode ran with
  std::string config_file;             ///< absolute path; empty for all defaults
  std::vector<std::string> overrides;  ///< every override in order, named flags first (strategy=...)
  std::string executable_hash;         ///< executableHash() of the binary that ran it
  std::string data_dir;                ///< the data folder (robot, items, models) it read, canonical
  std::string software_version;
};

nlohmann::ordered_json toJson(const RunProvenance& provenance);

/// Reads DIR/run.json. Throws InputError naming the file and field when it is missing
/// (with a hint) or malformed.
RunProvenance readRunProvenance(const std::filesystem::path& episode_dir);

/// The scenario's text hash as RunProvenance records it ("" = the embedded default).
std::string scenarioHash(const std::string& scenario_file);

/// dataDir(), canonical: where the robot, item and model files come from.
std::string canonicalDataDir();

/// Identity of this executable: the hash of its bytes. A rebuild that changes the code
/// changes it.
std::string executableHash();

}  // namespace singulate::cli
