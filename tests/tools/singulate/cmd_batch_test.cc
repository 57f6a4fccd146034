// `singulate batch` end to end: resume after kill -9, --jobs independence,
// a torn last line, failing episodes, refused resumes and bad flags. Runs the real
// binary on scenarios/single_item.yaml with a small action cap (a few seconds per
// episode).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "common/random.h"
#include "metrics/batch_results.h"
#include "support/run_singulate.h"

namespace {

namespace fs = std::filesystem;
using singulate::metrics::EpisodeKey;
using singulate::metrics::readResultsFile;
using singulate::testing::runSingulate;

const std::string kScenario = SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml";
/// The batch every test shares: 3 episodes of one cheap strategy.
const std::string kDefinition = "--scenarios " + kScenario + " --strategies grasp-only --episodes 3 --set max_actions=2";

/// A scenario whose pile can never settle: every episode fails while building it.
const char* kNeverSettles = R"(name: never_settles
seed: 7
items:
  - {type: box_checker, count: 1}
pile: {centre: [0.6, -0.15], spread: 0.03, drop_height: 0.01, settle_time_max: 0.001, max_attempts: 1}
)";

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// key -> summary text of every line (asserting no key appears twice).
std::map<EpisodeKey, std::string> summaries(const fs::path& dir) {
  const auto file = readResultsFile(dir / "results.jsonl");
  EXPECT_FALSE(file.truncated_last_line) << dir;
  std::map<EpisodeKey, std::string> out;
  for (const auto& line : file.lines) {
    EXPECT_TRUE(out.emplace(line.key, line.failed ? "failed: " + line.failure : line.summary.dump()).second)
        << "duplicate episode " << line.key.episode << " in " << dir;
  }
  return out;
}

/// A scratch folder for this test process, removed at exit.
const fs::path& root() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("singulate_batch_test_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    std::atexit([] { fs::remove_all(fs::temp_directory_path() / ("singulate_batch_test_" + std::to_string(::getpid()))); });
    return d;
  }();
  return dir;
}

/// The uninterrupted reference batch with --jobs 2, run on first use (once per process:
/// ctest runs each test in its own process, so only the tests that need it pay for it).
struct Reference {
  fs::path dir;
  std::map<EpisodeKey, std::string> summaries;
};
const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    r.dir = root() / "reference";
    const auto run = runSingulate("batch " + kDefinition + " --jobs 2 --out " + r.dir.string());
    EXPECT_EQ(run.exit_code, 0) << run.output;
    r.summaries = summaries(r.dir);
    return r;
  }();
  EXPECT_EQ(ref.summaries.size(), 3u) << "the reference batch did not run";
  return ref;
}

class Batch : public ::testing::Test {
 protected:
  const fs::path& root_ = root();
};

TEST_F(Batch, EveryEpisodeRunsOnItsOwnPileAndOneJobGivesTheSameResultsAsTwo) {
  // The reference (--jobs 2): every index once, done, a different seed each, folders and manifest.
  const auto file = readResultsFile(reference().dir / "results.jsonl");
  std::set<int> episodes;
  std::set<std::uint64_t> seeds;
  for (const auto& line : file.lines) {
    EXPECT_FALSE(line.failed) << line.failure;
    EXPECT_EQ(line.key.scenario, "single_item");
    EXPECT_EQ(line.summary["seed"].get<std::uint64_t>(), line.seed);
    episodes.insert(line.key.episode);
    seeds.insert(line.seed);
    EXPECT_TRUE(fs::exists(reference().dir / "episodes/single_item/grasp-only" /
                           (std::string(3, '0') + std::to_string(line.key.episode)) / "summary.json"));
  }
  EXPECT_EQ(episodes, (std::set<int>{0, 1, 2}));
  EXPECT_EQ(seeds.size(), 3u);  // a different pile per episode
  const auto manifest = singulate::metrics::readManifest(reference().dir);
  EXPECT_EQ(manifest["batch"]["episodes"], 3);
  EXPECT_EQ(manifest["shard"]["count"], 1);
  EXPECT_FALSE(manifest["build"]["dependencies"]["bullet"].get<std::string>().empty());
  // The commit the build was configured at: the checkout's HEAD (none outside a git checkout).
  std::string head;
  if (FILE* git = popen("git -C " SINGULATE_SOURCE_DATA_DIR " rev-parse HEAD 2>/dev/null", "r")) {
    char line[64] = {};
    if (fgets(line, sizeof line, git)) head = std::string(line).substr(0, 40);
    pclose(git);
  }
  EXPECT_EQ(manifest["build"]["git_commit"], head);

  // --jobs 1: the same summaries, byte for byte.
  const fs::path out = root_ / "one_job";
  const auto r = runSingulate("batch " + kDefinition + " --jobs 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(summaries(out), reference().summaries);
}

/// Starts the shared batch definition with --jobs 1 into `out` in the background, its
/// output discarded; returns its pid (-1 when fork failed).
pid_t startBatch(const fs::path& out) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const std::string o = out.string();
  const int null_fd = ::open("/dev/null", O_WRONLY);
  ::dup2(null_fd, STDOUT_FILENO);
  ::dup2(null_fd, STDERR_FILENO);
  ::execl(SINGULATE_BINARY, SINGULATE_BINARY, "batch", "--scenarios", kScenario.c_str(), "--strategies", "grasp-only",
          "--episodes", "3", "--set", "max_actions=2", "--jobs", "1", "--out", o.c_str(), nullptr);
  ::_exit(127);
}

TEST_F(Batch, KilledAndResumedEqualsUninterrupted) {
  const fs::path out = root_ / "killed";
  const fs::path results = out / "results.jsonl";
  // Start the batch in the background and kill -9 it once the first line is there.
  const pid_t pid = startBatch(out);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(results) && readAll(results).find('\n') != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const auto partial = summaries(out);
  ASSERT_GE(partial.size(), 1u);
  ASSERT_LT(partial.size(), 3u) << "the batch finished before it could be killed";

  const auto r = runSingulate("batch " + kDefinition + " --jobs 2 --resume --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(partial.size()) + " recorded before"), std::string::npos) << r.output;
  EXPECT_EQ(summaries(out), reference().summaries);

  // Resuming a finished batch runs nothing and adds nothing.
  const std::string before = readAll(results);
  const auto again = runSingulate("batch " + kDefinition + " --resume --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(readAll(results), before);
}

/// The first child process of `pid` (from /proc), or 0 when it has none.
pid_t firstChild(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  pid_t child = 0;
  return (in >> child) ? child : 0;
}

TEST_F(Batch, AWorkerTerminatedFromOutsideStopsTheBatchAndIsNotRecordedAsFailed) {
  // A job scheduler that preempts a job sends SIGTERM to each of its processes, so a
  // worker can die of it before the batch notices its own: that episode was interrupted.
  const fs::path out = root_ / "worker_terminated";
  const pid_t pid = startBatch(out);
  ASSERT_GT(pid, 0);
  pid_t worker = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (worker == 0 && std::chrono::steady_clock::now() < deadline) {
    worker = firstChild(pid);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_NE(worker, 0) << "no worker started";
  ASSERT_EQ(::kill(worker, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << "the batch should stop as interrupted";
  for (const auto& [key, summary] : summaries(out))
    EXPECT_EQ(summary.rfind("failed", 0), std::string::npos) << "episode " << key.episode << ": " << summary;
  ASSERT_LT(summaries(out).size(), 3u) << "the batch finished before its worker could be terminated";

  const auto r = runSingulate("batch " + kDefinition + " --jobs 2 --resume --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(summaries(out), reference().summaries);
}

TEST_F(Batch, TruncatedLastLineIsDroppedAndThatEpisodeRunsAgain) {
  const fs::path out = root_ / "truncated";
  fs::copy(reference().dir, out, fs::copy_options::recursive);
  // Replace the last line by its first half, without the newline: a torn write.
  std::string text = readAll(out / "results.jsonl");
  const std::size_t last_start = text.rfind('\n', text.size() - 2) + 1;
  const std::string last_line = text.substr(last_start);
  text = text.substr(0, last_start) + last_line.substr(0, last_line.size() / 2);
  std::ofstream(out / "results.jsonl", std::ios::binary | std::ios::trunc) << text;
  const auto torn = readResultsFile(out / "results.jsonl");
  ASSERT_TRUE(torn.truncated_last_line);
  ASSERT_EQ(torn.lines.size(), 2u);

  const auto r = runSingulate("batch " + kDefinition + " --resume --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("incomplete"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 failed now"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 done"), std::string::npos) << r.output;
  EXPECT_EQ(summaries(out), reference().summaries);
}

TEST_F(Batch, FailingEpisodesAreRecordedWithTheirReasonAndTheBatchGoesOn) {
  const fs::path scenario = root_ / "never_settles.yaml";
  std::ofstream(scenario) << kNeverSettles;
  const fs::path out = root_ / "failing";
  const auto r = runSingulate("batch --scenarios " + scenario.string() + " " + kScenario +
                              " --strategies grasp-only --episodes 1 --set max_actions=2 --jobs 2 --out " +
                              out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = readResultsFile(out / "results.jsonl").lines;
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& line : lines) {
    if (line.key.scenario == "never_settles") {
      EXPECT_TRUE(line.failed);
      EXPECT_NE(line.failure.find("no acceptable pile"), std::string::npos) << line.failure;
      EXPECT_TRUE(line.summary.is_null());
    } else {
      EXPECT_FALSE(line.failed) << line.failure;
      EXPECT_EQ(line.summary["status"], "complete");
      EXPECT_EQ(line.summary["table2"]["actual"], 1);
    }
  }
}

TEST_F(Batch, TimeLimitKillsTheEpisodeAndRecordsIt) {
  const fs::path out = root_ / "time_limit";
  const auto r = runSingulate("batch --scenarios " + kScenario +
                              " --strategies grasp-only --episodes 1 --time-limit 0.05 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = readResultsFile(out / "results.jsonl").lines;
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].failed);
  EXPECT_EQ(lines[0].failure, "time limit 0.05 s exceeded (CPU time of the episode)");
}

TEST_F(Batch, ResumeWithAnotherDefinitionIsRefused) {
  // A quick batch (its one episode fails on the time limit at once) to resume.
  const fs::path out = root_ / "refused";
  const std::string quick = "batch --scenarios " + kScenario + " --strategies grasp-only --time-limit 0.05";
  const auto first = runSingulate(quick + " --episodes 1 --out " + out.string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string before = readAll(out / "results.jsonl");
  ASSERT_FALSE(before.empty());

  const auto r = runSingulate(quick + " --episodes 2 --resume --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("different definition"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("batch.episodes: 1 vs 2"), std::string::npos) << r.output;
  const auto other_set = runSingulate(quick + " --episodes 1 --set max_actions=3 --resume --out " + out.string());
  EXPECT_EQ(other_set.exit_code, 2) << other_set.output;
  EXPECT_NE(other_set.output.find("batch.overrides"), std::string::npos) << other_set.output;
  // A non-empty folder without --resume is refused as well; nothing is touched.
  const auto again = runSingulate(quick + " --episodes 1 --out " + out.string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
  EXPECT_EQ(readAll(out / "results.jsonl"), before);

  // While another batch holds the folder, a second one is refused.
  const int fd = ::open((out / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto locked = runSingulate(quick + " --episodes 1 --resume --out " + out.string());
  ::close(fd);
  EXPECT_EQ(locked.exit_code, 2) << locked.output;
  EXPECT_NE(locked.output.find("another singulate batch is running"), std::string::npos) << locked.output;
}

TEST_F(Batch, BadFlagsExitWithCode2NamingTheFlag) {
  const std::string out = " --out " + (root_ / "bad").string();
  const std::string base = "batch --scenarios " + kScenario + " --strategies grasp-only";
  struct Case {
    std::string args, flag;
  };
  for (const Case& c : {Case{base + " --episodes 2 --shard 3/2", "--shard"}, Case{base + " --episodes 2 --shard x", "--shard"},
                        Case{base + " --episodes 0", "--episodes"}, Case{base + " --episodes 2 --jobs 0", "--jobs"},
                        Case{"batch --scenarios " + kScenario + " --strategies adaptive sideways --episodes 2",
                             "--strategies"},
                        Case{base + " --episodes 2 --set strategy=fixed", "--set"},
                        Case{base + " --episodes 2 --set no_such_key=1", "no_such_key"},
                        Case{base + " --episodes two", "--episodes"}, Case{base, "--episodes"},
                        Case{base + " --episodes 2 --time-limit -1", "--time-limit"}}) {
    const auto r = runSingulate(c.args + out);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.flag), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(root_ / "bad"));  // nothing written for a refused batch
}

TEST_F(Batch, ShardRunsItsIndicesAndEachEpisodeIsAPlainRunWithTheDerivedSeed) {
  const fs::path out = root_ / "shard";
  const auto r = runSingulate("batch " + kDefinition + " --shard 1/2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = readResultsFile(out / "results.jsonl").lines;
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].key, (EpisodeKey{"single_item", "grasp-only", 1}));
  const std::uint64_t seed = singulate::deriveSeed(106, 1);  // single_item.yaml's seed, episode 1
  EXPECT_EQ(lines[0].seed, seed);
  const auto manifest = singulate::metrics::readManifest(out);
  EXPECT_EQ(manifest["shard"]["index"], 1);
  EXPECT_EQ(manifest["shard"]["count"], 2);

  // The same episode by hand gives the same summary.
  const fs::path single = root_ / "single_run";
  const auto run = runSingulate("run --scenario " + kScenario + " --strategy grasp-only --set max_actions=2 --seed " +
                                std::to_string(seed) + " --quiet --out " + single.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(nlohmann::ordered_json::parse(readAll(single / "summary.json")).dump(), lines[0].summary.dump());
}

}  // namespace
