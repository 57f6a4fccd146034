// `singulate slurm submit` without a cluster: the scripts it writes, run by bash as Slurm
// would run them (its environment variables set by hand), start the right shard with
// the batch's own options; sbatch's answers are read right; bad options are refused
// with exit 2 naming the flag, before anything is submitted.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/batch_folder.h"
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

/// A single-quoted shell word.
std::string shellWord(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// An executable script with `body` after the shebang.
fs::path script(const fs::path& file, const std::string& body) {
  std::ofstream(file) << "#!/bin/bash\n" << body;
  fs::permissions(file, fs::perms::owner_all);
  return file;
}

class SbatchScripts : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = singulate::testing::freshDir(std::string("sbatch_") +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(SbatchScripts, ATaskRunsItsShardOfTheBatchWithTheBatchsOwnOptions) {
  // A scenario and config whose paths need quoting, and a fake singulate that records its arguments.
  const fs::path odd = root_ / "it's a dir";
  fs::create_directories(odd);
  fs::copy_file(kScenario, odd / "pile.yaml");
  singulate::testing::writeFile(odd / "config.yaml", "max_actions: 3\n");
  const fs::path fake = script(root_ / "fake_singulate", "printf '%s\\n' \"$@\" > \"$ARGS_FILE\"\n");
  const fs::path out = root_ / "batch";
  const auto r = runSingulate(fmt::format(
      "slurm submit --scenarios {} --strategies grasp-only adaptive --episodes 5 "
      "--config {} --set 'pushes_before_grasp=4' --time-limit 600 --tasks 3 "
      "--cpus-per-task 2 --mem 4G --time 1-02:00 --partition cpu,preempt "
      "--max-running 2 --sbatch-arg=--account=lab --binary {} --out {} --dry-run",
      shellWord((odd / "pile.yaml").string()), shellWord((odd / "config.yaml").string()), fake.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nothing submitted"), std::string::npos) << r.output;
  const std::string array = readAll(out / "slurm/array.sbatch");
  for (const char* directive : {"#SBATCH --array=0-2%2\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --mem=4G\n",
                                "#SBATCH --requeue\n", "#SBATCH --time=1-02:00\n", "#SBATCH --partition=cpu,preempt\n",
                                "#SBATCH --account=lab\n", "#SBATCH --open-mode=append\n"})
    EXPECT_NE(array.find(directive), std::string::npos) << directive << " not in\n" << array;
  EXPECT_NE(array.find("#SBATCH --output=" + out.string() + "/slurm/logs/shard-%a.log\n"), std::string::npos);

  // Task 1 of 3 with 2 CPUs, as Slurm starts it.
  const fs::path args_file = root_ / "args.txt";
  const int status =
      std::system(fmt::format("cd / && ARGS_FILE={} SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=2 bash {} "
                              "> {} 2>&1",
                              args_file.string(), (out / "slurm/array.sbatch").string(), (root_ / "task.log").string())
                      .c_str());
  ASSERT_EQ(status, 0) << readAll(root_ / "task.log");
  const std::string expected = fmt::format(
      "batch\n--scenarios\n{}\n--strategies\ngrasp-only\nadaptive\n--episodes\n5\n--config\n{}\n--set\n"
      "pushes_before_grasp=4\n--time-limit\n600\n--shard\n1/3\n--resume\n--jobs\n2\n--out\n{}\n",
      (odd / "pile.yaml").string(), (odd / "config.yaml").string(), (out / "shard-1").string());
  EXPECT_EQ(readAll(args_file), expected);
  EXPECT_NE(readAll(root_ / "task.log").find("shard 1/3"), std::string::npos) << readAll(root_ / "task.log");

  // The report merges all three shards.
  ASSERT_EQ(std::system(fmt::format("ARGS_FILE={} bash {} > /dev/null 2>&1", args_file.string(),
                                    (out / "slurm/report.sbatch").string())
                            .c_str()),
            0);
  EXPECT_EQ(readAll(args_file),
            fmt::format("report\n{0}/shard-0\n{0}/shard-1\n{0}/shard-2\n--out\n{0}/report\n--force\n", out.string()));
}

TEST_F(SbatchScripts, SubmitsTheArrayThenTheReportAfterItAndRecordsBothJobs) {
  // A fake sbatch that logs its arguments and answers like `sbatch --parsable` on a named cluster.
  const fs::path log = root_ / "sbatch.log";
  const fs::path sbatch =
      script(root_ / "sbatch",
             fmt::format("echo \"$@\" >> {}\necho \"$((4241 + $(wc -l < {})));lab\"\n", log.string(), log.string()));
  const fs::path out = root_ / "batch";
  const std::string definition = "--scenarios " + kScenario + " --strategies fixed --episodes 2 --tasks 2";
  const auto r =
      runSingulate(fmt::format("slurm submit {} --sbatch {} --out {}", definition, sbatch.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("submitted job array 4242"), std::string::npos) << r.output;
  const std::string calls = readAll(log);
  EXPECT_NE(calls.find("--parsable " + (out / "slurm/array.sbatch").string() + "\n"), std::string::npos) << calls;
  EXPECT_NE(calls.find("--parsable --dependency=afterok:4242 --kill-on-invalid-dep=yes " +
                       (out / "slurm/report.sbatch").string() + "\n"),
            std::string::npos)
      << calls;
  const auto record = nlohmann::json::parse(readAll(out / "slurm/submissions.jsonl"));
  EXPECT_EQ(record["array_job"], "4242");
  EXPECT_EQ(record["report_job"], "4243");
  EXPECT_EQ(record["tasks"], 2);

  // Submitting again into the same folder continues the same batch; a script edited by hand stays.
  const auto again =
      runSingulate(fmt::format("slurm submit {} --sbatch {} --out {}", definition, sbatch.string(), out.string()));
  EXPECT_EQ(again.exit_code, 0) << again.output;
  std::ofstream(out / "slurm/array.sbatch", std::ios::app) << "# edited\n";
  const auto edited =
      runSingulate(fmt::format("slurm submit {} --sbatch {} --out {}", definition, sbatch.string(), out.string()));
  EXPECT_EQ(edited.exit_code, 2) << edited.output;
  EXPECT_NE(edited.output.find("array.sbatch: exists with other content"), std::string::npos) << edited.output;
  EXPECT_NE(readAll(out / "slurm/array.sbatch").find("# edited"), std::string::npos);
}

TEST_F(SbatchScripts, ARefusalBySbatchIsReportedWithItsWords) {
  const fs::path sbatch =
      script(root_ / "sbatch", "echo 'sbatch: error: invalid partition specified: gpu' >&2\nexit 1\n");
  const auto r =
      runSingulate(fmt::format("slurm submit --scenarios {} --strategies fixed --episodes 2 --partition gpu "
                               "--sbatch {} --out {}",
                               kScenario, sbatch.string(), (root_ / "batch").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(
      r.output.find("array.sbatch: sbatch: refused the job (exit 1): sbatch: error: invalid partition specified: gpu"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(root_ / "batch/slurm/submissions.jsonl"));
}

TEST_F(SbatchScripts, AFolderWithShardsOfAnotherBatchIsRefused) {
  const fs::path out = root_ / "batch";
  const std::string definition = "--scenarios " + kScenario + " --strategies fixed --set max_actions=2";
  ASSERT_EQ(runSingulate(fmt::format("batch {} --episodes 2 --shard 0/2 --out {}/shard-0", definition, out.string()))
                .exit_code,
            0);
  const auto r =
      runSingulate(fmt::format("slurm submit {} --episodes 3 --tasks 2 --out {} --dry-run", definition, out.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard-0/manifest.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("batch.episodes"), std::string::npos) << r.output;
  // The same definition in another split is refused too; the same split is accepted.
  const auto split =
      runSingulate(fmt::format("slurm submit {} --episodes 2 --tasks 1 --out {} --dry-run", definition, out.string()));
  EXPECT_EQ(split.exit_code, 2) << split.output;
  const auto same =
      runSingulate(fmt::format("slurm submit {} --episodes 2 --tasks 2 --out {} --dry-run", definition, out.string()));
  EXPECT_EQ(same.exit_code, 0) << same.output;
}

TEST_F(SbatchScripts, BadOptionsAreRefusedNamingTheFlag) {
  const std::string definition = "slurm submit --scenarios " + kScenario + " --strategies fixed --episodes 3 --dry-run";
  const fs::path out = root_ / "batch";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--tasks 0 --out " + out.string(), "--tasks: must be in [1, 10000]"},
      {"--tasks 4 --out " + out.string(), "--tasks: 4 tasks for 3 episode indices"},
      {"--cpus-per-task 999 --out " + out.string(), "--cpus-per-task: must be in [1, 256]"},
      {"--max-running -1 --out " + out.string(), "--max-running: must be in [0, 10000]"},
      {"--time '2 hours' --out " + out.string(), "--time: '2 hours' is not a Slurm time"},
      {"--mem 8GB --out " + out.string(), "--mem: '8GB' is not a Slurm memory size"},
      {"--partition 'a b' --out " + out.string(), "--partition: 'a b' is not a partition name"},
      {"--sbatch-arg='--account lab' --out " + out.string(), "--sbatch-arg: '--account lab' is not one sbatch option"},
      {"--job-name 'x;y' --out " + out.string(), "--job-name: 'x;y' must be"},
      {"--sbatch-arg=--comment=a#b --out " + out.string(), "--sbatch-arg: '--comment=a#b' is not one sbatch option"},
      {"--out '" + (root_ / "run#3").string() + "'", "--out: '" + (root_ / "run#3").string() + "': Slurm's #SBATCH"},
      {"--out '" + (root_ / "a b").string() + "'", "--out: '" + (root_ / "a b").string() + "': Slurm's #SBATCH"},
      {"--binary /nonexistent/singulate --out " + out.string(),
       "--binary: '/nonexistent/singulate' is not an executable"},
  };
  for (const auto& [flags, message] : cases) {
    const auto r = runSingulate(definition + " " + flags);
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << flags << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out / "slurm")) << "a refused submission wrote nothing";
}

}  // namespace
