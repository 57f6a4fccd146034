// `singulate sweep` (the paper's future work in Sec. VII): one batch per
// combination of parameter values, each a normal resumable batch folder
// OUT/<name>=<value>[,<name>=<value>...]/, then one table (sweep.md, sweep.csv) of
// the Table II figures per value and one figure (sweep.png, tools/plot_sweep.py).
//
// Per-value figures come from the report's aggregation (metrics/report.h), so a
// sweep row and a `singulate report` of the same folder agree.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/paths.h"
#include "metrics/batch_results.h"
#include "metrics/report.h"
#include "tools/singulate/batch_manifest.h"
#include "tools/singulate/batch_options.h"
#include "tools/singulate/batch_runner.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/python_figures.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct SweepParam {
  std::string name;                 ///< config key as in --set, e.g. pushes_before_grasp
  std::vector<std::string> values;  ///< in the order given
};

struct SweepCommandOptions {
  std::vector<std::string> params;  ///< "NAME=V1,V2,..."
  BatchDefinition base;             ///< scenarios, strategies, episodes, config, --set, time limit
  std::string out;
  std::optional<int> jobs;
  bool resume = false;
};

/// Parses "NAME=V1,V2,...". Throws InputError naming --param.
SweepParam parseParam(const std::string& text) {
  const std::size_t eq = text.find('=');
  SweepParam p;
  if (eq == std::string::npos || eq == 0) {
    throw InputError("<cli>", "--param", fmt::format("'{}' is not NAME=V1,V2,...", text));
  }
  p.name = text.substr(0, eq);
  std::stringstream values(text.substr(eq + 1));
  std::string v;
  while (std::getline(values, v, ',')) {
    if (v.empty()) throw InputError("<cli>", "--param", fmt::format("'{}' has an empty value", text));
    if (v.find('/') != std::string::npos) {
      throw InputError("<cli>", "--param", fmt::format("'{}': value '{}' would not make a folder name", text, v));
    }
    p.values.push_back(v);
  }
  if (p.values.empty()) throw InputError("<cli>", "--param", fmt::format("'{}' has no values", text));
  if (p.values.size() > 100) {
    throw InputError("<cli>", "--param", fmt::format("'{}...' has {} values, more than 100", text.substr(0, 40), p.values.size()));
  }
  std::set<std::string> unique(p.values.begin(), p.values.end());
  if (unique.size() != p.values.size()) throw InputError("<cli>", "--param", fmt::format("'{}' repeats a value", text));
  return p;
}

/// One combination: the value index of each parameter.
using Combination = std::vector<std::size_t>;

/// Every combination, the first parameter varying slowest.
std::vector<Combination> combinations(const std::vector<SweepParam>& params) {
  // Every combination is a whole batch: more than a thousand is not a sweep anyone waits for.
  std::size_t count = 1;
  for (const SweepParam& p : params) {
    count *= p.values.size();
    if (count > 1000) throw InputError("<cli>", "--param", "the values make more than 1000 combinations");
  }
  std::vector<Combination> all = {{}};
  for (const SweepParam& p : params) {
    std::vector<Combination> next;
    for (const Combination& c : all) {
      for (std::size_t i = 0; i < p.values.size(); ++i) {
        Combination d = c;
        d.push_back(i);
        next.push_back(d);
      }
    }
    all = std::move(next);
  }
  return all;
}

/// "name=value,name2=value2": the folder of a combination and its label.
std::string label(const std::vector<SweepParam>& params, const Combination& c) {
  std::string s;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (i > 0) s += ",";
    s += params[i].name + "=" + params[i].values[c[i]];
  }
  return s;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "—"; }
std::string cell(double v, double lo, double hi) {
  if (!std::isfinite(v)) return "—";
  if (!std::isfinite(lo) || !std::isfinite(hi)) return num(v);
  return fmt::format("{} [{}, {}]", num(v), num(lo), num(hi));
}
std::string csvNum(double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : ""; }

/// The sweep's figures of one (combination, scenario, strategy).
struct SweepRow {
  Combination combination;
  metrics::StrategyReport report;
};

/// The columns of the table: name, header, and how to read (value, lo, hi) from a row.
struct Column {
  std::string key;     ///< CSV prefix
  std::string header;  ///< Markdown header
  std::function<std::array<double, 3>(const metrics::StrategyReport&)> get;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"count_accuracy", "counted/actual (mean)",
       [](const metrics::StrategyReport& r) {
         const auto it = r.means.find("count_accuracy");
         if (it == r.means.end()) return std::array<double, 3>{NAN, NAN, NAN};
         return std::array<double, 3>{it->second.mean, it->second.lo, it->second.hi};
       }},
      {"single_per_attempt", "single/attempt",
       [](const metrics::StrategyReport& r) {
         return std::array<double, 3>{r.single_per_attempt.rate, r.single_per_attempt.lo, r.single_per_attempt.hi};
       }},
      {"grasp_errors_per_attempt", "grasp errors/attempt",
       [](const metrics::StrategyReport& r) {
         return std::array<double, 3>{r.grasp_errors_per_attempt.rate, r.grasp_errors_per_attempt.lo,
                                      r.grasp_errors_per_attempt.hi};
       }},
      {"pushes_per_counted", "pushes/counted",
       [](const metrics::StrategyReport& r) {
         return std::array<double, 3>{r.pushes_per_counted.ratio, r.pushes_per_counted.lo, r.pushes_per_counted.hi};
       }},
      {"minutes_per_counted", "minutes/counted",
       [](const metrics::StrategyReport& r) {
         return std::array<double, 3>{r.minutes_per_counted.ratio, r.minutes_per_counted.lo,
                                      r.minutes_per_counted.hi};
       }},
  };
  return c;
}

std::string markdownTable(const std::vector<SweepParam>& params, const std::vector<SweepRow>& rows,
                          const ordered_json& sweep) {
  std::string md = "# Sensitivity sweep\n\n";
  md += fmt::format("Scenarios: {}. Strategies: {}. Episodes per value and strategy: {}. Overrides: {}.\n\n",
                    sweep["scenarios"].dump(), sweep["strategies"].dump(), sweep["episodes"].get<int>(),
                    sweep["overrides"].dump());
  md += "Means over done episodes with 95 % t intervals (counted/actual); pooled rates with Wilson intervals "
        "(single, grasp errors = multiple + empty, per attempt); ratios of sums with linearised t intervals "
        "(per counted item). Computed by metrics::aggregate, as in `singulate report`.\n\n|";
  for (const SweepParam& p : params) md += fmt::format(" {} |", p.name);
  md += " scenario | strategy | done | failed |";
  for (const Column& c : columns()) md += fmt::format(" {} |", c.header);
  md += "\n|";
  for (std::size_t i = 0; i < params.size() + 4 + columns().size(); ++i) md += "---|";
  md += "\n";
  for (const SweepRow& row : rows) {
    md += "|";
    for (std::size_t i = 0; i < params.size(); ++i) md += fmt::format(" {} |", params[i].values[row.combination[i]]);
    md += fmt::format(" {} | {} | {} | {} |", row.report.scenario, row.report.strategy, row.report.episodes_done,
                      row.report.episodes_failed);
    for (const Column& c : columns()) {
      const auto v = c.get(row.report);
      md += fmt::format(" {} |", cell(v[0], v[1], v[2]));
    }
    md += "\n";
  }
  return md;
}

std::string csvTable(const std::vector<SweepParam>& params, const std::vector<SweepRow>& rows) {
  std::string csv;
  for (const SweepParam& p : params) csv += fmt::format("{},", p.name);
  csv += "label,scenario,strategy,episodes_done,episodes_failed";
  for (const Column& c : columns()) csv += fmt::format(",{0},{0}_lo,{0}_hi", c.key);
  csv += "\n";
  for (const SweepRow& row : rows) {
    for (std::size_t i = 0; i < params.size(); ++i) csv += fmt::format("{},", params[i].values[row.combination[i]]);
    csv += fmt::format("\"{}\",{},{},{},{}", label(params, row.combination), row.report.scenario, row.report.strategy,
                       row.report.episodes_done, row.report.episodes_failed);
    for (const Column& c : columns()) {
      const auto v = c.get(row.report);
      csv += fmt::format(",{},{},{}", csvNum(v[0]), csvNum(v[1]), csvNum(v[2]));
    }
    csv += "\n";
  }
  return csv;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// Draws sweep.png with tools/plot_sweep.py when a python3 with matplotlib is there; else says how.
void plot(const fs::path& csv, const fs::path& png, std::size_t param_count) {
  const fs::path script = dataPath("tools/plot_sweep.py");
  const std::string args = fmt::format("{} {} {} --params {}", shellQuote(script.string()), shellQuote(csv.string()),
                                       shellQuote(png.string()), param_count);
  const std::optional<std::string> python = fs::exists(script) ? findPythonWithMatplotlib() : std::nullopt;
  if (!python) {
    fmt::print("figure not drawn: no {} or no python3 with matplotlib (Debian: apt-get install python3-matplotlib); "
               "draw it with:\n  python3 {}\n",
               script.string(), args);
    return;
  }
  const std::string command = shellQuote(*python) + " " + args;
  if (std::system(command.c_str()) != 0) {
    spdlog::warn("plotting failed; command: {}", command);
    return;
  }
  fmt::print("-> {}\n", png.string());
}

int runSweepCommand(const SweepCommandOptions& o) {
  // The sweep definition.
  std::vector<SweepParam> params;
  std::set<std::string> names;
  for (const std::string& text : o.params) {
    params.push_back(parseParam(text));
    if (!names.insert(params.back().name).second) {
      throw InputError("<cli>", "--param", fmt::format("'{}' is swept twice", params.back().name));
    }
    if (params.back().name == "strategy") {
      throw InputError("<cli>", "--param", "the strategy is not a parameter: give several with --strategies");
    }
  }
  for (const std::string& o2 : o.base.overrides) {
    const std::string key = o2.substr(0, o2.find('='));
    if (names.count(key)) throw InputError("<cli>", "--set", fmt::format("'{}' is also swept with --param", key));
  }
  const int jobs = o.jobs.value_or(defaultJobs());
  if (jobs < 1 || jobs > 256) throw InputError("<cli>", "--jobs", fmt::format("must be in [1, 256], got {}", jobs));

  // One batch definition per combination; all validated before anything runs.
  const std::vector<Combination> combos = combinations(params);
  std::vector<BatchDefinition> defs;
  for (const Combination& c : combos) {
    BatchDefinition def = o.base;
    for (std::size_t i = 0; i < params.size(); ++i) def.overrides.push_back(params[i].name + "=" + params[i].values[c[i]]);
    makeManifest(def, 0, 1);
    defs.push_back(std::move(def));
  }
  ordered_json sweep;
  sweep["format"] = "singulate-sweep-1";
  sweep["params"] = ordered_json::array();
  for (const SweepParam& p : params) sweep["params"].push_back({{"name", p.name}, {"values", p.values}});
  sweep["scenarios"] = o.base.scenario_files;
  sweep["strategies"] = o.base.strategies;
  sweep["episodes"] = o.base.episodes;
  sweep["config_file"] = o.base.config_file;
  sweep["overrides"] = o.base.overrides;
  sweep["time_limit_s"] = o.base.time_limit_s;

  // The folder: new, or (with --resume) the same sweep. Each value's batch checks its own manifest.
  const fs::path out = o.out;
  std::error_code ec;
  const bool empty = !fs::exists(out, ec) || (fs::is_directory(out, ec) && fs::is_empty(out, ec));
  const fs::path sweep_file = out / "sweep.json";
  if (!empty) {
    if (!o.resume) {
      throw InputError(out.string(), "--out",
                       fs::exists(sweep_file) ? "already holds a sweep; pass --resume to continue it"
                                              : "folder exists and is not empty; choose another folder");
    }
    std::ifstream in(sweep_file);
    const ordered_json before = ordered_json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (!in || before.is_discarded()) throw InputError(sweep_file.string(), "--resume", "missing or not valid JSON");
    const std::string diff = metrics::manifestMismatch(before, sweep, false);
    if (!diff.empty()) {
      throw InputError(sweep_file.string(), "--resume",
                       "this sweep was started with a different definition (" + diff + ", recorded vs now)");
    }
  } else {
    fs::create_directories(out, ec);
    if (ec) throw InputError(out.string(), "--out", "cannot create folder: " + ec.message());
    writeFile(sweep_file, sweep.dump(2) + "\n");
  }

  // The batches, one after the other (each uses all the jobs).
  for (std::size_t i = 0; i < combos.size(); ++i) {
    BatchRunOptions run;
    run.out = out / label(params, combos[i]);
    run.jobs = jobs;
    run.resume = true;  // each sub-folder is ours: new, or checked against its manifest
    run.log_prefix = fmt::format("{} ({}/{})", label(params, combos[i]), i + 1, combos.size());
    const BatchOutcome r = runBatch(defs[i], run);
    if (r.interrupted) {
      fmt::print("sweep interrupted in {}: run again with --resume\n", run.out.string());
      return 130;
    }
  }

  // The table and the figure, from the report's aggregation of each batch.
  std::vector<SweepRow> rows;
  for (const Combination& c : combos) {
    const fs::path dir = out / label(params, c);
    const metrics::MergedBatch batch = metrics::loadBatch({dir});
    const metrics::BatchReport report =
        metrics::aggregate(batch.lines, batch.scenarios, batch.strategies, (dir / "results.jsonl").string());
    for (const metrics::StrategyReport& r : report.rows) rows.push_back({c, r});
  }
  const std::string md = markdownTable(params, rows, sweep);
  writeFile(out / "sweep.md", md);
  writeFile(out / "sweep.csv", csvTable(params, rows));
  fmt::print("{}\n-> {}\n-> {}\n", md, (out / "sweep.md").string(), (out / "sweep.csv").string());
  std::fflush(stdout);
  plot(out / "sweep.csv", out / "sweep.png", params.size());
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run one batch per parameter value (combination) and tabulate Table II figures per value");
  cmd->add_option("--param", o->params, "NAME=V1,V2,... config key and its values (repeatable: all combinations)")
      ->required();
  addBatchDefinitionOptions(cmd, &o->base, "episodes per (value, scenario, strategy)");
  cmd->add_option("--jobs,-j", o->jobs, "worker processes (default: number of cores)");
  cmd->add_option("--out", o->out, "sweep folder: sweep.json, one batch folder per value, sweep.md/.csv/.png")
      ->required()
      ->check(nonEmptyPath());
  cmd->add_flag("--resume", o->resume, "continue the sweep in --out (refused if its definition differs)");
  cmd->callback([run, o] { *run = [o] { return runSweepCommand(*o); }; });
}

}  // namespace singulate::cli
