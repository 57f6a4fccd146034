#pragma once
// The seed paper's Table II (Sec. VI: one physical PR2 trial per pile and strategy),
// shipped as assets/reference/paper_table2.csv, and the mapping from this project's
// scenario and strategy names to the paper's columns:
//   scenario paper_a .. paper_d        -> pile a .. d
//   strategy grasp-only                -> grasp_only
//   strategy fixed, pushes_before_grasp 2 -> fixed2; 5 -> fixed5 (the italic follow-up, pile b only)
//   strategy adaptive                  -> adaptive
// Anything else has no paper column.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace singulate::metrics {

/// Where the shipped table lives, relative to the data directory (singulate::dataPath).
inline constexpr const char* kPaperTable2File = "assets/reference/paper_table2.csv";

/// One column of the paper's table: its strategy and pile, and every figure by the
/// CSV's column name (actual, counted, count_accuracy, ..., minutes_per_counted).
/// Cells empty in the CSV ("-" in the paper where it is not a count) are absent.
struct PaperCell {
  std::string strategy;  ///< grasp_only, fixed2, fixed5, adaptive
  std::string pile;      ///< a, b, c, d
  std::map<std::string, double> values;
  /// The figure or nullopt when the cell is empty.
  std::optional<double> get(const std::string& column) const;
};

/// The paper's table, as read from its CSV ('#' lines are comments).
class PaperTable2 {
 public:
  /// Reads a CSV with a header line "strategy,pile,<columns>". Throws InputError
  /// naming the file and line for a missing header, a wrong number of cells or a
  /// cell that is not a number.
  static PaperTable2 load(const std::filesystem::path& csv);
  /// load(dataPath(kPaperTable2File)).
  static PaperTable2 loadShipped();

  /// The cell of (paper strategy, pile), or nullptr.
  const PaperCell* find(const std::string& strategy, const std::string& pile) const;
  const std::vector<PaperCell>& cells() const { return cells_; }
  /// Numeric column names in file order (after strategy and pile).
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::vector<std::string> columns_;
  std::vector<PaperCell> cells_;
};

/// Paper pile of a scenario name: "paper_b" -> "b"; nullopt for other scenarios.
std::optional<std::string> paperPile(const std::string& scenario);

/// Paper strategy column of a strategy name and, for "fixed", its pushes before a
/// grasp: ("fixed", 5) -> "fixed5"; ("grasp-only", any) -> "grasp_only". nullopt when
/// the paper has no such column (e.g. fixed with 3 pushes, or fixed with unknown K).
std::optional<std::string> paperStrategy(const std::string& strategy, std::optional<int> pushes_before_grasp);

}  // namespace singulate::metrics
