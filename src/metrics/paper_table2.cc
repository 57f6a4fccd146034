#include "metrics/paper_table2.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/paths.h"

namespace singulate::metrics {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

}  // namespace

std::optional<double> PaperCell::get(const std::string& column) const {
  const auto it = values.find(column);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

PaperTable2 PaperTable2::load(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw InputError(csv.string(), "", "cannot open the paper's Table II");
  PaperTable2 table;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    // Comments and blank lines carry no figures.
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> cells = splitCsv(line);
    const std::string where = fmt::format("line {}", line_no);
    if (!have_header) {
      if (cells.size() < 3 || cells[0] != "strategy" || cells[1] != "pile")
        throw InputError(csv.string(), where, "header must start with strategy,pile, got: " + line);
      table.columns_.assign(cells.begin() + 2, cells.end());
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns_.size() + 2)
      throw InputError(csv.string(), where,
                       fmt::format("{} cells, the header has {}", cells.size(), table.columns_.size() + 2));
    PaperCell cell;
    cell.strategy = trim(cells[0]);
    cell.pile = trim(cells[1]);
    for (std::size_t i = 0; i < table.columns_.size(); ++i) {
      const std::string text = trim(cells[i + 2]);
      if (text.empty()) continue;
      double v = 0.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size())
        throw InputError(csv.string(), fmt::format("{}: {}", where, table.columns_[i]), "not a number: " + text);
      cell.values[table.columns_[i]] = v;
    }
    table.cells_.push_back(std::move(cell));
  }
  if (!have_header) throw InputError(csv.string(), "", "no header line strategy,pile,...");
  return table;
}

PaperTable2 PaperTable2::loadShipped() { return load(dataPath(kPaperTable2File)); }

const PaperCell* PaperTable2::find(const std::string& strategy, const std::string& pile) const {
  for (const PaperCell& c : cells_)
    if (c.strategy == strategy && c.pile == pile) return &c;
  return nullptr;
}

std::optional<std::string> paperPile(const std::string& scenario) {
  static const std::string kPrefix = "paper_";
  if (scenario.size() != kPrefix.size() + 1 || scenario.compare(0, kPrefix.size(), kPrefix) != 0) return std::nullopt;
  const char pile = scenario.back();
  if (pile < 'a' || pile > 'd') return std::nullopt;
  return std::string(1, pile);
}

std::optional<std::string> paperStrategy(const std::string& strategy, std::optional<int> pushes_before_grasp) {
  if (strategy == "grasp-only") return "grasp_only";
  if (strategy == "adaptive") return "adaptive";
  if (strategy == "fixed" && pushes_before_grasp && (*pushes_before_grasp == 2 || *pushes_before_grasp == 5))
    return fmt::format("fixed{}", *pushes_before_grasp);
  return std::nullopt;
}

}  // namespace singulate::metrics
