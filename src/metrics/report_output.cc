#include "metrics/report_output.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------
// Number formatting.

// CSV cell: 6 decimals, empty when undefined.
std::string csvNumber(double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : std::string(); }
std::string csvNumber(const std::optional<double>& v) { return v ? csvNumber(*v) : std::string(); }

// Markdown: "m [lo, hi]", "m" without an interval, "—" when undefined.
std::string mdEstimate(double value, double lo, double hi) {
  if (!std::isfinite(value)) return "—";
  if (!std::isfinite(lo) || !std::isfinite(hi)) return fmt::format("{:.2f}", value);
  return fmt::format("{:.2f} [{:.2f}, {:.2f}]", value, lo, hi);
}

std::string mdValue(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "—"; }

// A CSV cell quoted when it holds a comma, quote or newline (RFC 4180).
std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

bool isCountColumn(const std::string& c) {
  static const std::set<std::string> kCounts = {"actual", "counted",  "grasp_attempts", "pushes",
                                                "single", "lucky",    "cluttered",      "multiple",
                                                "empty_single", "empty_multiple", "lost"};
  return kCounts.count(c) > 0;
}

std::string mdPaper(const std::optional<double>& v, bool count) {
  if (!v) return "—";
  return count ? fmt::format("{:.0f}", *v) : fmt::format("{:.2f}", *v);
}

// The paper's cell of a report row, or nullptr.
const PaperCell* paperCell(const StrategyReport& s, const PaperTable2& paper) {
  if (!s.paper_pile || !s.paper_strategy) return nullptr;
  return paper.find(*s.paper_strategy, *s.paper_pile);
}

// A figure of the paper's cell by the report's column name.
std::optional<double> paperValue(const PaperCell* cell, const std::string& column) {
  if (!cell) return std::nullopt;
  if (column == "grasp_errors_per_attempt") return paperGraspErrorsPerAttempt(*cell);
  return cell->get(column);
}

// One row of the Markdown Table II: its label, which figure of a StrategyReport it
// shows, and the paper's column beside it.
struct MdRow {
  std::string label;
  std::function<std::string(const StrategyReport&)> value;
  std::string paper_column;  ///< empty: no paper figure
};

std::string mdMean(const StrategyReport& s, const std::string& column) {
  const MeanEstimate& m = s.means.at(column);
  std::string text = mdEstimate(m.mean, m.lo, m.hi);
  // Ratio columns leave out episodes with a zero denominator: say so.
  if (m.n != s.episodes_done && s.episodes_done > 0) text += fmt::format(" (n={})", m.n);
  return text;
}

std::vector<MdRow> markdownRows() {
  const auto mean = [](const std::string& column) {
    return [column](const StrategyReport& s) { return mdMean(s, column); };
  };
  const auto rate = [](RateEstimate StrategyReport::*field) {
    return [field](const StrategyReport& s) {
      const RateEstimate& r = s.*field;
      return mdEstimate(r.rate, r.lo, r.hi);
    };
  };
  const auto ratio = [](RatioEstimate StrategyReport::*field) {
    return [field](const StrategyReport& s) {
      const RatioEstimate& r = s.*field;
      return mdEstimate(r.ratio, r.lo, r.hi);
    };
  };
  return {
      {"Episodes done / failed",
       [](const StrategyReport& s) {
         std::string t = fmt::format("{} / {}", s.episodes_done, s.episodes_failed);
         if (s.episodes_incomplete > 0) t += fmt::format(" ({} incomplete)", s.episodes_incomplete);
         return t;
       },
       ""},
      {"Actual number in pile", mean("actual"), "actual"},
      {"Items counted by robot", mean("counted"), "counted"},
      {"Count accuracy, pooled counted/actual (Wilson)", rate(&StrategyReport::count_accuracy), "count_accuracy"},
      {"Count accuracy, per-episode mean (t)", mean("count_accuracy"), "count_accuracy"},
      {"Grasp attempts", mean("grasp_attempts"), "grasp_attempts"},
      {"Perturbation pushes", mean("pushes"), "pushes"},
      {"(i) Single grasp", mean("single"), "single"},
      {"(ii) Lucky grasp", mean("lucky"), "lucky"},
      {"(iii) Cluttered grasp", mean("cluttered"), "cluttered"},
      {"(iv) Multiple grasp", mean("multiple"), "multiple"},
      {"(v) Empty single", mean("empty_single"), "empty_single"},
      {"(vi) Empty multiple", mean("empty_multiple"), "empty_multiple"},
      {"(vii) Lost items", mean("lost"), "lost"},
      {"Single grasps/Attempts, pooled (Wilson)", rate(&StrategyReport::single_per_attempt), "single_per_attempt"},
      {"Single grasps/Attempts, per-episode mean (t)", mean("single_per_attempt"), "single_per_attempt"},
      {"(Single+Lucky)/Attempts, pooled (Wilson)", rate(&StrategyReport::single_plus_lucky_per_attempt),
       "single_plus_lucky_per_attempt"},
      {"(Single+Lucky)/Attempts, per-episode mean (t)", mean("single_plus_lucky_per_attempt"),
       "single_plus_lucky_per_attempt"},
      {"Grasp errors (iv+v+vi)/Attempts, pooled (Wilson)", rate(&StrategyReport::grasp_errors_per_attempt),
       "grasp_errors_per_attempt"},
      {"Grasp errors/Attempts, per-episode mean (t)", mean("grasp_errors_per_attempt"), "grasp_errors_per_attempt"},
      {"Grasp attempts/Counted, pooled (ratio t)", ratio(&StrategyReport::grasps_per_counted), "grasps_per_counted"},
      {"Grasp attempts/Counted, per-episode mean (t)", mean("grasps_per_counted"), "grasps_per_counted"},
      {"Pushes/Counted, pooled (ratio t)", ratio(&StrategyReport::pushes_per_counted), "pushes_per_counted"},
      {"Pushes/Counted, per-episode mean (t)", mean("pushes_per_counted"), "pushes_per_counted"},
      {"Time [minutes]/Counted, pooled (ratio t)", ratio(&StrategyReport::minutes_per_counted),
       "minutes_per_counted"},
      {"Time [minutes]/Counted, per-episode mean (t)", mean("minutes_per_counted"), "minutes_per_counted"},
  };
}

std::string metricLabel(const std::string& metric) {
  if (metric == "grasp_errors_per_attempt") return "grasp errors / attempts";
  if (metric == "count_accuracy") return "singulation (counted / actual)";
  if (metric == "pushes_per_counted") return "pushes / counted";
  if (metric == "minutes_per_counted") return "minutes / counted";
  return metric;
}

std::string jsonText(const nlohmann::ordered_json& j, const char* a, const char* b) {
  if (!j.contains(a) || !j[a].is_object() || !j[a].contains(b)) return "?";
  const auto& v = j[a][b];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// The per-type section of report.md: one row per (scenario, strategy, type), then
// the sum over the types of each (scenario, strategy), then the notes.
std::string graspsByTypeMarkdown(const GraspsByType& by_type) {
  std::string md = "## Grasps on single-item units by item type\n\n";
  md += "Executed grasps whose target unit held exactly one item (ground truth), by that item's type; "
        "empty single / grasps with a Wilson 95 % interval.\n\n";
  if (by_type.rows.empty()) {
    md += "No grasp on a single-item unit in the episode logs.\n\n";
  } else {
    md += "| scenario | strategy | item type | grasps | single | cluttered | empty single | empty single / grasps |\n"
          "|---|---|---|---|---|---|---|---|\n";
    const auto mdRow = [](const std::string& scenario, const std::string& strategy, const std::string& type,
                          const TypeGraspCounts& c) {
      const RateEstimate r = wilsonInterval(c.empty_single, c.grasps);
      return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", scenario, strategy, type, c.grasps, c.single,
                         c.cluttered, c.empty_single, mdEstimate(r.rate, r.lo, r.hi));
    };
    TypeGraspCounts all;  // the current (scenario, strategy) so far
    for (std::size_t i = 0; i < by_type.rows.size(); ++i) {
      const TypeGraspRow& row = by_type.rows[i];
      md += mdRow(row.scenario, row.strategy, row.type, row.counts);
      all.grasps += row.counts.grasps;
      all.single += row.counts.single;
      all.cluttered += row.counts.cluttered;
      all.empty_single += row.counts.empty_single;
      // After the last type of a (scenario, strategy): the sum over its types.
      const bool last = i + 1 == by_type.rows.size() || by_type.rows[i + 1].scenario != row.scenario ||
                        by_type.rows[i + 1].strategy != row.strategy;
      if (!last) continue;
      md += mdRow(row.scenario, row.strategy, "**all types**", all);
      all = TypeGraspCounts{};
    }
    md += "\n";
  }
  for (const std::string& note : by_type.notes) md += "- note: " + note + "\n";
  if (!by_type.notes.empty()) md += "\n";
  return md;
}

}  // namespace

std::optional<double> paperGraspErrorsPerAttempt(const PaperCell& cell) {
  const auto attempts = cell.get("grasp_attempts");
  if (!attempts || *attempts == 0.0) return std::nullopt;
  return (cell.get("multiple").value_or(0.0) + cell.get("empty_single").value_or(0.0) +
          cell.get("empty_multiple").value_or(0.0)) /
         *attempts;
}

// ---------------------------------------------------------------------------------
// Tables, for the Markdown and the HTML report alike.

std::vector<std::string> reportScenarios(const BatchReport& report) {
  std::vector<std::string> scenarios;
  for (const StrategyReport& s : report.rows)
    if (std::find(scenarios.begin(), scenarios.end(), s.scenario) == scenarios.end()) scenarios.push_back(s.scenario);
  return scenarios;
}

std::vector<const StrategyReport*> scenarioCells(const BatchReport& report, const std::string& scenario) {
  std::vector<const StrategyReport*> cells;
  for (const StrategyReport& s : report.rows)
    if (s.scenario == scenario) cells.push_back(&s);
  return cells;
}

TextTable table2Table(const BatchReport& report, const PaperTable2& paper, const std::string& scenario) {
  const std::vector<const StrategyReport*> cells = scenarioCells(report, scenario);
  TextTable t;
  if (cells.empty()) return t;
  const bool with_paper = cells.front()->paper_pile.has_value();
  t.header.push_back("Table II");
  for (const StrategyReport* s : cells) {
    t.header.push_back(s->strategy);
    if (with_paper) t.header.push_back("paper " + s->paper_strategy.value_or("—"));
  }
  for (const MdRow& row : markdownRows()) {
    std::vector<std::string> r = {row.label};
    for (const StrategyReport* s : cells) {
      r.push_back(row.value(*s));
      if (!with_paper) continue;
      const PaperCell* cell = paperCell(*s, paper);
      if (row.paper_column.empty())
        r.push_back(cell ? "1 trial" : "—");
      else
        r.push_back(mdPaper(paperValue(cell, row.paper_column), isCountColumn(row.paper_column)));
    }
    t.rows.push_back(std::move(r));
  }
  return t;
}

TextTable pairedDifferencesTable(const BatchReport& report, const std::string& scenario) {
  TextTable t;
  t.header = {"difference", "metric", "pairs", "mean difference [95 % CI]", "means"};
  for (const PairedDifference& d : report.differences) {
    if (d.scenario != scenario) continue;
    const MeanEstimate& e = d.difference;
    t.rows.push_back({fmt::format("{} − {}", d.minuend, d.subtrahend), metricLabel(d.metric), std::to_string(e.n),
                      mdEstimate(e.mean, e.lo, e.hi),
                      fmt::format("{} vs {}", mdValue(d.mean_minuend), mdValue(d.mean_subtrahend))});
  }
  return t;
}

std::string markdownTable(const TextTable& t) {
  std::string md = "|";
  for (const std::string& h : t.header) md += fmt::format(" {} |", h);
  md += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : t.rows) {
    md += "|";
    for (const std::string& cell : row) md += fmt::format(" {} |", cell);
    md += "\n";
  }
  return md;
}

// ---------------------------------------------------------------------------------
// Markdown.

std::string markdownReport(const MergedBatch& batch, const BatchReport& report, const PaperTable2& paper,
                           const GraspsByType* by_type) {
  std::string md;
  // The batch: where the results came from and what built them.
  md += "# Table II report\n\n";
  std::vector<std::string> dirs;
  for (const fs::path& d : batch.dirs) dirs.push_back(d.string());
  md += fmt::format("Result folders: {}\n", fmt::join(dirs, ", "));
  md += fmt::format("Batch: {} episode(s) per scenario and strategy; scenarios {}; strategies {}; shards {} of {}\n",
                    batch.episodes, fmt::join(batch.scenarios, ", "), fmt::join(batch.strategies, ", "),
                    batch.shards.size(), batch.shard_count);
  md += fmt::format("Build: singulate {} (commit {})\n\n", jsonText(batch.manifest, "build", "software_version"),
                    jsonText(batch.manifest, "build", "git_commit"));
  if (!batch.warnings.empty()) {
    md += "Warnings:\n\n";
    for (const std::string& w : batch.warnings) md += "- " + w + "\n";
    md += "\n";
  }

  // Table II per scenario, strategies as columns, the paper's figure beside each.
  for (const std::string& scenario : reportScenarios(report)) {
    const std::vector<const StrategyReport*> cells = scenarioCells(report, scenario);
    md += cells.front()->paper_pile ? fmt::format("## {} (paper pile {})\n\n", scenario, *cells.front()->paper_pile)
                                    : fmt::format("## {}\n\n", scenario);
    md += markdownTable(table2Table(report, paper, scenario));
    md += "\n";
    // Failures of this scenario, so a reader sees what was left out.
    // (At most kListedFailures each; results.jsonl has them all.)
    constexpr std::size_t kListedFailures = 10;
    for (const StrategyReport* s : cells) {
      for (std::size_t i = 0; i < s->failures.size() && i < kListedFailures; ++i)
        md += fmt::format("- failed: {} {} {}\n", scenario, s->strategy, s->failures[i]);
      if (s->failures.size() > kListedFailures)
        md += fmt::format("- failed: {} {}: {} more (see results.jsonl)\n", scenario, s->strategy,
                          s->failures.size() - kListedFailures);
    }
    if (std::any_of(cells.begin(), cells.end(), [](const StrategyReport* s) { return !s->failures.empty(); }))
      md += "\n";

    // Paired differences of this scenario.
    const TextTable differences = pairedDifferencesTable(report, scenario);
    if (!differences.rows.empty()) {
      md += "Paired differences on the same piles (same episode index and seed), paired t 95 %:\n\n";
      md += markdownTable(differences) + "\n";
    }
  }

  if (by_type) md += graspsByTypeMarkdown(*by_type);

  // How the figures were computed.
  md += "How the figures are computed (95 % intervals; failed episodes are left out of every figure):\n\n";
  md += "- per-episode mean: Student t interval, mean ± t(0.975, n−1)·s/√n over the done episodes; ratio columns "
        "leave out episodes whose denominator is 0 (n shown when fewer than the done episodes).\n";
  md += "- pooled rate k/n (sums over done episodes): Wilson score interval, z = 1.96; it treats attempts as "
        "independent, so it is narrower than an episode-clustered interval.\n";
  md += "- pooled ratio Σy/Σx (grasps, pushes, minutes per counted): linearised (delta-method) t interval, "
        "se = √(Σ(y−Rx)²/(n−1)/n)/x̄.\n";
  md += "- paired difference: minuend − subtrahend on the same (scenario, episode index), paired t interval over "
        "pairs where both episodes are done and the metric is defined.\n";
  md += "- paper: Table II of the seed paper, one physical trial per cell (assets/reference/paper_table2.csv); "
        "its grasp errors/attempts is derived from its counts.\n";
  return md;
}

// ---------------------------------------------------------------------------------
// CSV.

std::string table2Csv(const BatchReport& report, const PaperTable2& paper) {
  // Header.
  std::vector<std::string> header = {"scenario",      "strategy",        "pushes_before_grasp", "paper_pile",
                                     "paper_strategy", "episodes_done", "episodes_failed",     "episodes_incomplete"};
  for (const std::string& c : table2MeanColumns())
    for (const char* suffix : {"_mean", "_lo", "_hi", "_n"}) header.push_back(c + suffix);
  const std::vector<std::string> pooled = {"count_accuracy",           "single_per_attempt",
                                           "single_plus_lucky_per_attempt", "grasp_errors_per_attempt",
                                           "grasps_per_counted",        "pushes_per_counted",
                                           "minutes_per_counted"};
  for (const std::string& p : pooled)
    for (const char* suffix : {"_pooled", "_pooled_lo", "_pooled_hi"}) header.push_back(p + suffix);
  for (const char* s : {"sum_actual", "sum_counted", "sum_grasp_attempts", "sum_single_plus_lucky",
                        "sum_grasp_errors", "sum_pushes", "sum_robot_minutes"})
    header.push_back(s);
  std::vector<std::string> paper_columns = paper.columns();
  paper_columns.push_back("grasp_errors_per_attempt");
  for (const std::string& c : paper_columns) header.push_back("paper_" + c);
  std::string csv = fmt::format("{}\n", fmt::join(header, ","));

  // One row per (scenario, strategy).
  for (const StrategyReport& s : report.rows) {
    std::vector<std::string> cells = {s.scenario,
                                      s.strategy,
                                      s.pushes_before_grasp ? std::to_string(*s.pushes_before_grasp) : "",
                                      s.paper_pile.value_or(""),
                                      s.paper_strategy.value_or(""),
                                      std::to_string(s.episodes_done),
                                      std::to_string(s.episodes_failed),
                                      std::to_string(s.episodes_incomplete)};
    for (const std::string& c : table2MeanColumns()) {
      const MeanEstimate& m = s.means.at(c);
      cells.insert(cells.end(), {csvNumber(m.mean), csvNumber(m.lo), csvNumber(m.hi), std::to_string(m.n)});
    }
    for (const RateEstimate* r : {&s.count_accuracy, &s.single_per_attempt, &s.single_plus_lucky_per_attempt,
                                  &s.grasp_errors_per_attempt})
      cells.insert(cells.end(), {csvNumber(r->rate), csvNumber(r->lo), csvNumber(r->hi)});
    for (const RatioEstimate* r : {&s.grasps_per_counted, &s.pushes_per_counted, &s.minutes_per_counted})
      cells.insert(cells.end(), {csvNumber(r->ratio), csvNumber(r->lo), csvNumber(r->hi)});
    cells.insert(cells.end(),
                 {std::to_string(s.count_accuracy.trials), std::to_string(s.count_accuracy.successes),
                  std::to_string(s.single_per_attempt.trials), std::to_string(s.single_plus_lucky_per_attempt.successes),
                  std::to_string(s.grasp_errors_per_attempt.successes),
                  fmt::format("{:.0f}", s.pushes_per_counted.numerator), csvNumber(s.minutes_per_counted.numerator)});
    const PaperCell* cell = paperCell(s, paper);
    for (const std::string& c : paper_columns) cells.push_back(csvNumber(paperValue(cell, c)));
    csv += fmt::format("{}\n", fmt::join(cells, ","));
  }
  return csv;
}

std::string pairedDifferencesCsv(const BatchReport& report) {
  std::string csv = "scenario,minuend,subtrahend,metric,pairs,mean_difference,lo,hi,sd,mean_minuend,mean_subtrahend\n";
  for (const PairedDifference& d : report.differences) {
    const MeanEstimate& e = d.difference;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", d.scenario, d.minuend, d.subtrahend, d.metric, e.n,
                       csvNumber(e.mean), csvNumber(e.lo), csvNumber(e.hi), csvNumber(e.sd),
                       csvNumber(d.mean_minuend), csvNumber(d.mean_subtrahend));
  }
  return csv;
}

std::string graspsByTypeCsv(const GraspsByType& by_type) {
  std::string csv =
      "scenario,strategy,item_type,single_item_grasps,single,cluttered,empty_single,empty_single_rate,"
      "empty_single_lo,empty_single_hi\n";
  for (const TypeGraspRow& r : by_type.rows) {
    const RateEstimate& e = r.empty_single_rate;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", csvText(r.scenario), csvText(r.strategy), csvText(r.type),
                       r.counts.grasps, r.counts.single, r.counts.cluttered, r.counts.empty_single, csvNumber(e.rate),
                       csvNumber(e.lo), csvNumber(e.hi));
  }
  return csv;
}

std::string arrangementsCsv(const MergedBatch& batch) {
  std::string csv = "scenario,strategy,episode,path\n";
  for (std::size_t i = 0; i < batch.lines.size(); ++i) {
    const EpisodeResultLine& line = batch.lines[i];
    if (line.failed) continue;
    const fs::path png = episodeDir(batch.line_dirs[i], line.key) / "arrangement.png";
    if (!fs::exists(png)) continue;
    csv += fmt::format("{},{},{},{}\n", line.key.scenario, line.key.strategy, line.key.episode,
                       csvText(fs::absolute(png).lexically_normal().string()));
  }
  return csv;
}

std::string missingEpisodesCsv(const MergedBatch& batch) {
  std::string csv = "scenario,strategy,episode,shard,folder\n";
  for (const MissingEpisode& e : batch.missing) {
    const std::string folder = e.dir.empty() ? "" : fs::absolute(e.dir).lexically_normal().string();
    csv += fmt::format("{},{},{},{},{}\n", e.key.scenario, e.key.strategy, e.key.episode, e.shard, csvText(folder));
  }
  return csv;
}

}  // namespace singulate::metrics
