#include "tools/singulate/run_provenance.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"
#include "common/hash.h"
#include "common/paths.h"
#include "decision/episode_config.h"
#include "sim/scenario/scenario.h"

namespace singulate::cli {

std::string executableHash() {
  static const std::string hash = [] {
    std::ifstream in("/proc/self/exe", std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str().empty() ? std::string() : hashHex(bytes.str());
  }();
  return hash;
}

std::string canonicalDataDir() {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::weakly_canonical(dataDir(), ec);
  return (ec ? dataDir() : dir).string();
}

std::string scenarioHash(const std::string& scenario_file) {
  return hashHex(scenario_file.empty() ? sim::defaultScenarioText() : readInputFile(scenario_file, "scenario file"));
}

nlohmann::ordered_json toJson(const RunProvenance& p) {
  nlohmann::ordered_json j;
  j["scenario_file"] = p.scenario_file;
  j["scenario_as_given"] = p.scenario_as_given;
  j["scenario_hash"] = p.scenario_hash;
  j["seed"] = p.seed;
  j["config_file"] = p.config_file;
  j["overrides"] = p.overrides;
  j["executable_hash"] = p.executable_hash;
  j["data_dir"] = p.data_dir;
  j["software_version"] = p.software_version;
  return j;
}

RunProvenance readRunProvenance(const std::filesystem::path& episode_dir) {
  const std::filesystem::path file = episode_dir / "run.json";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw InputError(file.string(), "",
                     "missing: the folder is not an episode written by `singulate run --out` or `singulate batch` "
                     "of this version (older episodes have no run.json and cannot be replayed)");
  }
  const std::string text = readInputFile(file, "run.json");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file.string(), "", "must be a JSON object");
  RunProvenance p;
  auto shown = [&](const char* name) { return j.contains(name) ? ", got " + j[name].dump() : std::string(); };
  auto text_field = [&](const char* name, std::string* value) {
    if (!j.contains(name) || !j[name].is_string()) {
      throw InputError(file.string(), name, "missing or not a string" + shown(name));
    }
    *value = j[name].get<std::string>();
  };
  text_field("scenario_file", &p.scenario_file);
  text_field("scenario_as_given", &p.scenario_as_given);
  text_field("scenario_hash", &p.scenario_hash);
  text_field("config_file", &p.config_file);
  text_field("executable_hash", &p.executable_hash);
  text_field("data_dir", &p.data_dir);
  text_field("software_version", &p.software_version);
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) {
    throw InputError(file.string(), "seed", "missing or not a non-negative integer" + shown("seed"));
  }
  p.seed = j["seed"].get<std::uint64_t>();
  if (!j.contains("overrides") || !j["overrides"].is_array()) {
    throw InputError(file.string(), "overrides", "missing or not a list" + shown("overrides"));
  }
  for (const auto& o : j["overrides"]) {
    if (!o.is_string()) throw InputError(file.string(), "overrides", "every entry must be a string, got " + o.dump());
    p.overrides.push_back(o.get<std::string>());
  }
  return p;
}

}  // namespace singulate::cli
