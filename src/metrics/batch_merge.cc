#include "metrics/batch_merge.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <set>

#include "common/error.h"
#include "metrics/json_members.h"
#include "metrics/table2.h"

namespace singulate::metrics {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string describeEpisode(const EpisodeKey& k) {
  return fmt::format("({}, {}, episode {})", k.scenario, k.strategy, k.episode);
}

std::string missingEpisodesText(const std::vector<MissingEpisode>& missing) {
  constexpr std::size_t kListed = 10;
  std::vector<std::string> groups;
  std::vector<int> episodes;
  std::string group;
  const auto flush = [&] {
    if (episodes.empty()) return;
    std::string text = fmt::format("{} episode{} ", group, episodes.size() == 1 ? "" : "s");
    for (std::size_t i = 0; i < std::min(episodes.size(), kListed); ++i) {
      if (i > 0) text += ", ";
      text += std::to_string(episodes[i]);
    }
    if (episodes.size() > kListed) text += fmt::format(" and {} more", episodes.size() - kListed);
    groups.push_back(text);
    episodes.clear();
  };
  for (const MissingEpisode& e : missing) {
    const std::string g = e.key.scenario + "/" + e.key.strategy;
    if (g != group) flush();
    group = g;
    episodes.push_back(e.key.episode);
  }
  flush();
  return fmt::format("{}", fmt::join(groups, "; "));
}

MergedBatch loadBatch(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("<cli>", "DIR", "no result folder given");
  MergedBatch m;
  m.dirs = dirs;

  // Manifests: the first defines the batch; the others must agree except in "shard".
  std::vector<nlohmann::ordered_json> manifests;
  for (const fs::path& dir : dirs) manifests.push_back(readManifest(dir));
  m.manifest = manifests.front();
  const std::string first_file = (dirs.front() / "manifest.json").string();
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    const std::string diff = manifestMismatch(manifests.front(), manifests[i], /*ignore_shard=*/true);
    if (!diff.empty())
      throw InputError((dirs[i] / "manifest.json").string(), "",
                       fmt::format("not the same batch as {} (folders of one batch differ only in \"shard\"): {}",
                                   first_file, diff));
  }
  // Plain json copies: member() takes json, and an ordered_json argument would bind to a temporary.
  const json first_manifest = m.manifest;
  const json& batch = member(first_manifest, "batch", first_file, "batch");
  for (const json& s : member(batch, "scenarios", first_file, "batch.scenarios")) {
    const json& name = member(s, "name", first_file, "batch.scenarios[].name");
    if (!name.is_string()) throw InputError(first_file, "batch.scenarios[].name", "must be a string");
    m.scenarios.push_back(name.get<std::string>());
  }
  for (const json& s : member(batch, "strategies", first_file, "batch.strategies")) {
    if (!s.is_string()) throw InputError(first_file, "batch.strategies", "must hold strings, got " + s.dump());
    m.strategies.push_back(s.get<std::string>());
  }
  for (const auto* names : {&m.scenarios, &m.strategies}) {
    std::set<std::string> seen_names;
    for (const std::string& n : *names)
      if (!seen_names.insert(n).second)
        throw InputError(first_file, names == &m.scenarios ? "batch.scenarios" : "batch.strategies",
                         fmt::format("'{}' appears twice", n));
  }
  m.episodes = intMember(batch, "episodes", first_file, "batch.episodes");
  // The report's work grows with the batch's size: bound it as `singulate batch` does.
  if (m.episodes < 1 || m.episodes > kMaxBatchEpisodes)
    throw InputError(first_file, "batch.episodes",
                     fmt::format("must be in [1, {}], got {}", kMaxBatchEpisodes, m.episodes));
  if (m.scenarios.size() * m.strategies.size() > kMaxBatchEpisodes)
    throw InputError(first_file, "batch",
                     fmt::format("{} scenarios x {} strategies: at most {} (scenario, strategy) pairs",
                                 m.scenarios.size(), m.strategies.size(), kMaxBatchEpisodes));

  // Shards: one count, each index at most once.
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string file = (dirs[i] / "manifest.json").string();
    const json manifest = manifests[i];
    const json& shard = member(manifest, "shard", file, "shard");
    const int index = intMember(shard, "index", file, "shard.index");
    const int count = intMember(shard, "count", file, "shard.count");
    if (count < 1 || index < 0 || index >= count)
      throw InputError(file, "shard", fmt::format("index {} of count {} is not a shard", index, count));
    if (i == 0) m.shard_count = count;
    if (count != m.shard_count)
      throw InputError(
          file, "shard.count",
          fmt::format("{} vs {} in {}: shards of another split of the batch", count, m.shard_count, first_file));
    if (std::find(m.shards.begin(), m.shards.end(), index) != m.shards.end())
      throw InputError(file, "shard.index", fmt::format("shard {}/{} is given twice", index, count));
    m.shards.push_back(index);
  }

  // Results: every line checked against the batch and its folder's shard, keys unique.
  std::map<EpisodeKey, std::string> seen;  // key -> "file line N"
  std::vector<std::pair<EpisodeResultLine, fs::path>> all;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const fs::path results = dirs[i] / "results.jsonl";
    const std::string file = results.string();
    if (!fs::exists(results)) m.warnings.push_back(fmt::format("{}: no results yet", file));
    ResultsFile rf = readResultsFile(results);
    if (rf.truncated_last_line)
      m.warnings.push_back(fmt::format(
          "{}: the last line is incomplete (the batch stopped while writing it); it is ignored, not counted "
          "(`singulate batch --resume` runs that episode again)",
          file));
    for (std::size_t l = 0; l < rf.lines.size(); ++l) {
      EpisodeResultLine& line = rf.lines[l];
      const std::string where = fmt::format("line {}", l + 1);
      const EpisodeKey& k = line.key;
      if (std::find(m.scenarios.begin(), m.scenarios.end(), k.scenario) == m.scenarios.end())
        throw InputError(file, where, fmt::format("scenario \"{}\" is not in the batch's manifest", k.scenario));
      if (std::find(m.strategies.begin(), m.strategies.end(), k.strategy) == m.strategies.end())
        throw InputError(file, where, fmt::format("strategy \"{}\" is not in the batch's manifest", k.strategy));
      if (k.episode < 0 || k.episode >= m.episodes)
        throw InputError(file, where, fmt::format("episode {} is outside 0..{}", k.episode, m.episodes - 1));
      // A key twice (within or across folders) before the shard check, so a line copied
      // into another shard is named as the duplicate it is.
      const std::string here = fmt::format("{} {}", file, where);
      const auto [it, inserted] = seen.emplace(k, here);
      if (!inserted)
        throw InputError(file, where, fmt::format("episode {} is already in {}", describeEpisode(k), it->second));
      if (k.episode % m.shard_count != m.shards[i])
        throw InputError(file, where,
                         fmt::format("episode {} does not belong to this folder's shard {}/{}", k.episode, m.shards[i],
                                     m.shard_count));
      // A done line must carry a usable Table II row; check it here, where the line is known.
      if (!line.failed) (void)table2FromSummary(line.summary, file, where);
      all.emplace_back(std::move(line), dirs[i]);
    }
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first.key < b.first.key; });
  for (auto& [line, dir] : all) {
    m.lines.push_back(std::move(line));
    m.line_dirs.push_back(dir);
  }

  // Completeness: every episode of the batch without a line, named by shard. Lines are
  // unique and in range, so the count is exact; the list stops at kMaxListedMissing, which
  // bounds this loop by the lines read plus that cap.
  std::set<EpisodeKey> present;
  for (const EpisodeResultLine& line : m.lines) present.insert(line.key);
  const std::size_t batch_size = m.scenarios.size() * m.strategies.size() * static_cast<std::size_t>(m.episodes);
  m.missing_count = batch_size - m.lines.size();
  for (std::size_t s = 0; s < m.scenarios.size() && m.missing.size() < std::min(m.missing_count, kMaxListedMissing);
       ++s)
    for (std::size_t t = 0; t < m.strategies.size() && m.missing.size() < std::min(m.missing_count, kMaxListedMissing);
         ++t)
      for (int e = 0; e < m.episodes && m.missing.size() < std::min(m.missing_count, kMaxListedMissing); ++e) {
        const EpisodeKey k{m.scenarios[s], m.strategies[t], e};
        if (present.count(k)) continue;
        const int shard = e % m.shard_count;
        const auto given = std::find(m.shards.begin(), m.shards.end(), shard);
        m.missing.push_back({k, shard, given == m.shards.end() ? fs::path() : dirs[given - m.shards.begin()]});
      }
  std::sort(m.missing.begin(), m.missing.end(),
            [](const MissingEpisode& a, const MissingEpisode& b) { return a.key < b.key; });
  if (m.missing_count > 0) {
    m.warnings.push_back(
        fmt::format("{} of {} episodes of the batch have no result line yet: the report covers the {} that do "
                    "(missing_episodes.csv lists {})",
                    m.missing_count, batch_size, batch_size - m.missing_count,
                    m.missing.size() < m.missing_count ? fmt::format("the first {}", m.missing.size()) : "them"));
    std::map<int, std::vector<MissingEpisode>> by_shard;
    for (const MissingEpisode& e : m.missing) by_shard[e.shard].push_back(e);
    for (const auto& [shard, episodes] : by_shard) {
      const std::string listed = missingEpisodesText(episodes);
      const auto given = std::find(m.shards.begin(), m.shards.end(), shard);
      m.warnings.push_back(
          given == m.shards.end()
              ? fmt::format("shard {}/{}: its folder was not given; no result for {}", shard, m.shard_count, listed)
              : fmt::format("shard {}/{} ({}): no result for {}", shard, m.shard_count,
                            dirs[given - m.shards.begin()].string(), listed));
    }
  }
  return m;
}

}  // namespace singulate::metrics
