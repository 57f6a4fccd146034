#include "tools/slurm/sbatch_scripts.h"

#include <fmt/format.h>

#include <regex>

#include "common/error.h"
#include "tools/singulate/python_figures.h"

namespace singulate::slurm {
namespace {

namespace fs = std::filesystem;
using cli::shellQuote;

/// The #SBATCH lines both jobs share (partition, time, memory, extra options).
std::string commonDirectives(const SlurmJobOptions& o) {
  std::string s;
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  for (const std::string& a : o.extra_sbatch_args) s += fmt::format("#SBATCH {}\n", a);
  return s;
}

}  // namespace

void checkJobOptions(const SlurmJobOptions& o, const fs::path& out) {
  Problems problems;
  problems.checkRange(o.tasks, 1, 10000, "<cli>", "--tasks");
  problems.checkRange(o.cpus_per_task, 1, 256, "<cli>", "--cpus-per-task");
  problems.checkRange(o.max_running, 0, 10000, "<cli>", "--max-running");
  // Slurm's own formats, checked here so that a typo fails before anything is submitted.
  static const std::regex partition(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
  static const std::regex time(R"((\d+-\d+(:\d+(:\d+)?)?)|(\d+(:\d+(:\d+)?)?)|UNLIMITED|INFINITE)");
  static const std::regex memory(R"(\d+[KMGT]?)");
  static const std::regex name(R"([A-Za-z0-9_.-]+)");
  static const std::regex extra(R"(--[A-Za-z][A-Za-z0-9-]*(=[^\s'"\\#]+)?)");
  problems.check(o.partition.empty() || std::regex_match(o.partition, partition), "<cli>", "--partition",
                 fmt::format("'{}' is not a partition name or comma-separated list of them", o.partition));
  problems.check(
      o.time_limit.empty() || std::regex_match(o.time_limit, time), "<cli>", "--time",
      fmt::format("'{}' is not a Slurm time (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS)", o.time_limit));
  problems.check(o.memory.empty() || std::regex_match(o.memory, memory), "<cli>", "--mem",
                 fmt::format("'{}' is not a Slurm memory size (a number with an optional K, M, G or T)", o.memory));
  problems.check(std::regex_match(o.job_name, name), "<cli>", "--job-name",
                 fmt::format("'{}' must be letters, digits, '_', '.' or '-'", o.job_name));
  for (const std::string& a : o.extra_sbatch_args)
    problems.check(std::regex_match(a, extra), "<cli>", "--sbatch-arg",
                   fmt::format("'{}' is not one sbatch option --name or --name=value (no spaces, quotes or '#')", a));
  const std::string text = out.string();
  problems.check(
      text.find_first_of(" \t\n\r'\"%\\#") == std::string::npos, "<cli>", "--out",
      fmt::format("'{}': Slurm's #SBATCH --output lines cannot hold whitespace, quotes, '%', '#' or '\\'", text));
  problems.throwIfAny();
}

fs::path shardDir(const fs::path& out, int shard) { return out / fmt::format("shard-{}", shard); }

std::string arrayScript(const fs::path& binary, const std::vector<std::string>& definition_args, const fs::path& out,
                        const SlurmJobOptions& o) {
  std::string words;
  for (const std::string& a : definition_args) {
    words += ' ';
    words += shellQuote(a);
  }
  const std::string throttle = o.max_running > 0 ? fmt::format("%{}", o.max_running) : "";
  std::string s = "#!/bin/bash\n";
  s += "# A Singulate batch as a Slurm job array, written by `singulate slurm submit`.\n";
  s += fmt::format("# Task K runs shard K/{} of the batch into {}/shard-K with --resume: a task that\n", o.tasks,
                   out.string());
  s += "# is preempted or cancelled and runs again (scontrol requeue JOBID_K, or\n";
  s += "# sbatch --array=K this file) continues from the episodes its shard has recorded.\n";
  s += fmt::format("#SBATCH --job-name={}-batch\n", o.job_name);
  s += fmt::format("#SBATCH --array=0-{}{}\n", o.tasks - 1, throttle);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  if (!o.memory.empty()) s += fmt::format("#SBATCH --mem={}\n", o.memory);
  s += o.requeue ? "#SBATCH --requeue\n" : "#SBATCH --no-requeue\n";
  s += fmt::format("#SBATCH --output={}/slurm/logs/shard-%a.log\n", out.string());
  s += "#SBATCH --open-mode=append\n";
  s += commonDirectives(o);
  s += "set -euo pipefail\n";
  s += "shard=\"${SLURM_ARRAY_TASK_ID:?submit this script with sbatch, as a job array}\"\n";
  s += "workers=\"${SLURM_CPUS_PER_TASK:-1}\"\n";
  s += fmt::format(
      "echo \"singulate: shard ${{shard}}/{} on $(hostname), ${{workers}} worker(s), "
      "requeued ${{SLURM_RESTART_COUNT:-0}} time(s), $(date -u +%FT%TZ)\"\n",
      o.tasks);
  s += fmt::format(
      "exec {} batch{} --shard \"${{shard}}/{}\" --resume --jobs \"${{workers}}\" --out {}/shard-\"${{shard}}\"\n",
      shellQuote(binary.string()), words, o.tasks, shellQuote(out.string()));
  return s;
}

std::string reportScript(const fs::path& binary, const fs::path& out, const SlurmJobOptions& o) {
  std::string shards;
  for (int k = 0; k < o.tasks; ++k) {
    shards += ' ';
    shards += shellQuote(shardDir(out, k).string());
  }
  std::string s = "#!/bin/bash\n";
  s += "# The merged report of a Singulate batch run as a Slurm job array, written by\n";
  s += "# `singulate slurm submit`. It runs once every array task has succeeded.\n";
  s += fmt::format("#SBATCH --job-name={}-report\n", o.job_name);
  s += "#SBATCH --cpus-per-task=1\n";
  s += fmt::format("#SBATCH --output={}/slurm/logs/report.log\n", out.string());
  s += "#SBATCH --open-mode=append\n";
  s += commonDirectives(o);
  s += "set -euo pipefail\n";
  s += fmt::format("exec {} report{} --out {} --force\n", shellQuote(binary.string()), shards,
                   shellQuote((out / "report").string()));
  return s;
}

std::string parsableJobId(const std::string& output) {
  static const std::regex id(R"((^|\n)(\d+)(;[^\n]*)?\s*$)");
  std::smatch m;
  return std::regex_search(output, m, id) ? m[2].str() : "";
}

}  // namespace singulate::slurm
