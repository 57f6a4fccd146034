#include "metrics/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "common/error.h"
#include "metrics/paper_table2.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A required member of a JSON object, with the dotted field name in errors.
const json& member(const json& object, const std::string& key, const std::string& file, const std::string& field) {
  if (!object.is_object() || !object.contains(key)) throw InputError(file, field, "missing");
  return object.at(key);
}

int intMember(const json& object, const std::string& key, const std::string& file, const std::string& field) {
  const json& v = member(object, key, file, field);
  if (!v.is_number_integer()) throw InputError(file, field, "must be an integer, got " + v.dump());
  return v.get<int>();
}

double numberMember(const json& object, const std::string& key, const std::string& file, const std::string& field) {
  const json& v = member(object, key, file, field);
  if (!v.is_number()) throw InputError(file, field, "must be a number, got " + v.dump());
  return v.get<double>();
}

std::string describe(const EpisodeKey& k) {
  return fmt::format("({}, {}, episode {})", k.scenario, k.strategy, k.episode);
}

/// Missing episodes (sorted by key) by (scenario, strategy): "paper_b/fixed episodes 1,
/// 3; paper_b/adaptive episode 3". Long lists end in "and N more". "" when there are none.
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

// Order of strategies in paired differences: the later one is the minuend.
int strategyRank(const std::string& s) {
  if (s == "grasp-only") return 0;
  if (s == "fixed") return 1;
  if (s == "adaptive") return 2;
  return 3;
}

// Names in `order`, then any in `seen` not yet listed, in order of appearance.
std::vector<std::string> completeOrder(std::vector<std::string> order, const std::vector<std::string>& seen) {
  for (const std::string& s : seen)
    if (std::find(order.begin(), order.end(), s) == order.end()) order.push_back(s);
  return order;
}

RateEstimate pooledRate(std::int64_t k, std::int64_t n) {
  // More successes than trials cannot be a binomial count (e.g. counted > actual);
  // the rate is still shown, without an interval.
  if (k > n) {
    RateEstimate e;
    e.successes = k;
    e.trials = n;
    e.rate = n == 0 ? kNaN : static_cast<double>(k) / n;
    e.lo = e.hi = kNaN;
    return e;
  }
  return wilsonInterval(k, n);
}

}  // namespace

// ---------------------------------------------------------------------------------
// Per-episode values.

Table2Row table2FromSummary(const json& summary, const std::string& file, const std::string& where) {
  const json& t = member(summary, "table2", file, where + ": summary.table2");
  const auto count = [&](const char* key) { return intMember(t, key, file, where + ": summary.table2." + key); };
  Table2Row r;
  r.actual = count("actual");
  r.counted = count("counted");
  r.grasp_attempts = count("grasp_attempts");
  r.pushes = count("pushes");
  r.single = count("single");
  r.lucky = count("lucky");
  r.cluttered = count("cluttered");
  r.multiple = count("multiple");
  r.empty_single = count("empty_single");
  r.empty_multiple = count("empty_multiple");
  r.lost = count("lost");
  r.robot_time_s = numberMember(t, "robot_time_s", file, where + ": summary.table2.robot_time_s");
  // Ratios follow table2.h (x / 0 = 0); episodeValue() tells undefined ones apart.
  r.count_accuracy = safeRatio(r.counted, r.actual);
  r.single_per_attempt = safeRatio(r.single, r.grasp_attempts);
  r.single_plus_lucky_per_attempt = safeRatio(r.single + r.lucky, r.grasp_attempts);
  r.grasps_per_counted = safeRatio(r.grasp_attempts, r.counted);
  r.pushes_per_counted = safeRatio(r.pushes, r.counted);
  r.minutes_per_counted = safeRatio(r.robot_time_s / 60.0, r.counted);
  return r;
}

const std::vector<std::string>& table2MeanColumns() {
  static const std::vector<std::string> kColumns = {
      "actual",         "counted",        "count_accuracy",     "grasp_attempts",
      "pushes",         "single",         "lucky",              "cluttered",
      "multiple",       "empty_single",   "empty_multiple",     "lost",
      "single_per_attempt", "single_plus_lucky_per_attempt", "grasps_per_counted", "pushes_per_counted",
      "minutes_per_counted", "grasp_errors_per_attempt"};
  return kColumns;
}

std::optional<double> episodeValue(const Table2Row& r, const std::string& column) {
  // Ratio of two numbers, undefined (nullopt) when the denominator is 0.
  const auto ratio = [](double num, double den) -> std::optional<double> {
    if (den == 0.0) return std::nullopt;
    return num / den;
  };
  const int errors = r.multiple + r.empty_single + r.empty_multiple;
  if (column == "actual") return r.actual;
  if (column == "counted") return r.counted;
  if (column == "count_accuracy") return ratio(r.counted, r.actual);
  if (column == "grasp_attempts") return r.grasp_attempts;
  if (column == "pushes") return r.pushes;
  if (column == "single") return r.single;
  if (column == "lucky") return r.lucky;
  if (column == "cluttered") return r.cluttered;
  if (column == "multiple") return r.multiple;
  if (column == "empty_single") return r.empty_single;
  if (column == "empty_multiple") return r.empty_multiple;
  if (column == "lost") return r.lost;
  if (column == "single_per_attempt") return ratio(r.single, r.grasp_attempts);
  if (column == "single_plus_lucky_per_attempt") return ratio(r.single + r.lucky, r.grasp_attempts);
  if (column == "grasps_per_counted") return ratio(r.grasp_attempts, r.counted);
  if (column == "pushes_per_counted") return ratio(r.pushes, r.counted);
  if (column == "minutes_per_counted") return ratio(r.robot_time_s / 60.0, r.counted);
  if (column == "grasp_errors_per_attempt") return ratio(errors, r.grasp_attempts);
  throw std::invalid_argument("episodeValue: unknown column " + column);
}

const std::vector<std::string>& pairedMetrics() {
  static const std::vector<std::string> kMetrics = {"grasp_errors_per_attempt", "count_accuracy",
                                                    "pushes_per_counted", "minutes_per_counted"};
  return kMetrics;
}

// ---------------------------------------------------------------------------------
// Merging the folders of one batch.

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
      throw InputError(file, "shard.count",
                       fmt::format("{} vs {} in {}: shards of another split of the batch", count, m.shard_count,
                                   first_file));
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
        throw InputError(file, where, fmt::format("episode {} is already in {}", describe(k), it->second));
      if (k.episode % m.shard_count != m.shards[i])
        throw InputError(file, where,
                         fmt::format("episode {} does not belong to this folder's shard {}/{}", k.episode,
                                     m.shards[i], m.shard_count));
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

// ---------------------------------------------------------------------------------
// Aggregation.

BatchReport aggregate(const std::vector<EpisodeResultLine>& lines, const std::vector<std::string>& scenarios,
                      const std::vector<std::string>& strategies, const std::string& file) {
  // Group the lines by (scenario, strategy); keys must be unique.
  std::vector<std::string> seen_scenarios;
  std::vector<std::string> seen_strategies;
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeResultLine*>> groups;
  std::set<EpisodeKey> keys;
  for (const EpisodeResultLine& line : lines) {
    if (!keys.insert(line.key).second)
      throw InputError(file, "", fmt::format("episode {} occurs twice", describe(line.key)));
    seen_scenarios.push_back(line.key.scenario);
    seen_strategies.push_back(line.key.strategy);
    groups[{line.key.scenario, line.key.strategy}].push_back(&line);
  }
  const std::vector<std::string> scenario_order = completeOrder(scenarios, seen_scenarios);
  const std::vector<std::string> strategy_order = completeOrder(strategies, seen_strategies);

  BatchReport report;
  // Done rows per (scenario, strategy), by episode index, for the paired differences.
  std::map<std::pair<std::string, std::string>, std::map<int, Table2Row>> done_rows;
  for (const std::string& scenario : scenario_order) {
    for (const std::string& strategy : strategy_order) {
      StrategyReport s;
      s.scenario = scenario;
      s.strategy = strategy;
      std::map<int, Table2Row>& rows = done_rows[{scenario, strategy}];
      std::set<int> pushes_before_grasp;
      bool pbg_unknown = false;
      // Split done and failed episodes; parse the done ones' rows.
      for (const EpisodeResultLine* line : groups[{scenario, strategy}]) {
        if (line->failed) {
          ++s.episodes_failed;
          s.failures.push_back(fmt::format("episode {}: {}", line->key.episode, line->failure));
          continue;
        }
        ++s.episodes_done;
        const std::string where = describe(line->key);
        rows[line->key.episode] = table2FromSummary(line->summary, file, where);
        const json& summary = line->summary;
        if (!summary.contains("status") || summary["status"] != "complete") ++s.episodes_incomplete;
        const json* config = summary.contains("config") ? &summary["config"] : nullptr;
        if (config && config->is_object() && config->contains("pushes_before_grasp") &&
            (*config)["pushes_before_grasp"].is_number_integer())
          pushes_before_grasp.insert((*config)["pushes_before_grasp"].get<int>());
        else
          pbg_unknown = true;
      }
      if (pushes_before_grasp.size() == 1 && !pbg_unknown) s.pushes_before_grasp = *pushes_before_grasp.begin();
      s.paper_pile = paperPile(scenario);
      s.paper_strategy = paperStrategy(strategy, s.pushes_before_grasp);

      // Per-episode means over the episodes where each column is defined.
      for (const std::string& column : table2MeanColumns()) {
        std::vector<double> values;
        for (const auto& [episode, row] : rows)
          if (const std::optional<double> v = episodeValue(row, column)) values.push_back(*v);
        s.means[column] = tInterval(values);
      }

      // Pooled sums over the done episodes.
      std::int64_t actual = 0, counted = 0, attempts = 0, single = 0, lucky = 0, errors = 0;
      std::vector<double> v_attempts, v_pushes, v_minutes, v_counted;
      for (const auto& [episode, row] : rows) {
        actual += row.actual;
        counted += row.counted;
        attempts += row.grasp_attempts;
        single += row.single;
        lucky += row.lucky;
        errors += row.multiple + row.empty_single + row.empty_multiple;
        v_attempts.push_back(row.grasp_attempts);
        v_pushes.push_back(row.pushes);
        v_minutes.push_back(row.robot_time_s / 60.0);
        v_counted.push_back(row.counted);
      }
      s.count_accuracy = pooledRate(counted, actual);
      s.single_per_attempt = pooledRate(single, attempts);
      s.single_plus_lucky_per_attempt = pooledRate(single + lucky, attempts);
      s.grasp_errors_per_attempt = pooledRate(errors, attempts);
      s.grasps_per_counted = ratioInterval(v_attempts, v_counted);
      s.pushes_per_counted = ratioInterval(v_pushes, v_counted);
      s.minutes_per_counted = ratioInterval(v_minutes, v_counted);
      report.rows.push_back(std::move(s));
    }
  }

  // Paired differences: the later strategy (grasp-only < fixed < adaptive < others)
  // minus the earlier, per scenario and metric, over the episode indices both have done.
  std::vector<std::string> ranked = strategy_order;
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const std::string& a, const std::string& b) { return strategyRank(a) < strategyRank(b); });
  for (const std::string& scenario : scenario_order) {
    for (std::size_t j = ranked.size(); j-- > 1;) {
      for (std::size_t i = j; i-- > 0;) {
        const auto& minuend = done_rows[{scenario, ranked[j]}];
        const auto& subtrahend = done_rows[{scenario, ranked[i]}];
        for (const std::string& metric : pairedMetrics()) {
          std::vector<double> diffs, a_values, b_values;
          for (const auto& [episode, row_a] : minuend) {
            const auto it = subtrahend.find(episode);
            if (it == subtrahend.end()) continue;
            const std::optional<double> a = episodeValue(row_a, metric);
            const std::optional<double> b = episodeValue(it->second, metric);
            if (!a || !b) continue;
            diffs.push_back(*a - *b);
            a_values.push_back(*a);
            b_values.push_back(*b);
          }
          PairedDifference d;
          d.scenario = scenario;
          d.minuend = ranked[j];
          d.subtrahend = ranked[i];
          d.metric = metric;
          d.difference = tInterval(diffs);
          d.mean_minuend = tInterval(a_values).mean;
          d.mean_subtrahend = tInterval(b_values).mean;
          report.differences.push_back(std::move(d));
        }
      }
    }
  }
  return report;
}

}  // namespace singulate::metrics
