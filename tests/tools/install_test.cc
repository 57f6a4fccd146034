// `cmake --install`: the installed binary finds its data (assets, scenarios, plot scripts)
// under <prefix>/share/singulate, without the source tree or SINGULATE_DATA_DIR, and runs
// the installed default scenario from an empty folder as the build-tree binary does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/batch_folder.h"
#include "support/run_singulate.h"

namespace {

namespace fs = std::filesystem;
using singulate::testing::runShell;

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Install, TheInstalledBinaryRunsTheInstalledDefaultScenarioFromAnEmptyFolder) {
  const fs::path root = singulate::testing::freshDir("install");
  const fs::path prefix = root / "prefix";
  const auto install =
      runShell(std::string(CMAKE_COMMAND) + " --install " + SINGULATE_BUILD_DIR + " --prefix " + prefix.string());
  ASSERT_EQ(install.exit_code, 0) << install.output;
  const fs::path data = prefix / "share/singulate";
  for (const char* file :
       {"bin/singulate", "share/singulate/scenarios/default.yaml", "share/singulate/assets/pr2/pr2.urdf",
        "share/singulate/assets/reference/paper_table2.csv", "share/singulate/tools/plot_report.py"})
    EXPECT_TRUE(fs::exists(prefix / file)) << file;

  // From an empty folder, with nothing pointing at the source tree.
  const fs::path empty = root / "empty";
  fs::create_directories(empty);
  const auto run =
      runShell("cd " + empty.string() + " && env -u SINGULATE_DATA_DIR " + (prefix / "bin/singulate").string() +
            " -v run --scenario " + (data / "scenarios/default.yaml").string() +
            " --strategy grasp-only --seed 3 --set max_actions=2 --quiet --out episode");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("data folder: " + data.string() + "\n"), std::string::npos) << run.output;
  ASSERT_TRUE(fs::exists(empty / "episode/summary.json"));

  // The same episode as the build-tree binary's on the source tree's scenario.
  const auto reference = singulate::testing::runSingulate("run --scenario " SINGULATE_SOURCE_DATA_DIR
                                                          "/scenarios/default.yaml --strategy grasp-only --seed 3 "
                                                          "--set max_actions=2 --quiet --out " +
                                                          (root / "reference").string());
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  EXPECT_EQ(readAll(empty / "episode/summary.json"), readAll(root / "reference/summary.json"));
  fs::remove_all(root);
}

}  // namespace
