// What Slurm costs a batch on this machine: the same episodes through `singulate slurm
// submit` on a single-node cluster (tools/slurm/local_cluster.h) and through a local
// `singulate batch --jobs 2`, timed back to back in each repetition so that the ratio
// holds on a shared machine. Per array task T the counters are:
//   local_s, slurm_s        wall time from start (submission) to the last episode recorded
//   ratio                   slurm_s / local_s
//   overhead_per_task_s     2 (slurm_s - local_s) / T: the extra seconds each task costs
//                           (scheduling, start-up of its batch process), with 2 task slots
//   slurm_episodes_per_hour, local_episodes_per_hour
// The report job is not timed. Run: build/release/benchmarks/slurm_bench
//   --benchmark_repetitions=3 [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tools/slurm/local_cluster.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kEpisodes = 24;
const std::string kDefinition =
    fmt::format("--scenarios {}/scenarios/single_item.yaml --strategies fixed --episodes {} --set max_actions=2",
                SINGULATE_SOURCE_DATA_DIR, kEpisodes);

singulate::slurm::LocalCluster& cluster() {
  static std::unique_ptr<singulate::slurm::LocalCluster> c = [] {
    std::string why;
    auto started = singulate::slurm::LocalCluster::start(singulate::slurm::freshClusterDir(), {}, &why);
    if (!started) throw std::runtime_error(why);
    return started;
  }();
  return *c;
}

fs::path scratch(const std::string& name) {
  static int n = 0;
  const fs::path d = fs::temp_directory_path() / fmt::format("slurm_bench_{}_{}_{}", ::getpid(), name, n++);
  fs::remove_all(d);
  return d;
}

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::size_t lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

double localBatch() {
  const fs::path out = scratch("local");
  const auto start = Clock::now();
  const int status = std::system(
      fmt::format("{} batch {} --jobs 2 --out {} > /dev/null 2>&1", SINGULATE_BINARY, kDefinition, out.string())
          .c_str());
  const double s = seconds(start);
  if (status != 0 || lines(out / "results.jsonl") != kEpisodes) throw std::runtime_error("local batch failed");
  fs::remove_all(out);
  return s;
}

double slurmArray(int tasks) {
  const fs::path out = scratch("slurm");
  const auto start = Clock::now();
  const auto r = cluster().run(
      fmt::format("{} slurm submit {} --tasks {} --out {}", SINGULATE_BINARY, kDefinition, tasks, out.string()));
  if (r.exit_code != 0) throw std::runtime_error(r.output);
  const auto recorded = [&] {
    std::size_t n = 0;
    for (int k = 0; k < tasks; ++k) n += lines(out / fmt::format("shard-{}", k) / "results.jsonl");
    return n;
  };
  while (recorded() < kEpisodes) {
    if (seconds(start) > 600) throw std::runtime_error("the array did not finish in 600 s\n" + cluster().logs());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double s = seconds(start);
  // Let the report job end before the next repetition, so it does not take a CPU from it.
  while (!cluster().run("squeue -h -o %i").output.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  fs::remove_all(out);
  return s;
}

void BM_SlurmArrayVsLocalBatch(benchmark::State& state) {
  const int tasks = static_cast<int>(state.range(0));
  double local_s = 0;
  double slurm_s = 0;
  for (auto _ : state) {
    local_s = localBatch();
    slurm_s = slurmArray(tasks);
    state.SetIterationTime(slurm_s);
  }
  state.counters["local_s"] = local_s;
  state.counters["slurm_s"] = slurm_s;
  state.counters["ratio"] = slurm_s / local_s;
  state.counters["overhead_per_task_s"] = 2.0 * (slurm_s - local_s) / tasks;
  state.counters["slurm_episodes_per_hour"] = kEpisodes * 3600.0 / slurm_s;
  state.counters["local_episodes_per_hour"] = kEpisodes * 3600.0 / local_s;
}
BENCHMARK(BM_SlurmArrayVsLocalBatch)
    ->ArgName("tasks")
    ->Arg(2)
    ->Arg(8)
    ->Arg(24)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
