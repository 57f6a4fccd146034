#pragma once
// Monte Carlo batches: every (scenario, strategy, episode index) of a
// batch definition, run in worker processes, recorded in a batch folder as
// described in src/metrics/batch_results.h (and README.md, "Batches and sweeps").
//
// Design: the parent process never runs an episode. It forks one worker per
// episode that execs this same binary (/proc/self/exe) as
//   singulate run --scenario F --strategy S --seed X [--config C] [--set k=v ...]
//                 --quiet --out OUT/episodes/<scenario>/<strategy>/<NNNN> --force
// with stdout and stderr in that folder's worker.log. So:
//  - a crash (signal), a blow-up (exit 3) or any exception stays in the worker and
//    is recorded as a failed episode with its reason; the batch goes on;
//  - the time limit (on the worker's CPU time) is enforced by killing the worker (SIGKILL);
//  - every episode starts from a fresh process, so its result cannot depend on which
//    worker ran it or in what order (no process-wide caches carried over);
//  - only the parent appends to results.jsonl (one write + fsync per line), so a
//    kill -9 can leave at most a partial last line, which readers ignore.
// Workers die with the parent (PR_SET_PDEATHSIG) and run in their own process
// group, so Ctrl-C reaches only the parent, which then kills them and records
// nothing for the episodes it interrupted (they run again on --resume).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace singulate::cli {

/// What the batch is; stored in manifest.json "batch". --resume refuses a different one.
struct BatchDefinition {
  std::vector<std::string> scenario_files;  ///< scenario YAML files (names must differ)
  std::vector<std::string> strategies;      ///< subset of decision::strategyNames(), no duplicates
  int episodes = 1;                         ///< episode indices 0..episodes-1, >= 1
  std::string config_file;                  ///< interaction config YAML, empty: defaults
  std::vector<std::string> overrides;       ///< "dotted.key=value"; "strategy" is not allowed
  /// Per-episode limit on the worker's CPU time (user + system), seconds; 0: none. CPU
  /// rather than wall-clock time so that a loaded machine or more --jobs do not turn done
  /// episodes into failed ones; a worker also gets killed after 10x this in wall-clock time.
  double time_limit_s = 1800.0;
};

/// How to run it (not part of the definition).
struct BatchRunOptions {
  std::filesystem::path out;  ///< batch folder
  int jobs = 1;               ///< concurrent workers, >= 1
  bool resume = false;        ///< continue the batch in `out` (or start it if `out` is empty/missing)
  /// With resume: drop the recorded failed episodes of this shard from results.jsonl and run
  /// them again, so that each episode keeps one line (its latest outcome).
  bool retry_failed = false;
  int shard_index = 0;        ///< run only episode indices == shard_index (mod shard_count)
  int shard_count = 1;
  std::string log_prefix = "batch";  ///< prefix of progress lines (sweep names the value)
};

/// What happened in this invocation.
struct BatchOutcome {
  int planned = 0;    ///< episodes of this shard
  int skipped = 0;    ///< already in results.jsonl (resume)
  int retried = 0;    ///< failed episodes dropped from results.jsonl to run again (retry_failed)
  int done = 0;       ///< finished now with status done
  int failed = 0;     ///< finished now with status failed
  bool interrupted = false;  ///< SIGINT/SIGTERM: stopped early, unfinished episodes not recorded
};

/// Number of online cores (at least 1): the default of --jobs.
int defaultJobs();

/// Parses "K/N" (0 <= K < N). Throws InputError naming `flag`.
void parseShard(const std::string& text, const std::string& flag, int* index, int* count);

/// Runs (or resumes) the batch. Throws InputError for a bad definition, a non-empty
/// `out` without resume, or a resume whose manifest differs (message names the field).
BatchOutcome runBatch(const BatchDefinition& def, const BatchRunOptions& options);

}  // namespace singulate::cli
