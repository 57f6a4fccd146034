// `singulate slurm submit`: a batch on a Slurm cluster. Writes the job array and report
// scripts of tools/slurm/sbatch_scripts.h into OUT/slurm/ and submits them with sbatch:
// array task K runs shard K/N into OUT/shard-K (workers = its CPUs), and the report job
// (--dependency=afterok on the array) merges them into OUT/report. Slurm schedules,
// preempts and requeues; the batch's --resume makes a task that runs again lose and
// duplicate nothing. Submitting again into the same OUT continues the same batch.
#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"
#include "metrics/batch_results.h"
#include "tools/singulate/batch_manifest.h"
#include "tools/singulate/batch_options.h"
#include "tools/singulate/batch_runner.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/python_figures.h"
#include "tools/slurm/sbatch_scripts.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct SlurmSubmitOptions {
  BatchDefinition def;
  slurm::SlurmJobOptions job;
  bool no_requeue = false;
  std::string out;
  std::string binary;  ///< empty: this executable
  std::string sbatch = "sbatch";
  bool dry_run = false;
  bool force = false;
};

/// The definition with absolute paths: the tasks run in another working directory.
BatchDefinition absolutePaths(BatchDefinition def) {
  for (std::string& f : def.scenario_files) f = fs::absolute(f).lexically_normal().string();
  if (!def.config_file.empty()) def.config_file = fs::absolute(def.config_file).lexically_normal().string();
  return def;
}

/// The definition as `singulate batch` words.
std::vector<std::string> definitionArgs(const BatchDefinition& def) {
  std::vector<std::string> a = {"--scenarios"};
  a.insert(a.end(), def.scenario_files.begin(), def.scenario_files.end());
  a.push_back("--strategies");
  a.insert(a.end(), def.strategies.begin(), def.strategies.end());
  a.insert(a.end(), {"--episodes", std::to_string(def.episodes)});
  if (!def.config_file.empty()) a.insert(a.end(), {"--config", def.config_file});
  for (const std::string& o : def.overrides) a.insert(a.end(), {"--set", o});
  a.insert(a.end(), {"--time-limit", fmt::format("{}", def.time_limit_s)});
  return a;
}

/// Refuses an OUT that holds shards of another batch or of another split of this one:
/// their tasks would refuse to resume, one by one, on the cluster.
/// With `compare_build` false (the tasks run another binary than this one), the build is
/// left to the tasks' own resume check.
void checkExistingShards(const fs::path& out, const ordered_json& manifest, int tasks, bool compare_build) {
  if (!fs::is_directory(out)) return;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("shard-", 0) != 0 || !fs::exists(e.path() / "manifest.json")) continue;
    ordered_json expected = manifest;
    expected["shard"]["index"] = -1;
    try {
      expected["shard"]["index"] = std::stoi(name.substr(6));
    } catch (const std::exception&) {
    }
    const ordered_json existing = metrics::readManifest(e.path());
    if (!compare_build) expected["build"] = existing["build"];
    const std::string diff = metrics::manifestMismatch(existing, expected, false);
    if (!diff.empty())
      throw InputError((e.path() / "manifest.json").string(), "",
                       fmt::format("{} holds a shard of another batch or split than this submission ({} tasks): "
                                   "{}; use another --out",
                                   out.string(), tasks, diff));
  }
}

/// Refuses to replace a script with other content (perhaps edited by hand) without --force.
void checkReplaceable(const fs::path& file, const std::string& text, bool force) {
  if (fs::exists(file) && readFileOrEmpty(file) != text && !force)
    throw InputError(file.string(), "",
                     "exists with other content (another submission's options, or edited by hand); "
                     "--force replaces it");
}

void writeScript(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

/// `sbatch --parsable ARGS` and its job id. A refusal (an unknown partition or account,
/// a time above the partition's limit) is bad input: InputError naming the script and
/// carrying sbatch's words, plus `context` (what was submitted before it).
std::string submit(const std::string& sbatch, const std::string& args, const fs::path& script,
                   const std::string& context = "") {
  const std::string command = shellQuote(sbatch) + " --parsable " + args;
  const CapturedCommand r = runShellCaptured(command);
  const std::string id = slurm::parsableJobId(r.output);
  if (r.exit_code != 0 || id.empty())
    throw InputError(script.string(), "sbatch",
                     fmt::format("refused the job (exit {}): {}; command: {}{}", r.exit_code,
                                 r.output.empty() ? "no output" : r.output.substr(0, 2000), command, context));
  return id;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%FT%TZ", &tm);
  return text.data();
}

int slurmSubmitCommand(SlurmSubmitOptions o) {
  o.job.requeue = !o.no_requeue;
  const fs::path out = fs::absolute(o.out).lexically_normal();
  slurm::checkJobOptions(o.job, out);
  const BatchDefinition def = absolutePaths(o.def);
  if (o.job.tasks > def.episodes)
    throw InputError("<cli>", "--tasks",
                     fmt::format("{} tasks for {} episode indices: shards {}..{} would have no episode", o.job.tasks,
                                 def.episodes, def.episodes, o.job.tasks - 1));
  // The definition is checked here, before anything is submitted (scenarios, strategies, --set).
  const ordered_json manifest = makeManifest(def, 0, o.job.tasks);
  fs::path binary = o.binary.empty() ? fs::read_symlink("/proc/self/exe") : fs::absolute(o.binary);
  if (!fs::is_regular_file(binary) || ::access(binary.c_str(), X_OK) != 0)
    throw InputError("<cli>", "--binary", fmt::format("'{}' is not an executable file", binary.string()));
  std::error_code ec;
  checkExistingShards(out, manifest, o.job.tasks, fs::equivalent(binary, "/proc/self/exe", ec));

  const fs::path slurm_dir = out / "slurm";
  fs::create_directories(slurm_dir / "logs");
  const fs::path array_file = slurm_dir / "array.sbatch";
  const fs::path report_file = slurm_dir / "report.sbatch";
  const std::string array_script = slurm::arrayScript(binary, definitionArgs(def), out, o.job);
  const std::string report_script = slurm::reportScript(binary, out, o.job);
  checkReplaceable(array_file, array_script, o.force);
  checkReplaceable(report_file, report_script, o.force);
  writeScript(array_file, array_script);
  writeScript(report_file, report_script);

  const std::string array_args = shellQuote(array_file.string());
  const auto report_args = [&](const std::string& id) {
    return fmt::format("--dependency=afterok:{} --kill-on-invalid-dep=yes {}", id, shellQuote(report_file.string()));
  };
  if (o.dry_run) {
    fmt::print("dry run: scripts written, nothing submitted. Submit with:\n  id=$({} --parsable {})\n  {} {}\n",
               o.sbatch, array_args, o.sbatch, report_args("$id"));
    return 0;
  }
  const std::string array_id = submit(o.sbatch, array_args, array_file);
  const std::string report_id =
      submit(o.sbatch, report_args(array_id), report_file,
             fmt::format(". The job array {} is submitted and runs: cancel it (scancel {}) or submit the report by "
                         "hand once the problem is fixed",
                         array_id, array_id));
  ordered_json record = {
      {"array_job", array_id}, {"report_job", report_id}, {"tasks", o.job.tasks}, {"submitted_utc", utcNow()}};
  std::ofstream(slurm_dir / "submissions.jsonl", std::ios::app) << record.dump() << "\n";
  fmt::print(
      "submitted job array {} ({} task(s), shards {}/shard-K) and report job {} (after all tasks succeed)\n"
      "progress:  squeue -j {},{}   and   wc -l {}/shard-*/results.jsonl\n"
      "logs:      {}/logs/\n"
      "report:    {}/report/report.md\n",
      array_id, o.job.tasks, out.string(), report_id, array_id, report_id, out.string(), slurm_dir.string(),
      out.string());
  return 0;
}

}  // namespace

void addSlurmCommands(CLI::App& app, Run* run) {
  CLI::App* slurm = app.add_subcommand("slurm", "Run a batch on a Slurm cluster");
  slurm->require_subcommand(1);
  auto o = std::make_shared<SlurmSubmitOptions>();
  CLI::App* cmd = slurm->add_subcommand(
      "submit", "Submit a batch as a Slurm job array (one shard per task) and a report job that merges the shards");
  addBatchDefinitionOptions(cmd, &o->def, "episodes per (scenario, strategy); seeds from (scenario seed, index)");
  cmd->add_option("--out", o->out, "batch folder on shared storage: shard-K/ per task, slurm/, report/")
      ->required()
      ->check(nonEmptyPath());
  cmd->add_option("--tasks", o->job.tasks, "array tasks = shards of the batch, 1..10000 (default 1)");
  cmd->add_option("--cpus-per-task", o->job.cpus_per_task, "CPUs per task = its workers, 1..256 (default 1)");
  cmd->add_option("--partition", o->job.partition, "Slurm partition(s) (default: the cluster's)");
  cmd->add_option("--time", o->job.time_limit, "time limit per task, e.g. 2:00:00 or 1-00 (default: the partition's)");
  cmd->add_option("--mem", o->job.memory, "memory per task, e.g. 8G (default: the cluster's)");
  cmd->add_option("--max-running", o->job.max_running, "array throttle: at most M tasks at once, 0: no limit");
  cmd->add_flag("--no-requeue", o->no_requeue, "do not requeue a preempted task (default: --requeue)");
  cmd->add_option("--job-name", o->job.job_name, "job name prefix (default singulate)");
  cmd->add_option("--sbatch-arg", o->job.extra_sbatch_args,
                  "another sbatch option for both jobs, e.g. --sbatch-arg=--account=lab (repeatable)");
  cmd->add_option("--binary", o->binary, "singulate executable as the tasks see it (default: this one)");
  cmd->add_option("--sbatch", o->sbatch, "sbatch command (default: sbatch on the PATH)");
  cmd->add_flag("--dry-run", o->dry_run, "write OUT/slurm/*.sbatch and print the sbatch commands; submit nothing");
  cmd->add_flag("--force", o->force, "replace OUT/slurm/*.sbatch scripts that differ from this submission's");
  cmd->callback([run, o] { *run = [o] { return slurmSubmitCommand(*o); }; });
}

}  // namespace singulate::cli
