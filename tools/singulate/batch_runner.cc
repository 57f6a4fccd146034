#include "tools/singulate/batch_runner.h"

#include <LinearMath/btScalar.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <pcl/pcl_config.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <spdlog/version.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/core/version.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/file_io.h"
#include "common/hash.h"
#include "common/random.h"
#include "decision/episode_config.h"
#include "metrics/batch_results.h"
#include "sim/episode/episode_runner.h"
#include "sim/scenario/scenario.h"
#include "tools/singulate/batch_manifest.h"
#include "tools/singulate/batch_progress.h"
#include "tools/singulate/run_provenance.h"
#include "tools/singulate/worker_pool.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

/// argv for the worker: `singulate run ...` on one episode.
std::vector<std::string> workerArgs(const BatchDefinition& def, const Job& job) {
  std::vector<std::string> a = {"singulate", "run", "--scenario", job.scenario_file, "--strategy", job.key.strategy,
                                "--seed", std::to_string(job.seed)};
  if (!def.config_file.empty()) {
    a.push_back("--config");
    a.push_back(fs::absolute(def.config_file).string());
  }
  for (const std::string& o : def.overrides) {
    a.push_back("--set");
    a.push_back(o);
  }
  a.insert(a.end(), {"--quiet", "--out", job.dir.string(), "--force"});
  return a;
}

}  // namespace

int defaultJobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void parseShard(const std::string& text, const std::string& flag, int* index, int* count) {
  const std::size_t slash = text.find('/');
  int k = -1, n = -1;
  std::size_t used_k = 0, used_n = 0;
  try {
    if (slash != std::string::npos) {
      k = std::stoi(text.substr(0, slash), &used_k);
      n = std::stoi(text.substr(slash + 1), &used_n);
    }
  } catch (const std::exception&) {
    k = n = -1;
  }
  if (slash == std::string::npos || used_k != slash || used_n != text.size() - slash - 1 || n < 1 || k < 0 || k >= n) {
    throw InputError("<cli>", flag, fmt::format("'{}' is not K/N with 0 <= K < N, e.g. 0/4", text));
  }
  *index = k;
  *count = n;
}

BatchOutcome runBatch(const BatchDefinition& def, const BatchRunOptions& options) {
  // Each job is a worker process with a whole simulated world.
  if (options.jobs < 1 || options.jobs > 256) {
    throw InputError("<cli>", "--jobs", fmt::format("must be in [1, 256], got {}", options.jobs));
  }
  const ordered_json manifest = makeManifest(def, options.shard_index, options.shard_count);
  const fs::path& out = options.out;
  const fs::path results = out / "results.jsonl";

  // The folder: new, or (with --resume) the same batch and build as before.
  std::error_code ec;
  const bool exists = fs::exists(out, ec);
  if (exists && !fs::is_directory(out, ec)) throw InputError(out.string(), "--out", "exists and is not a folder");
  const bool empty = !exists || fs::is_empty(out, ec);
  const bool has_manifest = exists && fs::exists(out / "manifest.json", ec);
  if (!empty && !options.resume) {
    throw InputError(out.string(), "--out",
                     has_manifest ? "already holds a batch; pass --resume to continue it, or choose another folder"
                                  : "folder exists and is not empty; choose another folder");
  }
  if (!empty && !has_manifest) {
    throw InputError(out.string(), "--resume", "folder is not empty but has no manifest.json: not a batch folder");
  }
  if (has_manifest) {
    const std::string diff = metrics::manifestMismatch(metrics::readManifest(out), manifest, false);
    if (!diff.empty()) {
      throw InputError((out / "manifest.json").string(), "--resume",
                       "this batch was started with a different definition or build; refusing to mix results (" +
                           diff + ", recorded vs now)");
    }
  } else {
    fs::create_directories(out, ec);
    if (ec) throw InputError(out.string(), "--out", "cannot create folder: " + ec.message());
    metrics::writeManifest(out, manifest);
  }

  // One batch process per folder: a second one would run the same episodes again.
  const std::string lock_file = (out / ".lock").string();
  const int lock_fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0) {
    throw InputError(out.string(), "--out", fmt::format("cannot create {}: {}", lock_file, std::strerror(errno)));
  }
  if (::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd);
    throw InputError(out.string(), "--out", "another singulate batch is running in this folder (it holds .lock)");
  }
  // Results are appended as episodes finish: a folder or results file that cannot be
  // written is refused now, not after the first episode's work.
  for (const fs::path& p : {out, out / "results.jsonl"}) {
    if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0) {
      ::close(lock_fd);
      throw InputError(p.string(), "--out", fmt::format("is not writable: {}", std::strerror(errno)));
    }
  }
  struct LockRelease {
    int fd;
    ~LockRelease() { ::close(fd); }
  } lock_release{lock_fd};

  // Episodes already recorded; a torn last line is cut off so appends start on a fresh line.
  const metrics::ResultsFile previous = metrics::readResultsFile(results);
  if (previous.truncated_last_line) {
    spdlog::warn("{}: last line was incomplete (interrupted write); dropping it, that episode runs again",
                 results.string());
    fs::resize_file(results, previous.valid_bytes, ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot truncate: {}", results.string(), ec.message()));
  }
  std::set<metrics::EpisodeKey> finished;
  for (const metrics::EpisodeResultLine& line : previous.lines) finished.insert(line.key);
  BatchOutcome outcome;
  if (options.retry_failed) {
    // The failed lines of this shard go, the rest stay byte for byte; the new file replaces
    // the old one in one rename, so an interruption leaves one or the other, never a mix.
    std::string kept;
    for (const metrics::EpisodeResultLine& line : previous.lines) {
      if (line.failed && line.key.episode % options.shard_count == options.shard_index) {
        finished.erase(line.key);
        ++outcome.retried;
        continue;
      }
      kept += metrics::toJson(line).dump() + "\n";
    }
    if (outcome.retried > 0) {
      const fs::path tmp = out / "results.jsonl.retry";
      {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f << kept;
        if (!f.flush()) throw InputError(tmp.string(), "--retry-failed", "cannot write");
      }
      fs::rename(tmp, results, ec);
      if (ec) throw InputError(results.string(), "--retry-failed", "cannot replace: " + ec.message());
      spdlog::info("{}: {} failed episode(s) dropped from {}; they run again", options.log_prefix, outcome.retried,
                   results.string());
    }
  }

  // The episodes of this shard, by index first so that strategies progress together (paired).
  std::vector<sim::ScenarioSpec> specs;
  for (const std::string& file : def.scenario_files) specs.push_back(sim::loadScenario(fs::absolute(file).string()));
  std::vector<Job> queue;
  for (int i = 0; i < def.episodes; ++i) {
    if (i % options.shard_count != options.shard_index) continue;
    for (std::size_t s = 0; s < specs.size(); ++s) {
      for (const std::string& strategy : def.strategies) {
        ++outcome.planned;
        Job job;
        job.key = {specs[s].name, strategy, i};
        if (finished.count(job.key)) {
          ++outcome.skipped;
          continue;
        }
        job.seed = deriveSeed(specs[s].seed, static_cast<std::uint64_t>(i));
        job.scenario_file = fs::absolute(def.scenario_files[s]).string();
        job.dir = metrics::episodeDir(out, job.key);
        queue.push_back(std::move(job));
      }
    }
  }
  spdlog::info("{}: {} episodes in this shard, {} already recorded, {} to run with {} job(s) -> {}",
               options.log_prefix, outcome.planned, outcome.skipped, queue.size(), options.jobs, out.string());

  // The worker loop: keep `jobs` workers busy, record each as it ends.
  InterruptGuard guard;
  BatchProgress progress(options.log_prefix, outcome.planned, outcome.skipped);
  std::vector<Worker> running;
  std::size_t next = 0;
  try {
    while ((next < queue.size() || !running.empty()) && !InterruptGuard::interrupted()) {
      while (next < queue.size() && static_cast<int>(running.size()) < options.jobs && !InterruptGuard::interrupted()) {
        Worker w;
        w.job = queue[next++];
        // An unrecorded episode's folder is left from an interrupted run: start it clean.
        fs::remove_all(w.job.dir, ec);
        fs::create_directories(w.job.dir, ec);
        if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", w.job.dir.string(), ec.message()));
        w.start = Clock::now();
        w.pid = spawnWorker(workerArgs(def, w.job), w.job.dir / "worker.log");
        running.push_back(std::move(w));
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        const auto it = std::find_if(running.begin(), running.end(), [&](const Worker& w) { return w.pid == pid; });
        if (it == running.end()) continue;  // not ours
        if (InterruptGuard::interrupted()) break;  // killed by the interrupt, perhaps: record nothing
        if (terminatedFromOutside(*it, status)) {
          spdlog::warn(
              "{}: the worker of {} got signal {} from outside the batch (a job scheduler stopping it, "
              "perhaps): stopping, nothing recorded for it; --resume runs it again",
              options.log_prefix, it->job.dir.string(), WTERMSIG(status));
          InterruptGuard::markInterrupted();
          break;
        }
        const metrics::EpisodeResultLine line = finishedLine(*it, status, def.time_limit_s);
        metrics::appendResultLine(results, line);
        ++(line.failed ? outcome.failed : outcome.done);
        running.erase(it);
        progress.finished(line);
        continue;
      }
      // Nobody finished: enforce the time limit, show progress, wait a little. The limit
      // counts the worker's CPU time, so whether an episode passes it hardly depends on
      // the machine's load or on --jobs (a wall-clock limit would make results depend on
      // both); a wall-clock backstop at 10x catches a worker that hangs without computing.
      if (def.time_limit_s > 0) {
        for (Worker& w : running) {
          if (w.timed_out || w.hung) continue;
          const double wall_s = std::chrono::duration<double>(Clock::now() - w.start).count();
          w.timed_out = cpuSeconds(w.pid) > def.time_limit_s;
          w.hung = !w.timed_out && wall_s > 10 * def.time_limit_s;
          if (w.timed_out || w.hung) ::kill(-w.pid, SIGKILL);
        }
      }
      progress.tick(static_cast<int>(running.size()));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (...) {
    killAll(&running);
    progress.end();
    throw;
  }
  outcome.interrupted = InterruptGuard::interrupted();
  killAll(&running);
  progress.end();
  return outcome;
}

}  // namespace singulate::cli
