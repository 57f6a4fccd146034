// `singulate report DIR...`: Table II of a batch. Merges the result
// folders of one batch (its shards), aggregates their results lines per (scenario,
// strategy) with 95 % intervals, puts the paper's Table II beside them, adds paired
// differences between strategies and the grasps on single-item units per item type
// (from the episode logs), prints the Markdown and writes report.md, table2.csv,
// paired_differences.csv, grasps_by_type.csv, arrangements.csv, missing_episodes.csv, the
// figures (drawn by tools/plot_report.py with matplotlib, when one is found) and
// report.html, one page showing all of it with a row per episode.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "common/error.h"
#include "common/paths.h"
#include "frame/frame_io.h"
#include "metrics/grasps_by_type.h"
#include "metrics/paper_table2.h"
#include "metrics/report.h"
#include "metrics/report_html.h"
#include "metrics/report_output.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/python_figures.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;

struct ReportOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool force = false;
  std::string python;  ///< empty: python3, then /usr/bin/python3 (Debian's, where python3-matplotlib lives)
  bool no_figures = false;
  bool require_complete = false;
};

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// The figures tools/plot_report.py draws, as report.html shows them.
const std::vector<std::string> kFigureFiles = {"singulation_rate.png", "grasp_errors.png", "pushes_per_counted.png",
                                               "arrangements.png"};

/// Draws the figures with matplotlib unless --no-figures. Without matplotlib the CSVs
/// stand and the command is printed (true); false when the script failed.
bool drawFigures(const ReportOptions& o, const fs::path& out) {
  // Figures of an earlier report into this folder (--force) must not pass for this one's.
  for (const std::string& f : kFigureFiles) fs::remove(out / f);
  if (o.no_figures) return true;
  const fs::path script = dataPath("tools/plot_report.py");
  const std::string plot_args = shellQuote(script.string()) + " " + shellQuote(out.string());
  const std::optional<std::string> python = findPythonWithMatplotlib(o.python);
  if (!python) {
    spdlog::warn(
        "figures not drawn: no {} with matplotlib found (Debian: apt-get install python3-matplotlib); "
        "CSVs are written. Draw them later with:\n  python3 {}",
        o.python.empty() ? "python3" : o.python, plot_args);
    return true;
  }
  // The script's own output goes to stderr so that stdout stays the Markdown report.
  const int status = runShell(shellQuote(*python) + " " + plot_args + " 1>&2");
  if (status != 0) {
    spdlog::error("tools/plot_report.py failed (exit {}); report.md and the CSVs are written. Command: {} {}", status,
                  *python, plot_args);
    return false;
  }
  return true;
}

int reportCommand(const ReportOptions& o) {
  // Merge and aggregate before touching the output folder: bad input writes nothing.
  std::vector<fs::path> dirs(o.dirs.begin(), o.dirs.end());
  const metrics::MergedBatch batch = metrics::loadBatch(dirs);
  for (const std::string& w : batch.warnings) spdlog::warn("{}", w);
  const metrics::BatchReport report = metrics::aggregate(batch.lines, batch.scenarios, batch.strategies);
  const metrics::GraspsByType by_type = metrics::graspsByType(batch);
  for (const std::string& note : by_type.notes) spdlog::warn("grasps by item type: {}", note);
  const metrics::PaperTable2 paper = metrics::PaperTable2::loadShipped();

  // The files.
  const fs::path out = o.out.empty() ? dirs.front() / "report" : fs::path(o.out);
  prepareOutputDir(out, o.force);
  const std::string md = metrics::markdownReport(batch, report, paper, &by_type);
  writeText(out / "report.md", md);
  writeText(out / "table2.csv", metrics::table2Csv(report, paper));
  writeText(out / "paired_differences.csv", metrics::pairedDifferencesCsv(report));
  writeText(out / "grasps_by_type.csv", metrics::graspsByTypeCsv(by_type));
  writeText(out / "arrangements.csv", metrics::arrangementsCsv(batch));
  writeText(out / "missing_episodes.csv", metrics::missingEpisodesCsv(batch));
  fmt::print("{}", md);
  std::fflush(stdout);  // before any log line on stderr, so a 2>&1 capture keeps the report whole
  spdlog::info("{} episode line(s) from {} folder(s) -> {}", batch.lines.size(), dirs.size(), out.string());

  // An incomplete batch is reported all the same; --require-complete makes it the exit status.
  const int exit_status = o.require_complete && batch.missing_count > 0 ? 1 : 0;
  if (exit_status != 0)
    spdlog::error("--require-complete: {} episode(s) have no result line (see {})", batch.missing_count,
                  (out / "missing_episodes.csv").string());

  // The figures, then the page that shows them (with whichever were drawn).
  const bool figures_failed = !drawFigures(o, out);
  writeText(out / "report.html", metrics::htmlReport(batch, report, paper, &by_type, out, kFigureFiles));
  return figures_failed ? 1 : exit_status;
}

}  // namespace

void addReportCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Table II of a batch with 95% intervals, paired differences and the paper's figures");
  cmd->add_option("DIR", o->dirs, "batch result folder(s); several folders are shards of one batch")
      ->required();
  cmd->add_option("--out", o->out, "report folder (default: DIR/report, the first DIR)")->check(nonEmptyPath());
  cmd->add_flag("--force", o->force, "write into an existing non-empty report folder");
  cmd->add_option("--python", o->python, "python interpreter for the figures (default: python3, /usr/bin/python3)");
  cmd->add_flag("--no-figures", o->no_figures, "write report.md, report.html and the CSVs only");
  cmd->add_flag("--require-complete", o->require_complete,
                "exit 1 (after writing the report) when an episode of the batch has no result line");
  cmd->callback([run, o] { *run = [o] { return reportCommand(*o); }; });
}

}  // namespace singulate::cli
