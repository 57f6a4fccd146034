// `singulate slurm submit` on a real single-node Slurm cluster that the test starts
// (tools/slurm/local_cluster.h; label `slurm`). A 2-task job array gives the
// results of a local `singulate batch --jobs 2`, and a task preempted (requeued) or
// cancelled mid-run and run again loses and duplicates no episode. A cluster that
// cannot start fails the test with the reason; it never passes.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "metrics/report.h"
#include "support/run_singulate.h"
#include "tools/slurm/local_cluster.h"

namespace {

namespace fs = std::filesystem;
using singulate::metrics::EpisodeKey;
using singulate::metrics::loadBatch;
using singulate::slurm::LocalCluster;
using singulate::testing::runSingulate;

const std::string kSingleItem = SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml";
const std::string kGreenItems = SINGULATE_SOURCE_DATA_DIR "/scenarios/green_items.yaml";
/// 2 scenarios x 2 strategies x 3 episodes with a low action cap (about 1 s each).
const std::string kSmall = "--scenarios " + kSingleItem + " " + kGreenItems +
                           " --strategies grasp-only fixed --episodes 3 --set max_actions=2";
/// 1 scenario x 2 strategies x 8 episodes: 8 per task, long enough to stop a task mid-run.
const std::string kLonger =
    "--scenarios " + kSingleItem + " --strategies grasp-only fixed --episodes 8 --set max_actions=2";

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t lineCount(const fs::path& p) {
  const std::string text = readAll(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// Polls `done` every 200 ms until it holds or `timeout_s` pass.
bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return true;
}

/// key -> (seed, failed, summary text) of every line of the merged folders.
std::map<EpisodeKey, std::string> mergedResults(const std::vector<fs::path>& dirs) {
  std::map<EpisodeKey, std::string> out;
  for (const auto& line : loadBatch(dirs).lines)
    out[line.key] = fmt::format("{} {}", line.seed, line.failed ? "failed: " + line.failure : line.summary.dump());
  return out;
}

class SlurmSubmit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = singulate::slurm::freshClusterDir();
    ASSERT_FALSE(dir_.empty()) << "cannot make a folder under /tmp";
    std::string why;
    cluster_ = LocalCluster::start(dir_, {}, &why);
    ASSERT_TRUE(cluster_) << why;  // a cluster that cannot start fails the test, loudly
  }
  void TearDown() override {
    if (cluster_) cluster_->stop();
    if (!HasFailure()) fs::remove_all(dir_);  // kept on failure, for its logs
  }

  /// `singulate slurm submit DEFINITION --out OUT EXTRA`; returns (array job, report job).
  std::pair<std::string, std::string> submit(const std::string& definition, const fs::path& out,
                                             const std::string& extra) {
    const auto r =
        runSingulate("slurm submit " + definition + " --out " + out.string() + " " + extra, cluster_->environment());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string text = readAll(out / "slurm/submissions.jsonl");
    EXPECT_FALSE(text.empty()) << r.output;
    if (text.empty()) return {};
    const auto record = nlohmann::json::parse(text.substr(text.rfind('\n', text.size() - 2) + 1));
    return {record["array_job"].get<std::string>(), record["report_job"].get<std::string>()};
  }

  /// JobState of a job or array task ("COMPLETED", "CANCELLED", ...), from slurmctld.
  std::string jobState(const std::string& job) const {
    const auto r = cluster_->run("scontrol -o show job " + job);
    std::smatch m;
    static const std::regex state(R"(JobState=(\S+))");
    return std::regex_search(r.output, m, state) ? m[1].str() : "";
  }

  /// Whether no job of the given ids is pending or running.
  bool finished(const std::string& jobs) const {
    const auto q = cluster_->run("squeue -h -o %i -j " + jobs);
    return q.exit_code == 0 && q.output.empty();
  }

  /// Slurm holds a requeued job back for two minutes (its BeginTime): once the job is
  /// pending again, let it start at once. True when it is running or done.
  bool startAgainNow(const std::string& job) const {
    return waitFor(
        [&] {
          const std::string state = jobState(job);
          if (state == "PENDING") cluster_->run("scontrol update JobId=" + job + " StartTime=now");
          return state == "RUNNING" || state == "COMPLETED";
        },
        60);
  }

  std::string diagnostics() const { return cluster_->run("squeue; scontrol -o show job").output + cluster_->logs(); }

  /// The same definition run locally with --jobs 2, and its report.
  fs::path localBatch(const std::string& definition) const {
    const fs::path local = dir_ / "local";
    const auto r = runSingulate("batch " + definition + " --jobs 2 --out " + local.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto report =
        runSingulate("report " + local.string() + " --out " + (dir_ / "local_report").string() + " --no-figures");
    EXPECT_EQ(report.exit_code, 0) << report.output;
    return local;
  }

  fs::path dir_;
  std::unique_ptr<LocalCluster> cluster_;
};

TEST_F(SlurmSubmit, ATwoTaskArrayGivesTheResultsOfALocalBatch) {
  const fs::path out = dir_ / "batch";
  const auto [array, report] = submit(kSmall, out, "--tasks 2 --cpus-per-task 1 --mem 1000M --max-running 2");
  ASSERT_FALSE(array.empty());
  ASSERT_TRUE(waitFor([&] { return finished(array + "," + report); }, 300)) << diagnostics();
  EXPECT_EQ(jobState(array + "_0"), "COMPLETED") << diagnostics();
  EXPECT_EQ(jobState(array + "_1"), "COMPLETED") << diagnostics();
  ASSERT_EQ(jobState(report), "COMPLETED") << diagnostics();

  const fs::path local = localBatch(kSmall);
  // Per-episode results: the same 12 episodes, seeds and summaries.
  const auto slurm_results = mergedResults({out / "shard-0", out / "shard-1"});
  EXPECT_EQ(slurm_results.size(), 12u);
  EXPECT_EQ(slurm_results, mergedResults({local}));
  // Every summary.json byte for byte.
  int compared = 0;
  for (const auto& [key, text] : slurm_results) {
    const fs::path rel = fs::path("episodes") / key.scenario / key.strategy / fmt::format("{:04d}", key.episode);
    const fs::path shard = out / fmt::format("shard-{}", key.episode % 2);
    ASSERT_TRUE(fs::exists(shard / rel / "summary.json")) << shard / rel;
    EXPECT_EQ(readAll(shard / rel / "summary.json"), readAll(local / rel / "summary.json")) << rel;
    ++compared;
  }
  EXPECT_EQ(compared, 12);
  // The report job's Table II is the local one's.
  ASSERT_TRUE(fs::exists(out / "report/table2.csv")) << diagnostics();
  EXPECT_EQ(readAll(out / "report/table2.csv"), readAll(dir_ / "local_report/table2.csv"));
  EXPECT_EQ(readAll(out / "report/missing_episodes.csv"), "scenario,strategy,episode,shard,folder\n");
  // Each task ran its shard with the CPUs it was given.
  EXPECT_NE(readAll(out / "slurm/logs/shard-1.log").find("shard 1/2 on"), std::string::npos);
  EXPECT_NE(readAll(out / "slurm/logs/shard-1.log").find("with 1 job(s)"), std::string::npos);
}

/// "K already recorded" of the last start of a task, from its log; -1 when absent.
int recordedAtLastStart(const fs::path& log) {
  const std::string text = readAll(log);
  static const std::regex start(R"((\d+) already recorded)");
  int last = -1;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), start); it != std::sregex_iterator(); ++it)
    last = std::stoi((*it)[1].str());
  return last;
}

TEST_F(SlurmSubmit, ATaskPreemptedMidRunAndRequeuedLosesAndDuplicatesNothing) {
  const fs::path out = dir_ / "batch";
  const auto [array, report] = submit(kLonger, out, "--tasks 2");
  ASSERT_FALSE(array.empty());
  // Preempt task 1 once it has recorded an episode: Slurm requeues it (what PreemptMode=REQUEUE does).
  const fs::path results = out / "shard-1/results.jsonl";
  ASSERT_TRUE(waitFor([&] { return lineCount(results) >= 1; }, 120)) << diagnostics();
  const auto requeue = cluster_->run("scontrol requeue " + array + "_1");
  ASSERT_EQ(requeue.exit_code, 0) << requeue.output << diagnostics();
  ASSERT_TRUE(startAgainNow(array + "_1")) << diagnostics();
  ASSERT_TRUE(waitFor([&] { return finished(array + "," + report); }, 300)) << diagnostics();
  ASSERT_EQ(jobState(array + "_1"), "COMPLETED") << diagnostics();
  ASSERT_EQ(jobState(report), "COMPLETED") << diagnostics();

  // The task really stopped mid-run and resumed: its second start found part of its shard.
  const fs::path log = out / "slurm/logs/shard-1.log";
  EXPECT_NE(readAll(log).find("requeued 1 time(s)"), std::string::npos) << readAll(log);
  const int recorded = recordedAtLastStart(log);
  EXPECT_GT(recorded, 0) << readAll(log);
  EXPECT_LT(recorded, 8) << "the task ended before it was preempted\n" << readAll(log);
  // Each episode once (loadBatch refuses duplicates), none lost, the local results.
  EXPECT_EQ(lineCount(results), 8u);
  const auto slurm_results = mergedResults({out / "shard-0", out / "shard-1"});
  EXPECT_EQ(slurm_results.size(), 16u);
  EXPECT_EQ(slurm_results, mergedResults({localBatch(kLonger)}));
  EXPECT_EQ(readAll(out / "report/table2.csv"), readAll(dir_ / "local_report/table2.csv"));
}

TEST_F(SlurmSubmit, ATaskCancelledMidRunIsNamedByTheReportAndRunAgainLosesNothing) {
  const fs::path out = dir_ / "batch";
  const auto [array, report] = submit(kLonger, out, "--tasks 2");
  ASSERT_FALSE(array.empty());
  const fs::path results = out / "shard-0/results.jsonl";
  ASSERT_TRUE(waitFor([&] { return lineCount(results) >= 1; }, 120)) << diagnostics();
  ASSERT_EQ(cluster_->run("scancel " + array + "_0").exit_code, 0) << diagnostics();
  ASSERT_TRUE(waitFor([&] { return finished(array + "," + report); }, 120)) << diagnostics();
  EXPECT_EQ(jobState(array + "_0"), "CANCELLED") << diagnostics();
  // The report waits for every task to succeed; Slurm drops it when one did not.
  EXPECT_EQ(jobState(report), "CANCELLED") << diagnostics();
  EXPECT_FALSE(fs::exists(out / "report/report.md"));

  // Reported by hand now, the incomplete shard and its missing episodes are named.
  const std::size_t recorded = lineCount(results);
  ASSERT_LT(recorded, 8u) << "the task ended before it was cancelled";
  const auto partial = runSingulate("report " + (out / "shard-0").string() + " " + (out / "shard-1").string() +
                                    " --out " + (dir_ / "partial").string() + " --no-figures --require-complete");
  EXPECT_EQ(partial.exit_code, 1) << partial.output;
  EXPECT_NE(partial.output.find(fmt::format("{} of 16 episodes of the batch have no result line", 8 - recorded)),
            std::string::npos)
      << partial.output;
  EXPECT_NE(partial.output.find("shard 0/2 (" + (out / "shard-0").string() + "): no result for single_item/"),
            std::string::npos)
      << partial.output;
  EXPECT_EQ(lineCount(dir_ / "partial/missing_episodes.csv"), 1 + 8 - recorded);

  // Run the cancelled task again: it continues its shard.
  ASSERT_EQ(cluster_->run("scontrol requeue " + array + "_0").exit_code, 0) << diagnostics();
  ASSERT_TRUE(startAgainNow(array + "_0")) << diagnostics();
  ASSERT_TRUE(waitFor([&] { return finished(array); }, 300)) << diagnostics();
  EXPECT_EQ(jobState(array + "_0"), "COMPLETED") << diagnostics();
  EXPECT_EQ(recordedAtLastStart(out / "slurm/logs/shard-0.log"), static_cast<int>(recorded));
  const auto slurm_results = mergedResults({out / "shard-0", out / "shard-1"});
  EXPECT_EQ(slurm_results.size(), 16u);
  EXPECT_EQ(slurm_results, mergedResults({localBatch(kLonger)}));
}

// The cluster itself: what it says when it cannot start.

TEST(LocalCluster, AControllerPortThatIsTakenFailsTheStartAndSaysWhy) {
  // Hold a port, then ask the controller to listen on it.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t length = sizeof(a);
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length), 0);
  LocalCluster::Options options;
  options.controller_port = ntohs(a.sin_port);
  const fs::path dir = singulate::slurm::freshClusterDir();
  std::string why;
  const auto cluster = LocalCluster::start(dir, options, &why);
  ::close(fd);
  EXPECT_FALSE(cluster) << "started on a taken port";
  EXPECT_NE(why.find("slurmctld exited"), std::string::npos) << why;
  EXPECT_NE(why.find(std::to_string(options.controller_port)), std::string::npos) << why;
  EXPECT_NE(why.find("Address already in use"), std::string::npos) << why;
  fs::remove_all(dir);
}

TEST(LocalCluster, NoMungeFailsTheStartAndSaysWhy) {
  LocalCluster::Options options;
  options.munged = "/nonexistent/munged";
  const fs::path dir = singulate::slurm::freshClusterDir();
  std::string why;
  EXPECT_FALSE(LocalCluster::start(dir, options, &why));
  EXPECT_NE(why.find("/nonexistent/munged not found"), std::string::npos) << why;
  EXPECT_NE(why.find("apt-get install slurm-wlm munge"), std::string::npos) << why;
  fs::remove_all(dir);
}

}  // namespace
