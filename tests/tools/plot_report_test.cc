// tools/plot_report.py on hand-written report CSVs: every figure is written as a
// non-empty PNG; a missing table2.csv is exit 2. Skipped without python3 + matplotlib.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/batch_folder.h"
#include "support/python.h"

namespace {

namespace fs = std::filesystem;

int runScript(const std::string& python, const fs::path& dir) {
  const std::string command = python + " " SINGULATE_SOURCE_DATA_DIR "/tools/plot_report.py '" + dir.string() +
                              "' >'" + (dir / "log.txt").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

TEST(PlotReport, WritesEveryFigure) {
  const auto python = singulate::testing::pythonWithMatplotlib();
  if (!python) GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path dir = singulate::testing::freshDir("plot_report");
  // The columns the script reads from table2.csv (the report writes many more); one
  // row without a paper figure and with an undefined interval.
  singulate::testing::writeFile(
      dir / "table2.csv",
      "scenario,strategy,single_per_attempt_pooled,single_per_attempt_pooled_lo,single_per_attempt_pooled_hi,"
      "grasp_errors_per_attempt_pooled,grasp_errors_per_attempt_pooled_lo,grasp_errors_per_attempt_pooled_hi,"
      "pushes_per_counted_pooled,pushes_per_counted_pooled_lo,pushes_per_counted_pooled_hi,"
      "paper_single_per_attempt,paper_grasp_errors_per_attempt,paper_pushes_per_counted\n"
      "paper_b,grasp-only,0.33,0.19,0.51,0.57,0.39,0.73,0,0,0,0.60,0.33,\n"
      "paper_b,adaptive,0.86,0.69,0.95,0.07,0.02,0.22,4.44,2.91,5.98,1.00,0.00,4.8\n"
      "default,adaptive,0.5,,,0.2,,,3.0,,,,,\n");
  // Two arrangement pictures.
  std::string arrangements = "scenario,strategy,episode,path\n";
  for (int e = 0; e < 2; ++e) {
    const fs::path png = dir / "pics" / (std::to_string(e) + ".png");
    fs::create_directories(png.parent_path());
    cv::imwrite(png.string(), cv::Mat(30, 50, CV_8UC3, cv::Scalar(20 + 100 * e, 120, 200)));
    arrangements += "paper_b,adaptive," + std::to_string(e) + "," + png.string() + "\n";
  }
  singulate::testing::writeFile(dir / "arrangements.csv", arrangements);

  ASSERT_EQ(runScript(*python, dir), 0) << dir / "log.txt";
  for (const char* f : {"singulation_rate.png", "grasp_errors.png", "pushes_per_counted.png", "arrangements.png"}) {
    ASSERT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 1000u) << f;
    EXPECT_TRUE(isPng(dir / f)) << f;
  }
  fs::remove_all(dir);
}

TEST(PlotReport, MissingTableIsExit2) {
  const auto python = singulate::testing::pythonWithMatplotlib();
  if (!python) GTEST_SKIP() << "no python3 with matplotlib";
  const fs::path dir = singulate::testing::freshDir("plot_report_missing");
  EXPECT_EQ(runScript(*python, dir), 2);
  fs::remove_all(dir);
}

}  // namespace
