#include "metrics/grasps_by_type.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "metrics/grasp_outcome.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The Table I outcome of a key, or throws naming the line's field.
GraspOutcome outcomeFromKey(const json& value, const std::string& file, const std::string& field) {
  if (value.is_string()) {
    for (int i = 0; i < kNumGraspOutcomes; ++i) {
      const auto outcome = static_cast<GraspOutcome>(i);
      if (value.get<std::string>() == toString(outcome)) return outcome;
    }
  }
  throw InputError(file, field,
                   fmt::format("{} is not a Table I outcome (single, lucky, cluttered, multiple, empty_single, "
                               "empty_multiple)",
                               value.dump()));
}

TypeGraspCounts& countsOf(std::vector<std::pair<std::string, TypeGraspCounts>>& by_type, const std::string& type) {
  const auto it = std::find_if(by_type.begin(), by_type.end(), [&](const auto& p) { return p.first == type; });
  if (it != by_type.end()) return it->second;
  by_type.emplace_back(type, TypeGraspCounts{});
  return by_type.back().second;
}

// The types sort alphabetically, the unknown type last.
bool typeBefore(const std::string& a, const std::string& b) {
  const bool a_unknown = a == kUnknownItemType;
  const bool b_unknown = b == kUnknownItemType;
  if (a_unknown != b_unknown) return b_unknown;
  return a < b;
}

}  // namespace

EpisodeGraspTypes readEpisodeGraspTypes(const fs::path& file_path) {
  const std::string file = file_path.string();
  std::ifstream in(file_path, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot be read");
  EpisodeGraspTypes result;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("line {}", number);
    // One action: its truth record.
    json line;
    try {
      line = json::parse(text);
    } catch (const json::parse_error& e) {
      throw InputError(file, where, fmt::format("not JSON: {}", e.what()));
    }
    if (!line.is_object() || !line.contains("truth") || !line["truth"].is_object())
      throw InputError(file, where + ": truth", "missing or not an object");
    const json& truth = line["truth"];

    // Executed grasps only: they alone carry an outcome.
    if (!truth.contains("outcome")) continue;
    const GraspOutcome outcome = outcomeFromKey(truth["outcome"], file, where + ": truth.outcome");
    const json* ids = truth.contains("target_item_ids") ? &truth["target_item_ids"] : nullptr;
    if (!ids || !ids->is_array() ||
        !std::all_of(ids->begin(), ids->end(), [](const json& v) { return v.is_number_integer(); }))
      throw InputError(file, where + ": truth.target_item_ids",
                       fmt::format("must be an array of item ids, got {}", ids ? ids->dump() : "nothing"));
    if (ids->empty()) {
      ++result.no_item_grasps;
      continue;
    }
    if (ids->size() > 1) continue;

    // A single-item unit: the item's type, when the log has it.
    if (outcome != GraspOutcome::kSingle && outcome != GraspOutcome::kCluttered &&
        outcome != GraspOutcome::kEmptySingle)
      throw InputError(file, where + ": truth.outcome",
                       fmt::format("\"{}\" is an outcome of a target of several items, but target_item_ids is {}",
                                   toString(outcome), ids->dump()));
    std::string type = kUnknownItemType;
    if (truth.contains("target_item_types")) {
      const json& types = truth["target_item_types"];
      if (!types.is_array() || types.size() != ids->size() || !types[0].is_string() ||
          types[0].get<std::string>().empty())
        throw InputError(file, where + ": truth.target_item_types",
                         fmt::format("must be an array of type names as long as target_item_ids {}, got {}",
                                     ids->dump(), types.dump()));
      type = types[0].get<std::string>();
    } else {
      result.types_known = false;
    }
    TypeGraspCounts& c = countsOf(result.by_type, type);
    ++c.grasps;
    if (outcome == GraspOutcome::kSingle) ++c.single;
    if (outcome == GraspOutcome::kCluttered) ++c.cluttered;
    if (outcome == GraspOutcome::kEmptySingle) ++c.empty_single;
  }
  return result;
}

GraspsByType graspsByType(const MergedBatch& batch) {
  GraspsByType report;
  // Sums per (scenario, strategy) over the done episodes' logs.
  std::map<std::pair<std::string, std::string>, std::map<std::string, TypeGraspCounts>> sums;
  for (std::size_t i = 0; i < batch.lines.size(); ++i) {
    const EpisodeResultLine& line = batch.lines[i];
    if (line.failed) continue;
    const fs::path log = episodeDir(batch.line_dirs[i], line.key) / "episode.jsonl";
    if (!fs::exists(log)) {
      ++report.episodes_without_log;
      continue;
    }
    const EpisodeGraspTypes episode = readEpisodeGraspTypes(log);
    ++report.episodes_read;
    if (!episode.types_known) ++report.episodes_without_types;
    report.no_item_grasps += episode.no_item_grasps;
    std::map<std::string, TypeGraspCounts>& group = sums[{line.key.scenario, line.key.strategy}];
    for (const auto& [type, c] : episode.by_type) {
      TypeGraspCounts& s = group[type];
      s.grasps += c.grasps;
      s.single += c.single;
      s.cluttered += c.cluttered;
      s.empty_single += c.empty_single;
    }
  }

  // Rows in the batch's order, types alphabetical with the unknown type last.
  for (const std::string& scenario : batch.scenarios) {
    for (const std::string& strategy : batch.strategies) {
      const auto it = sums.find({scenario, strategy});
      if (it == sums.end()) continue;
      std::vector<std::string> types;
      for (const auto& [type, c] : it->second) types.push_back(type);
      std::sort(types.begin(), types.end(), typeBefore);
      for (const std::string& type : types) {
        TypeGraspRow row;
        row.scenario = scenario;
        row.strategy = strategy;
        row.type = type;
        row.counts = it->second.at(type);
        row.empty_single_rate = wilsonInterval(row.counts.empty_single, row.counts.grasps);
        report.rows.push_back(std::move(row));
      }
    }
  }

  // What the table leaves out or cannot tell.
  if (report.episodes_without_log > 0)
    report.notes.push_back(fmt::format(
        "{} done episode(s) have no episode.jsonl in their episode folder; their grasps are left out of the "
        "per-type table",
        report.episodes_without_log));
  if (report.episodes_without_types > 0)
    report.notes.push_back(fmt::format(
        "{} of {} episode log(s) have no item types in their truth records (truth.target_item_types; logs written "
        "by an older build): their single-item grasps are listed under type \"{}\". Run the batch again with this "
        "build for per-type figures",
        report.episodes_without_types, report.episodes_read, kUnknownItemType));
  if (report.no_item_grasps > 0)
    report.notes.push_back(fmt::format(
        "{} grasp(s) aimed at units that held no item (Table II counts them in the single column) have no item "
        "type and are left out of the per-type table",
        report.no_item_grasps));
  return report;
}

}  // namespace singulate::metrics
