// report.html in a real browser: headless Chromium loads the page `singulate report`
// writes for a hand-made batch (one failed, one incomplete and two complete episodes,
// arrangement pictures, the matplotlib figures), takes a screenshot, and dumps the DOM
// after the page's scripts ran. Every image and link must resolve, no image may fail to
// load, and the page must not be blank. Without Chromium the test fails and says why.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "support/batch_folder.h"
#include "support/run_singulate.h"

namespace {

namespace fs = std::filesystem;
using singulate::testing::doneLine;
using singulate::testing::EpisodeCounts;
using singulate::testing::runShell;
using singulate::testing::runSingulate;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Debian's chromium, or "" when it is not installed.
std::string chromium() {
  for (const char* c : {"chromium", "/usr/bin/chromium", "chromium-browser"})
    if (runShell(std::string("command -v ") + c + " >/dev/null").exit_code == 0) return c;
  return "";
}

/// A batch of paper_b x {grasp-only, adaptive} x 2 episodes in `dir`: adaptive 0 failed,
/// grasp-only 1 incomplete, with arrangement pictures for the done ones.
fs::path makeBatch(const fs::path& dir) {
  const EpisodeCounts some = {10, 9, 10, 40, 8, 1, 0, 0, 1, 0, 0, 1080};
  std::string incomplete = doneLine("paper_b", "grasp-only", 1, some);
  const std::string complete = "\"status\":\"complete\"";
  incomplete.replace(incomplete.find(complete), complete.size(), "\"status\":\"action_cap\"");
  singulate::testing::writeFile(dir / "manifest.json",
                                singulate::testing::manifestText(2, 0, 1, {"paper_b"}, {"grasp-only", "adaptive"}));
  singulate::testing::writeFile(
      dir / "results.jsonl", singulate::testing::failedLine("paper_b", "adaptive", 0, "exit signal 11") +
                                 doneLine("paper_b", "adaptive", 1, some) + doneLine("paper_b", "grasp-only", 0, some) +
                                 incomplete);
  for (const auto& [strategy, episode] : {std::pair{"adaptive", 1}, {"grasp-only", 0}, {"grasp-only", 1}}) {
    const fs::path episode_dir = dir / "episodes/paper_b" / strategy / fmt::format("{:04d}", episode);
    fs::create_directories(episode_dir);
    cv::Mat picture(120, 200, CV_8UC3, cv::Scalar(40, 120, 200));
    cv::circle(picture, {100, 60}, 30, cv::Scalar(255, 255, 255), -1);
    cv::imwrite((episode_dir / "arrangement.png").string(), picture);
    singulate::testing::writeFile(episode_dir / "summary.json", "{}\n");
  }
  return dir;
}

TEST(ReportHtml, LoadsInABrowserWithEveryImageAndLinkResolvedAndFailuresFirst) {
  const std::string browser = chromium();
  ASSERT_FALSE(browser.empty()) << "chromium is not installed (Debian: apt-get install chromium, or "
                                   "bash tools/install_deps.sh): the page cannot be tested in a browser";
  const fs::path root = singulate::testing::freshDir("report_html_browser");
  const fs::path batch = makeBatch(root / "batch");
  const fs::path out = root / "report";
  const auto report = runSingulate("report " + batch.string() + " --out " + out.string());
  ASSERT_EQ(report.exit_code, 0) << report.output;
  const fs::path page = out / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string html = readAll(page);

  // Every src and href of the page names a file that exists, relative to the page.
  static const std::regex reference(R"re((?:src|href)="([^"#][^"]*)")re");
  std::set<std::string> references;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference); it != std::sregex_iterator(); ++it)
    references.insert((*it)[1].str());
  EXPECT_GE(references.size(), 3u + 3u + 1u) << "three arrangements, three summaries, a figure at least";
  for (const std::string& r : references) {
    EXPECT_EQ(r.find(root.string()), std::string::npos) << "not relative: " << r;
    EXPECT_TRUE(fs::exists(out / r)) << r << " does not resolve from " << out;
  }
  // Failed first, then incomplete, then complete.
  const std::size_t failed = html.find("<tr class=\"failed\">");
  const std::size_t incomplete = html.find("<tr class=\"incomplete\">");
  const std::size_t complete = html.find("<tr class=\"complete\">");
  ASSERT_NE(failed, std::string::npos);
  ASSERT_NE(incomplete, std::string::npos);
  ASSERT_NE(complete, std::string::npos);
  EXPECT_LT(failed, incomplete);
  EXPECT_LT(incomplete, complete);
  EXPECT_NE(html.find("exit signal 11"), std::string::npos);

  // The browser: the DOM after the page's script ran, and a screenshot.
  const std::string flags =
      "--headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars "
      "--virtual-time-budget=10000 --user-data-dir=" +
      (root / "profile").string();
  const auto dom = runShell(browser + " " + flags + " --dump-dom file://" + page.string());
  ASSERT_EQ(dom.exit_code, 0) << dom.output;
  EXPECT_NE(dom.output.find("data-broken-images=\"0\""), std::string::npos)
      << "an image did not load, or the page's script did not run:\n"
      << dom.output.substr(0, 3000);
  EXPECT_NE(dom.output.find("Table II report"), std::string::npos);
  const fs::path shot = root / "screenshot.png";
  const auto screenshot = runShell(browser + " " + flags + " --window-size=1280,1600 --screenshot=" + shot.string() +
                                " file://" + page.string());
  ASSERT_EQ(screenshot.exit_code, 0) << screenshot.output;
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty()) << screenshot.output;
  EXPECT_EQ(image.cols, 1280);
  // Not blank: a good share of the pixels is text, table lines or pictures.
  const double inked = cv::countNonZero(image < 200) / static_cast<double>(image.total());
  EXPECT_GT(inked, 0.02) << "the screenshot is (nearly) blank: " << inked;
  fs::remove_all(root);
}

TEST(ReportHtml, FiguresOfAnEarlierReportIntoTheSameFolderAreNotShown) {
  const fs::path root = singulate::testing::freshDir("report_html_stale");
  const fs::path batch = makeBatch(root / "batch");
  const fs::path out = root / "report";
  singulate::testing::writeFile(out / "singulation_rate.png", "an old figure");
  const auto r = runSingulate("report " + batch.string() + " --out " + out.string() + " --force --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "singulation_rate.png"));
  const std::string html = readAll(out / "report.html");
  EXPECT_EQ(html.find("singulation_rate.png"), std::string::npos);
  EXPECT_NE(html.find("No figures were drawn"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace
