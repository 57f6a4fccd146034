#pragma once
// The two sbatch scripts of a batch run on a Slurm cluster, as text: a job array whose
// task K runs shard K/N of the batch (`singulate batch ... --shard K/N --resume`) into
// OUT/shard-K, and a report job that merges the shards into OUT/report. Written into
// OUT/slurm/ by `singulate slurm submit`, so that what ran can be read, and one task can
// be submitted again by hand (`sbatch --array=K OUT/slurm/array.sbatch`).
//
// Every task runs with --resume: a task that is preempted, cancelled or fails and then
// runs again (requeued, resubmitted) continues its shard from the episodes it recorded.
// Nothing here schedules: Slurm does.

#include <filesystem>
#include <string>
#include <vector>

namespace singulate::slurm {

/// The job options users of a cluster expect. Strings are passed to sbatch as given
/// (after the checks of checkJobOptions); empty strings leave the cluster's default.
struct SlurmJobOptions {
  int tasks = 1;                       ///< array tasks = shards of the batch, [1, 10000]
  int cpus_per_task = 1;               ///< CPUs of each task = its `--jobs` workers, [1, 256]
  std::string partition;               ///< --partition, e.g. "cpu" or "cpu,preemptible"
  std::string time_limit;              ///< --time of each task, Slurm's format, e.g. "2:00:00" or "1-00"
  std::string memory;                  ///< --mem of each task, e.g. "8G"
  int max_running = 0;                 ///< array throttle (%M): at most this many tasks at once; 0: no limit
  bool requeue = true;                 ///< --requeue: a preempted task goes back to the queue (else --no-requeue)
  std::string job_name = "singulate";  ///< jobs are "<name>-batch" and "<name>-report"
  /// Further sbatch options, each one "--option" or "--option=value" (e.g. "--account=lab").
  std::vector<std::string> extra_sbatch_args;
};

/// Throws InputError naming the flag (--tasks, --cpus-per-task, --partition, --time,
/// --mem, --max-running, --job-name, --sbatch-arg) when an option is out of range or
/// could not be a Slurm value, and names --out when `out` cannot appear in an #SBATCH
/// line (whitespace, quotes, '%', '#', '\\').
void checkJobOptions(const SlurmJobOptions& options, const std::filesystem::path& out);

/// OUT/shard-K.
std::filesystem::path shardDir(const std::filesystem::path& out, int shard);

/// The job array script. `binary` is the singulate executable as the tasks see it (on
/// shared storage); `definition_args` the batch definition as `singulate batch` words
/// (--scenarios ..., --strategies ..., --episodes N, ...), shell-quoted here.
std::string arrayScript(const std::filesystem::path& binary, const std::vector<std::string>& definition_args,
                        const std::filesystem::path& out, const SlurmJobOptions& options);

/// The report job's script: `singulate report OUT/shard-0 ... OUT/shard-(N-1) --out
/// OUT/report --force`. It runs after the array with --dependency=afterok.
std::string reportScript(const std::filesystem::path& binary, const std::filesystem::path& out,
                         const SlurmJobOptions& options);

/// The job id in `sbatch --parsable` output ("1234" or "1234;cluster"), or "" when
/// the output holds none.
std::string parsableJobId(const std::string& sbatch_output);

}  // namespace singulate::slurm
