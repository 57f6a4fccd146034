// `singulate sweep` end to end: one batch folder per value, the table per
// value, refused resumes and bad parameters. Two cheap single_item episodes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "metrics/batch_results.h"
#include "support/run_singulate.h"

namespace {

namespace fs = std::filesystem;
using singulate::testing::runSingulate;

const std::string kScenario = SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml";

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Sweep : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("singulate_sweep_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(Sweep, RunsOneBatchPerValueAndTabulatesThem) {
  const fs::path out = root_ / "sweep";
  const std::string definition = "sweep --param max_actions=1,2 --scenarios " + kScenario +
                                 " --strategies grasp-only --episodes 1 --jobs 2 --out " + out.string();
  const auto r = runSingulate(definition);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Each value is a normal batch folder with the value among its overrides.
  for (const std::string value : {"1", "2"}) {
    const fs::path dir = out / ("max_actions=" + value);
    const auto manifest = singulate::metrics::readManifest(dir);
    EXPECT_EQ(manifest["batch"]["overrides"].back(), "max_actions=" + value);
    const auto lines = singulate::metrics::readResultsFile(dir / "results.jsonl").lines;
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_FALSE(lines[0].failed) << lines[0].failure;
    EXPECT_EQ(lines[0].summary["config"]["max_actions"], std::stoi(value));
  }
  // The same pile in both (seed from scenario and index only).
  EXPECT_EQ(singulate::metrics::readResultsFile(out / "max_actions=1/results.jsonl").lines[0].seed,
            singulate::metrics::readResultsFile(out / "max_actions=2/results.jsonl").lines[0].seed);

  // One CSV row per value: single_item's one box is grasped singly at the first attempt.
  std::istringstream csv(readAll(out / "sweep.csv"));
  std::string header, row1, row2, extra;
  std::getline(csv, header);
  std::getline(csv, row1);
  std::getline(csv, row2);
  EXPECT_FALSE(std::getline(csv, extra));
  EXPECT_EQ(header.rfind("max_actions,label,scenario,strategy,episodes_done,episodes_failed,count_accuracy,", 0), 0u)
      << header;
  EXPECT_EQ(row1.rfind("1,\"max_actions=1\",single_item,grasp-only,1,0,1.000000,", 0), 0u) << row1;
  EXPECT_EQ(row2.rfind("2,\"max_actions=2\",single_item,grasp-only,1,0,1.000000,", 0), 0u) << row2;
  EXPECT_NE(readAll(out / "sweep.md").find("| max_actions | scenario | strategy |"), std::string::npos);
  if (r.output.find("sweep.png") != std::string::npos && r.output.find("not drawn") == std::string::npos) {
    EXPECT_TRUE(fs::exists(out / "sweep.png")) << r.output;
  }

  // Resuming the finished sweep runs nothing; another value list is refused.
  const std::string before = readAll(out / "max_actions=1/results.jsonl");
  const auto again = runSingulate(definition + " --resume");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(readAll(out / "max_actions=1/results.jsonl"), before);
  const auto other = runSingulate("sweep --param max_actions=1,3 --scenarios " + kScenario +
                                  " --strategies grasp-only --episodes 1 --resume --out " + out.string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("params"), std::string::npos) << other.output;
  const auto no_resume = runSingulate(definition);
  EXPECT_EQ(no_resume.exit_code, 2) << no_resume.output;
}

TEST_F(Sweep, BadParametersExitWithCode2BeforeRunningAnything) {
  const std::string rest = " --scenarios " + kScenario + " --strategies grasp-only --episodes 1 --out " +
                           (root_ / "bad").string();
  for (const auto& [param, expected] : {std::pair<std::string, std::string>{"max_actions", "--param"},
                                        {"max_actions=1,,2", "--param"},
                                        {"strategy=fixed,adaptive", "--param"},
                                        {"no_such_key=1,2", "no_such_key"},
                                        {"max_actions=1,banana", "max_actions"}}) {
    const auto r = runSingulate("sweep --param " + param + rest);
    EXPECT_EQ(r.exit_code, 2) << param << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << param << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(root_ / "bad"));
}

}  // namespace
