#pragma once
// report.html: the batch report as one self-contained page (inline style, relative
// links): the batch and its warnings, Table II per scenario with 95 % intervals and the
// paper's column, the failures and paired differences, the figures, the grasps by item
// type, and one row per episode (failed and incomplete first) linking its arrangement
// picture, its video when there is one, and its folder.

#include <filesystem>
#include <string>
#include <vector>

#include "metrics/grasps_by_type.h"
#include "metrics/paper_table2.h"
#include "metrics/report.h"

namespace singulate::metrics {

/// The page for a report written into `report_dir` (links are relative to it).
/// `figures` are file names in `report_dir` to show (those that exist are shown).
std::string htmlReport(const MergedBatch& batch, const BatchReport& report, const PaperTable2& paper,
                       const GraspsByType* by_type, const std::filesystem::path& report_dir,
                       const std::vector<std::string>& figures);

/// Text with &, <, >, " and ' escaped for HTML.
std::string htmlEscape(const std::string& text);

}  // namespace singulate::metrics
