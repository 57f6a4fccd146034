#include "metrics/report_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "metrics/report_output.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStyle = R"(body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:1400px}
table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.85em}
th,td{border:1px solid #ccc;padding:0.25em 0.5em;text-align:right;vertical-align:top}
th:first-child,td:first-child{text-align:left}
thead th{background:#eef}
tr.failed td{background:#fdd}tr.incomplete td{background:#ffd}
.warn{background:#fff4d6;border-left:4px solid #e0a000;padding:0.5em 1em}
figure{display:inline-block;margin:0 1em 1em 0}figure img{max-width:640px}
img.thumb{width:160px}img.broken{outline:3px solid red}
code{font-size:0.9em})";

/// Marks images that did not load, so that a reader (and the browser test) sees them.
constexpr const char* kScript =
    R"(window.addEventListener('load',function(){var n=0;for(var i of document.images){if(!i.complete||i.naturalWidth===0){n++;i.classList.add('broken');i.alt='missing: '+i.getAttribute('src');}}document.body.setAttribute('data-broken-images',String(n));});)";

std::string table(const TextTable& t, const std::string& css_class = "") {
  std::string h =
      css_class.empty() ? "<table>\n<thead><tr>" : fmt::format("<table class=\"{}\">\n<thead><tr>", css_class);
  for (const std::string& c : t.header) h += "<th>" + htmlEscape(c) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    h += "<tr>";
    for (const std::string& c : row) h += "<td>" + htmlEscape(c) + "</td>";
    h += "</tr>\n";
  }
  return h + "</tbody></table>\n";
}

/// A path as a relative URL: bytes other than unreserved ones and '/' percent-encoded
/// (RFC 3986), so that '#', '%', '?' and spaces in folder names stay part of the path.
std::string urlPath(const std::string& path) {
  std::string out;
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

/// `target` relative to the report folder, as a URL (HTML-escaped for an attribute).
std::string link(const fs::path& report_dir, const fs::path& target) {
  const fs::path rel =
      fs::absolute(target).lexically_normal().lexically_relative(fs::absolute(report_dir).lexically_normal());
  return htmlEscape(urlPath(rel.empty() ? target.generic_string() : rel.generic_string()));
}

std::string anchor(const std::string& scenario) { return "scenario-" + htmlEscape(scenario); }

int table2Int(const EpisodeResultLine& line, const char* field) {
  if (line.failed || !line.summary.is_object() || !line.summary.contains("table2")) return -1;
  const auto& t = line.summary["table2"];
  return t.contains(field) && t[field].is_number() ? t[field].get<int>() : -1;
}

std::string summaryText(const EpisodeResultLine& line, const char* field) {
  if (line.failed || !line.summary.is_object() || !line.summary.contains(field)) return "";
  const auto& v = line.summary[field];
  return v.is_string() ? v.get<std::string>() : (v.is_null() ? "" : v.dump());
}

/// 0: failed, 1: done but not complete (action cap, no reachable unit...), 2: complete.
int episodeRank(const EpisodeResultLine& line) {
  if (line.failed) return 0;
  return summaryText(line, "status") == "complete" ? 2 : 1;
}

std::string episodesSection(const MergedBatch& batch, const fs::path& report_dir) {
  std::vector<std::size_t> order(batch.lines.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return episodeRank(batch.lines[a]) < episodeRank(batch.lines[b]);
  });
  std::string h = "<h2 id=\"episodes\">Episodes</h2>\n";
  h +=
      "<p>Failed episodes first, then the incomplete ones (done, but stopped before the pile was empty), then "
      "the rest. Counts are Table II's; <em>grasp errors</em> are (iv) + (v) + (vi), labelled from ground truth.</p>\n";
  h += "<table class=\"episodes\">\n<thead><tr><th>scenario</th><th>strategy</th><th>episode</th><th>seed</th>"
       "<th>status</th><th>actual</th><th>counted</th><th>grasps</th><th>grasp errors</th><th>pushes</th>"
       "<th>lost</th><th>reason</th><th>arrangement</th><th>video</th><th>folder</th></tr></thead>\n<tbody>\n";
  const auto cell = [](int v) { return v < 0 ? std::string("—") : std::to_string(v); };
  for (const std::size_t i : order) {
    const EpisodeResultLine& line = batch.lines[i];
    const fs::path dir = episodeDir(batch.line_dirs[i], line.key);
    const int rank = episodeRank(line);
    const std::string status = rank == 0 ? "failed" : summaryText(line, "status");
    const std::string reason = rank == 0 ? line.failure : summaryText(line, "status_reason");
    const int errors = table2Int(line, "multiple") < 0 ? -1
                                                       : table2Int(line, "multiple") + table2Int(line, "empty_single") +
                                                             table2Int(line, "empty_multiple");
    h += fmt::format("<tr class=\"{}\">", rank == 0 ? "failed" : rank == 1 ? "incomplete" : "complete");
    h += fmt::format("<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>", htmlEscape(line.key.scenario),
                     htmlEscape(line.key.strategy), line.key.episode, line.seed, htmlEscape(status));
    h += fmt::format("<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
                     cell(table2Int(line, "actual")), cell(table2Int(line, "counted")),
                     cell(table2Int(line, "grasp_attempts")), cell(errors), cell(table2Int(line, "pushes")),
                     cell(table2Int(line, "lost")), htmlEscape(reason));
    const fs::path png = dir / "arrangement.png";
    h += fs::exists(png) ? fmt::format(
                               "<td><a href=\"{0}\"><img class=\"thumb\" src=\"{0}\" alt=\"arrangement of {1} "
                               "{2} episode {3}\"></a></td>",
                               link(report_dir, png), htmlEscape(line.key.scenario), htmlEscape(line.key.strategy),
                               line.key.episode)
                         : "<td>—</td>";
    const fs::path video = dir / "episode.mp4";
    const fs::path steps = dir / "episode_steps.png";
    if (fs::exists(video)) {
      h += fmt::format("<td><a href=\"{}\">video</a>", link(report_dir, video));
      if (fs::exists(steps)) h += fmt::format(" · <a href=\"{}\">steps</a>", link(report_dir, steps));
      h += "</td>";
    } else {
      h += "<td title=\"singulate replay EPISODE_FOLDER writes its video here\">—</td>";
    }
    const fs::path main_file = fs::exists(dir / "summary.json") ? dir / "summary.json" : dir / "worker.log";
    h += fs::exists(main_file)
             ? fmt::format("<td><a href=\"{}\">{}</a></td>", link(report_dir, main_file), main_file.filename().string())
             : "<td>—</td>";
    h += "</tr>\n";
  }
  return h + "</tbody></table>\n";
}

std::string graspsByTypeSection(const GraspsByType& by_type) {
  TextTable t;
  t.header = {"scenario", "strategy",  "item type",    "grasps",
              "single",   "cluttered", "empty single", "empty single / grasps"};
  for (const TypeGraspRow& row : by_type.rows) {
    const RateEstimate r = wilsonInterval(row.counts.empty_single, row.counts.grasps);
    t.rows.push_back({row.scenario, row.strategy, row.type, std::to_string(row.counts.grasps),
                      std::to_string(row.counts.single), std::to_string(row.counts.cluttered),
                      std::to_string(row.counts.empty_single),
                      std::isfinite(r.rate) ? fmt::format("{:.2f} [{:.2f}, {:.2f}]", r.rate, r.lo, r.hi) : "—"});
  }
  std::string h = "<h2 id=\"grasps-by-type\">Grasps on single-item units by item type</h2>\n";
  h += t.rows.empty() ? "<p>No grasp on a single-item unit in the episode logs.</p>\n" : table(t);
  for (const std::string& note : by_type.notes) h += "<p>note: " + htmlEscape(note) + "</p>\n";
  return h;
}

}  // namespace

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string htmlReport(const MergedBatch& batch, const BatchReport& report, const PaperTable2& paper,
                       const GraspsByType* by_type, const fs::path& report_dir,
                       const std::vector<std::string>& figures) {
  const std::vector<std::string> scenarios = reportScenarios(report);
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += fmt::format("<title>Table II report: {}</title>\n", htmlEscape(fmt::format("{}", fmt::join(scenarios, ", "))));
  h += fmt::format("<style>\n{}\n</style>\n<script>{}</script>\n</head>\n<body>\n", kStyle, kScript);
  h += "<h1>Table II report</h1>\n";
  std::vector<std::string> dirs;
  for (const fs::path& d : batch.dirs) dirs.push_back(d.string());
  h += fmt::format("<p>Result folders: <code>{}</code><br>\n", htmlEscape(fmt::format("{}", fmt::join(dirs, ", "))));
  h += fmt::format("Batch: {} episode(s) per scenario and strategy; strategies {}; shards {} of {}<br>\n",
                   batch.episodes, htmlEscape(fmt::format("{}", fmt::join(batch.strategies, ", "))),
                   batch.shards.size(), batch.shard_count);
  const auto build = [&](const char* field) {
    const auto& b = batch.manifest.contains("build") ? batch.manifest["build"] : nlohmann::ordered_json();
    return b.is_object() && b.contains(field) && b[field].is_string() ? b[field].get<std::string>() : "?";
  };
  h += fmt::format("Build: singulate {} (commit {})</p>\n", htmlEscape(build("software_version")),
                   htmlEscape(build("git_commit")));
  if (!batch.warnings.empty()) {
    h += "<div class=\"warn\"><strong>Warnings</strong><ul>\n";
    for (const std::string& w : batch.warnings) h += "<li>" + htmlEscape(w) + "</li>\n";
    h += "</ul></div>\n";
  }
  h += "<nav><p>";
  for (const std::string& s : scenarios) h += fmt::format("<a href=\"#{}\">{}</a> · ", anchor(s), htmlEscape(s));
  h += "<a href=\"#figures\">figures</a> · <a href=\"#grasps-by-type\">grasps by type</a> · "
       "<a href=\"#episodes\">episodes</a></p></nav>\n";

  for (const std::string& scenario : scenarios) {
    const std::vector<const StrategyReport*> cells = scenarioCells(report, scenario);
    h += fmt::format("<h2 id=\"{}\">{}{}</h2>\n", anchor(scenario), htmlEscape(scenario),
                     cells.front()->paper_pile ? htmlEscape(" (paper pile " + *cells.front()->paper_pile + ")") : "");
    h += table(table2Table(report, paper, scenario), "table2");
    std::string failures;
    for (const StrategyReport* s : cells)
      for (const std::string& f : s->failures) failures += "<li>" + htmlEscape(s->strategy + " " + f) + "</li>\n";
    if (!failures.empty()) h += "<p>Failed episodes (left out of every figure):</p><ul>\n" + failures + "</ul>\n";
    const TextTable differences = pairedDifferencesTable(report, scenario);
    if (!differences.rows.empty()) {
      h += "<p>Paired differences on the same piles (same episode index and seed), paired t 95 %:</p>\n";
      h += table(differences);
    }
  }

  h += "<h2 id=\"figures\">Figures</h2>\n";
  int shown = 0;
  for (const std::string& f : figures) {
    if (!fs::exists(report_dir / f)) continue;
    h += fmt::format("<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1}</figcaption></figure>\n",
                     htmlEscape(urlPath(f)), htmlEscape(f));
    ++shown;
  }
  if (shown == 0) h += "<p>No figures were drawn (matplotlib missing, or --no-figures).</p>\n";
  if (by_type) h += graspsByTypeSection(*by_type);
  h += episodesSection(batch, report_dir);
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace singulate::metrics
