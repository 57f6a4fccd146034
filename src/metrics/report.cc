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
#include "decision/episode_config.h"
#include "metrics/paper_table2.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Order of strategies in paired differences, the paper's (decision::strategyNames), then
// any other name: the later one is the minuend.
int strategyRank(const std::string& s) {
  const std::vector<std::string>& names = decision::strategyNames();
  return static_cast<int>(std::find(names.begin(), names.end(), s) - names.begin());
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
      throw InputError(file, "", fmt::format("episode {} occurs twice", describeEpisode(line.key)));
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
        const std::string where = describeEpisode(line->key);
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
