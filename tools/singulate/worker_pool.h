#pragma once
// Worker processes of a batch: one `singulate run` per episode, forked and exec'ed, with its
// output in the episode folder's worker.log; their CPU time, how they ended, and the result
// line that records it. See batch_runner.h for why each episode runs in its own process.

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "metrics/batch_results.h"

namespace singulate::cli {

/// One episode to run.
struct Job {
  metrics::EpisodeKey key;
  std::uint64_t seed = 0;
  std::string scenario_file;  ///< absolute
  std::filesystem::path dir;  ///< episode folder
};

/// A running worker.
struct Worker {
  Job job;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  bool timed_out = false;  ///< killed for using more CPU time than the limit
  bool hung = false;       ///< killed for taking 10x the limit in wall-clock time
};

/// SIGINT and SIGTERM set interrupted() for the lifetime of the object (the handlers before
/// it are restored after).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  /// A SIGINT or SIGTERM arrived (or markInterrupted was called) since the guard was made.
  static bool interrupted();
  static void markInterrupted();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Starts a worker process running this binary (/proc/self/exe) with `args` (args[0] is its
/// name); its stdout and stderr go to `log`. It runs in its own process group and dies with
/// the parent.
pid_t spawnWorker(const std::vector<std::string>& args, const std::filesystem::path& log);

/// CPU time (user + system) a running process has used, seconds; -1 if unknown.
double cpuSeconds(pid_t pid);

/// The last "error: ..." style line main() prints before a non-zero exit.
std::string failureFromLog(const std::filesystem::path& log);

/// Whether a worker was stopped by SIGTERM or SIGINT, which the batch never sends (it
/// kills with SIGKILL). A job scheduler that preempts or cancels a job signals every
/// process of it at once, so a worker can die before the batch sees its own signal: that
/// episode was interrupted, not failed, and must run again on --resume.
bool terminatedFromOutside(const Worker& w, int status);

/// The result line of a worker that ended with wait status `status`.
metrics::EpisodeResultLine finishedLine(const Worker& w, int status, double time_limit_s);

/// Removes the worker processes (their whole groups) and reaps them.
void killAll(std::vector<Worker>* running);

}  // namespace singulate::cli
