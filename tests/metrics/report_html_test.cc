// report.html as text: escaping, and links relative to the report folder.
#include "metrics/report_html.h"

#include <gtest/gtest.h>

#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;

/// The page of a one-episode batch in `dir` whose episode failed with `reason`, reported into `report_dir`.
std::string pageOfOneFailedEpisode(const fs::path& dir, const std::string& reason, const fs::path& report_dir) {
  testing::writeFile(dir / "manifest.json", testing::manifestText(1, 0, 1, {"paper_b"}, {"adaptive"}));
  testing::writeFile(dir / "results.jsonl", testing::failedLine("paper_b", "adaptive", 0, reason));
  testing::writeFile(dir / "episodes/paper_b/adaptive/0000/worker.log", "boom\n");
  const MergedBatch batch = loadBatch({dir});
  const BatchReport report = aggregate(batch.lines, batch.scenarios, batch.strategies);
  return htmlReport(batch, report, PaperTable2::loadShipped(), nullptr, report_dir, {});
}

TEST(ReportHtml, EscapesWhatHtmlWouldRead) {
  EXPECT_EQ(htmlEscape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(htmlEscape("plain"), "plain");
}

TEST(ReportHtml, LinksEpisodesRelativeToTheReportAndEscapesTheirReasons) {
  const fs::path root = testing::freshDir("report_html_unit");
  const std::string html = pageOfOneFailedEpisode(root / "batch", "boom <x>", root / "report");
  EXPECT_NE(html.find("<td>boom &lt;x&gt;</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("href=\"../batch/episodes/paper_b/adaptive/0000/worker.log\""), std::string::npos) << html;
  EXPECT_NE(html.find("No figures were drawn"), std::string::npos);
  // The only absolute path is the list of result folders.
  std::size_t absolute = 0;
  for (std::size_t at = html.find(root.string()); at != std::string::npos; at = html.find(root.string(), at + 1))
    ++absolute;
  EXPECT_EQ(absolute, 1u) << html;
  fs::remove_all(root);
}

TEST(ReportHtml, LinksAnEpisodesVideoAndContactSheetWhenReplayWroteThem) {
  const fs::path root = testing::freshDir("report_html_video");
  const std::string without = pageOfOneFailedEpisode(root / "batch", "boom", root / "report");
  EXPECT_EQ(without.find("episode.mp4"), std::string::npos);
  EXPECT_NE(without.find("singulate replay"), std::string::npos) << "says how to get a video";
  testing::writeFile(root / "batch/episodes/paper_b/adaptive/0000/episode.mp4", "not really a video");
  testing::writeFile(root / "batch/episodes/paper_b/adaptive/0000/episode_steps.png", "not really a picture");
  const std::string with = pageOfOneFailedEpisode(root / "batch", "boom", root / "report");
  EXPECT_NE(with.find("href=\"../batch/episodes/paper_b/adaptive/0000/episode.mp4\""), std::string::npos) << with;
  EXPECT_NE(with.find("href=\"../batch/episodes/paper_b/adaptive/0000/episode_steps.png\""), std::string::npos) << with;
  fs::remove_all(root);
}

TEST(ReportHtml, LinksKeepHashesPercentsAndSpacesInFolderNames) {
  const fs::path root = testing::freshDir("report_html_url");
  const fs::path dir = root / "run#2 100%";
  const std::string html = pageOfOneFailedEpisode(dir, "boom", root / "report");
  EXPECT_NE(html.find("href=\"../run%232%20100%25/episodes/paper_b/adaptive/0000/worker.log\""), std::string::npos)
      << html;
  fs::remove_all(root);
}

}  // namespace
}  // namespace singulate::metrics
