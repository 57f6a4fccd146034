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
#include "tools/singulate/run_provenance.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

/// Versions of the libraries this binary was compiled against (from their headers).
ordered_json dependencyVersions() {
  ordered_json d;
  d["bullet"] = fmt::format("{}.{}", BT_BULLET_VERSION / 100, BT_BULLET_VERSION % 100);
  d["pcl"] = PCL_VERSION_PRETTY;
  d["opencv"] = CV_VERSION;
  d["eigen"] = fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  d["nlohmann_json"] = fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                   NLOHMANN_JSON_VERSION_PATCH);
  d["fmt"] = fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  d["spdlog"] = fmt::format("{}.{}.{}", SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH);
  d["cli11"] = CLI11_VERSION;
  return d;
}

/// One episode to run.
struct Job {
  metrics::EpisodeKey key;
  std::uint64_t seed = 0;
  std::string scenario_file;  ///< absolute
  fs::path dir;               ///< episode folder
};

/// A running worker.
struct Worker {
  Job job;
  pid_t pid = -1;
  Clock::time_point start;
  bool timed_out = false;  ///< killed for using more CPU time than the limit
  bool hung = false;       ///< killed for taking 10x the limit in wall-clock time
};

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

/// Installs SIGINT/SIGTERM handlers for the lifetime of the object.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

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

/// Starts a worker process for `job`; its output goes to job.dir/worker.log.
pid_t spawnWorker(const BatchDefinition& def, const Job& job) {
  // Everything the child needs is prepared before fork (no allocation after it).
  const std::vector<std::string> args = workerArgs(def, job);
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  const std::string log = (job.dir / "worker.log").string();
  const pid_t parent = ::getpid();

  // SIGINT and SIGTERM wait until the child has its default handlers back: one that came
  // between fork and exec would otherwise run the parent's handler in the child and be lost.
  sigset_t interrupts, before;
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &interrupts, &before);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  }
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    // Child: own process group (Ctrl-C goes to the parent only), die with the parent.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (fd < 0 || null_fd < 0) ::_exit(126);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so a kill right after fork finds the group
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  return pid;
}

/// CPU time (user + system) a running process has used, seconds; -1 if unknown.
double cpuSeconds(pid_t pid) {
  std::istringstream in(readFileOrEmpty(fmt::format("/proc/{}/stat", pid)));
  std::string text = in.str();
  const std::size_t paren = text.rfind(')');
  if (paren == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(paren + 1));
  std::string field;
  double utime = 0, stime = 0;
  // Fields after "(comm)": state (3), ppid (4), ... utime (14), stime (15).
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// The last "error: ..." style line main() prints before a non-zero exit.
std::string failureFromLog(const fs::path& log) {
  std::istringstream in(readFileOrEmpty(log));
  std::string line, found;
  while (std::getline(in, line)) {
    for (const char* prefix : {"error: ", "simulation error: ", "internal error: "}) {
      if (line.rfind(prefix, 0) == 0) found = line;
    }
  }
  return found;
}

/// Whether a worker was stopped by SIGTERM or SIGINT, which the batch never sends (it
/// kills with SIGKILL). A job scheduler that preempts or cancels a job signals every
/// process of it at once, so a worker can die before the batch sees its own signal: that
/// episode was interrupted, not failed, and must run again on --resume.
bool terminatedFromOutside(const Worker& w, int status) {
  if (w.timed_out || w.hung || !WIFSIGNALED(status)) return false;
  return WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT;
}

/// The result line of a worker that ended with wait status `status`.
metrics::EpisodeResultLine finishedLine(const Worker& w, int status, double time_limit_s) {
  metrics::EpisodeResultLine r;
  r.key = w.job.key;
  r.seed = w.job.seed;
  r.wall_s = std::chrono::duration<double>(Clock::now() - w.start).count();
  auto fail = [&](std::string reason) {
    r.failed = true;
    r.failure = std::move(reason);
    r.summary = nullptr;
  };
  const fs::path log = w.job.dir / "worker.log";
  if (w.timed_out) {
    fail(fmt::format("time limit {} s exceeded (CPU time of the episode)", time_limit_s));
  } else if (w.hung) {
    fail(fmt::format("hung: no end after {} s of wall-clock time (10x the CPU time limit)", 10 * time_limit_s));
  } else if (WIFSIGNALED(status)) {
    fail(fmt::format("exit signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status))));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    const std::string reason = failureFromLog(log);
    fail(reason.empty() ? fmt::format("exit code {} (see {})", WEXITSTATUS(status), log.string())
                        : fmt::format("exit code {}: {}", WEXITSTATUS(status), reason));
  } else {
    const std::string text = readFileOrEmpty(w.job.dir / "summary.json");
    r.summary = ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (text.empty() || r.summary.is_discarded() || !r.summary.is_object()) {
      fail("worker exited 0 without a valid summary.json");
    }
  }
  return r;
}

/// "1 h 02 min", "3 min 05 s", "12 s".
std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{} h {:02d} min", t / 3600, static_cast<int>(t % 3600 / 60));
  if (t >= 60) return fmt::format("{} min {:02d} s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{} s", t);
}

/// Progress: a redrawn line on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::string prefix, int total, int skipped)
      : prefix_(std::move(prefix)), total_(total), skipped_(skipped), tty_(::isatty(STDERR_FILENO) == 1),
        start_(Clock::now()), last_print_(start_) {}

  void finished(const metrics::EpisodeResultLine& line) {
    ++(line.failed ? failed_ : done_);
    if (tty_) {
      draw();
    } else {
      // One line per finished episode (episodes take seconds to minutes).
      std::fprintf(stderr, "[%s] %s/%s/%04d %s in %.1f s%s%s | %s\n", prefix_.c_str(), line.key.scenario.c_str(),
                   line.key.strategy.c_str(), line.key.episode, line.failed ? "FAILED" : "done", line.wall_s,
                   line.failed ? ": " : "", line.failed ? line.failure.c_str() : "", status().c_str());
      last_print_ = Clock::now();
    }
  }
  /// Called often: redraws the bar twice a second, or a plain line every ~10 s.
  void tick(int running) {
    running_ = running;
    const auto now = Clock::now();
    if (tty_ && now - last_print_ > std::chrono::milliseconds(500)) {
      draw();
    } else if (!tty_ && now - last_print_ > std::chrono::seconds(10)) {
      std::fprintf(stderr, "[%s] %d running | %s\n", prefix_.c_str(), running, status().c_str());
      last_print_ = now;
    }
  }
  void end() {
    if (tty_ && drawn_) std::fputc('\n', stderr);
  }

 private:
  std::string status() const {
    const int finished = done_ + failed_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate_per_h = elapsed > 0 ? 3600.0 * finished / elapsed : 0.0;
    const int left = total_ - skipped_ - finished;
    const std::string eta = finished > 0 ? duration(left * elapsed / finished) : "?";
    return fmt::format("{}/{} finished ({} failed{}), {:.1f} episodes/h, ETA {}", skipped_ + finished, total_, failed_,
                       skipped_ > 0 ? fmt::format(", {} from before", skipped_) : "", rate_per_h, eta);
  }
  void draw() {
    const int finished = skipped_ + done_ + failed_;
    const int width = 24;
    const int filled = total_ > 0 ? width * finished / total_ : width;
    const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K[%s] [%s] %s | %d running, %s elapsed", prefix_.c_str(), bar.c_str(),
                 status().c_str(), running_, duration(elapsed).c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_print_ = Clock::now();
  }

  std::string prefix_;
  int total_, skipped_;
  bool tty_;
  Clock::time_point start_, last_print_;
  int done_ = 0, failed_ = 0;
  int running_ = 0;
  bool drawn_ = false;
};

/// Removes the worker processes (their whole groups) and reaps them.
void killAll(std::vector<Worker>* running) {
  for (const Worker& w : *running) ::kill(-w.pid, SIGKILL);
  for (const Worker& w : *running) {
    int status = 0;
    ::waitpid(w.pid, &status, 0);
  }
  running->clear();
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

ordered_json makeManifest(const BatchDefinition& def, int shard_index, int shard_count) {
  Problems problems;
  problems.check(!def.scenario_files.empty(), "<cli>", "--scenarios", "at least one scenario file is needed");
  problems.check(!def.strategies.empty(), "<cli>", "--strategies", "at least one strategy is needed");
  problems.checkRange(def.episodes, 1, 100000, "<cli>", "--episodes");
  problems.check(def.time_limit_s >= 0 && def.time_limit_s <= 86400, "<cli>", "--time-limit",
                 fmt::format("must be in [0, 86400] s (0: no limit), got {}", def.time_limit_s));
  const auto& names = decision::strategyNames();
  std::set<std::string> seen_strategies;
  for (const std::string& s : def.strategies) {
    problems.check(std::find(names.begin(), names.end(), s) != names.end(), "<cli>", "--strategies",
                   fmt::format("unknown strategy '{}' (grasp-only, fixed, adaptive)", s));
    problems.check(seen_strategies.insert(s).second, "<cli>", "--strategies", fmt::format("'{}' given twice", s));
  }
  for (const std::string& o : def.overrides) {
    const std::string key = o.substr(0, o.find('='));
    problems.check(key != "strategy", "<cli>", "--set",
                   "'" + o + "': the strategy is chosen with --strategies, not --set");
  }
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    problems.add("<cli>", "--shard", fmt::format("{}/{} is not K/N with 0 <= K < N", shard_index, shard_count));
  }
  problems.throwIfAny();

  // Scenarios: loaded (validated) here, recorded by portable path and text hash.
  ordered_json scenarios = ordered_json::array();
  std::set<std::string> scenario_names;
  for (const std::string& file : def.scenario_files) {
    const sim::ScenarioSpec spec = sim::loadScenario(fs::absolute(file).string());
    if (!scenario_names.insert(spec.name).second) {
      throw InputError(file, "name", fmt::format("scenario name '{}' appears twice in --scenarios", spec.name));
    }
    scenarios.push_back({{"name", spec.name},
                         {"file", sim::portableScenarioFile(spec)},
                         {"hash", hashHex(readFileOrEmpty(file))},
                         {"seed", spec.seed}});
  }

  // The resolved config of each strategy (bad --config/--set fail here, before any episode).
  ordered_json config_hashes = ordered_json::object();
  ordered_json model_hashes = ordered_json::object();
  for (const std::string& s : def.strategies) {
    std::vector<std::string> overrides = {"strategy=" + s};
    overrides.insert(overrides.end(), def.overrides.begin(), def.overrides.end());
    const decision::InteractionConfig config = decision::loadInteractionConfig(def.config_file, overrides);
    config_hashes[s] = decision::configHash(config);
    const fs::path model = decision::likelihoodModelPath(config);
    if (!fs::exists(model)) throw InputError(model.string(), "likelihood_model", "file does not exist");
    model_hashes[s] = hashHex(readFileOrEmpty(model));
  }

  ordered_json m;
  m["format"] = metrics::kBatchFormat;
  m["batch"] = {{"scenarios", scenarios},
                {"strategies", def.strategies},
                {"episodes", def.episodes},
                {"config_file", def.config_file},
                {"overrides", def.overrides},
                {"config_hashes", config_hashes},
                {"likelihood_model_hashes", model_hashes},
                {"time_limit_s", def.time_limit_s},
                {"seed_rule", "deriveSeed(scenario seed, episode index)"}};
  m["shard"] = {{"index", shard_index}, {"count", shard_count}};
  m["build"] = {{"software_version", sim::softwareVersion()},
                {"git_commit", SINGULATE_GIT_COMMIT},
                {"executable_hash", executableHash()},  // --resume refuses to mix builds
                {"dependencies", dependencyVersions()}};
  return m;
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
  Progress progress(options.log_prefix, outcome.planned, outcome.skipped);
  std::vector<Worker> running;
  std::size_t next = 0;
  try {
    while ((next < queue.size() || !running.empty()) && !g_interrupted) {
      while (next < queue.size() && static_cast<int>(running.size()) < options.jobs && !g_interrupted) {
        Worker w;
        w.job = queue[next++];
        // An unrecorded episode's folder is left from an interrupted run: start it clean.
        fs::remove_all(w.job.dir, ec);
        fs::create_directories(w.job.dir, ec);
        if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", w.job.dir.string(), ec.message()));
        w.start = Clock::now();
        w.pid = spawnWorker(def, w.job);
        running.push_back(std::move(w));
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        const auto it = std::find_if(running.begin(), running.end(), [&](const Worker& w) { return w.pid == pid; });
        if (it == running.end()) continue;  // not ours
        if (g_interrupted) break;           // killed by the interrupt, perhaps: record nothing
        if (terminatedFromOutside(*it, status)) {
          spdlog::warn(
              "{}: the worker of {} got signal {} from outside the batch (a job scheduler stopping it, "
              "perhaps): stopping, nothing recorded for it; --resume runs it again",
              options.log_prefix, it->job.dir.string(), WTERMSIG(status));
          g_interrupted = 1;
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
  outcome.interrupted = g_interrupted != 0;
  killAll(&running);
  progress.end();
  return outcome;
}

}  // namespace singulate::cli
