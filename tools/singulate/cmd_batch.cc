// `singulate batch`: Monte Carlo batches of episodes in parallel worker
// processes, resumable, shardable; see tools/singulate/batch_runner.h for the design
// and src/metrics/batch_results.h for the folder it writes.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>

#include "common/error.h"
#include "tools/singulate/batch_options.h"
#include "tools/singulate/batch_runner.h"
#include "tools/singulate/commands.h"

namespace singulate::cli {
namespace {

struct BatchCommandOptions {
  BatchDefinition def;
  std::string out;
  std::optional<int> jobs;  ///< default: defaultJobs()
  bool resume = false;
  bool retry_failed = false;
  std::string shard = "0/1";
};

int runBatchCommand(const BatchCommandOptions& o) {
  BatchRunOptions run;
  run.out = o.out;
  run.jobs = o.jobs.value_or(defaultJobs());
  run.resume = o.resume;
  run.retry_failed = o.retry_failed;
  parseShard(o.shard, "--shard", &run.shard_index, &run.shard_count);
  const BatchOutcome r = runBatch(o.def, run);
  fmt::print(
      "batch {}: {} episodes in shard {}/{}: {} recorded before, {} failed retried, {} done and {} failed now{}\n",
      o.out, r.planned, run.shard_index, run.shard_count, r.skipped, r.retried, r.done, r.failed,
      r.interrupted ? " (interrupted: run again with --resume)" : "");
  std::fflush(stdout);
  // Failed episodes are results (recorded with their reason), not a failure of the batch.
  return r.interrupted ? 130 : 0;
}

}  // namespace

void addBatchCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<BatchCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run every (scenario, strategy, episode) in parallel worker processes into a resumable batch folder");
  addBatchDefinitionOptions(cmd, &o->def, "episodes per (scenario, strategy); seeds from (scenario seed, index)");
  cmd->add_option("--jobs,-j", o->jobs, "worker processes (default: number of cores)");
  cmd->add_option("--out", o->out, "batch folder: manifest.json, results.jsonl, episodes/")
      ->required()
      ->check(nonEmptyPath());
  cmd->add_flag("--resume", o->resume,
                "continue the batch in --out: skip recorded episodes, run the rest (refused if the batch "
                "definition or build differ)");
  cmd->add_flag("--retry-failed", o->retry_failed,
                "with --resume: run the recorded failed episodes again (their lines are replaced, one per episode)")
      ->needs("--resume");
  cmd->add_option("--shard", o->shard, "K/N: run only episode indices equal to K modulo N (default 0/1)");
  cmd->callback([run, o] { *run = [o] { return runBatchCommand(*o); }; });
}

}  // namespace singulate::cli
