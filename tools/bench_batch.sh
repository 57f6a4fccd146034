#!/usr/bin/env bash
# Issue 7's batch benchmark: episodes per hour of `singulate batch` per strategy on
# one scenario with --jobs 1 and --jobs 2, and the speed-up from 1 to 2 jobs.
#
#   tools/bench_batch.sh [-b BINARY] [-o OUT] [-n EPISODES] [-s SCENARIO] [-j "1 2"] [STRATEGY...]
#
# Defaults: build/release/tools/singulate, out/bench_batch, 4 episodes,
# scenarios/paper_b.yaml, jobs "1 2", strategies grasp-only fixed adaptive, default
# config (no action cap). Every (strategy, jobs) is a fresh batch of the same
# episodes (seeds from the scenario seed and the episode index), so the runs with
# 1 and 2 jobs do identical work. Prints a Markdown table: wall-clock episodes per
# hour, CPU seconds per episode (user + system of all workers, from GNU time), two
# speed-ups over the first jobs value -- "batch" (ratio of batch wall times, which
# includes the tail where fewer episodes than jobs are left, so it needs EPISODES >>
# jobs to mean much: episode lengths vary ~10x) and "steady" (jobs x sum of episode
# wall times with 1 job / the same sum with J jobs: the throughput gain while every
# worker is busy) -- and the load average before each run (the machine may be
# shared: compare the CPU column, which load does not inflate much, with the wall one).
set -euo pipefail
cd "$(dirname "$0")/.."

binary=build/release/tools/singulate
out=out/bench_batch
episodes=4
scenario=scenarios/paper_b.yaml
jobs_list="1 2"
while getopts "b:o:n:s:j:" opt; do
  case $opt in
    b) binary=$OPTARG ;;
    o) out=$OPTARG ;;
    n) episodes=$OPTARG ;;
    s) scenario=$OPTARG ;;
    j) jobs_list=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
strategies=("${@:-grasp-only fixed adaptive}")
read -r -a strategies <<<"${strategies[*]}"
[[ -e $out ]] && { echo "$out exists; remove it or pass -o" >&2; exit 2; }
mkdir -p "$out"

echo "| strategy | jobs | episodes | failed | wall s | episodes/h | CPU s/episode | sum of episode wall s | speed-up batch | speed-up steady | load before |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for strategy in "${strategies[@]}"; do
  base_wall=""
  base_sum=""
  base_jobs=""
  for jobs in $jobs_list; do
    dir="$out/${strategy}_j${jobs}"
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    /usr/bin/time -f "%e %U %S" -o "$dir.time" \
      "$binary" batch --scenarios "$scenario" --strategies "$strategy" --episodes "$episodes" \
      --jobs "$jobs" --out "$dir" >"$dir.log" 2>&1
    read -r wall user sys <"$dir.time"
    failed=$(grep -c '"status":"failed"' "$dir/results.jsonl" || true)
    sum=$(grep -o '"wall_s":[0-9.e+-]*' "$dir/results.jsonl" | cut -d: -f2 | awk '{ t += $1 } END { print t }')
    [[ -z $base_wall ]] && { base_wall=$wall; base_sum=$sum; base_jobs=$jobs; }
    awk -v s="$strategy" -v j="$jobs" -v n="$episodes" -v f="$failed" -v w="$wall" -v u="$user" -v y="$sys" \
        -v b="$base_wall" -v t="$sum" -v bt="$base_sum" -v bj="$base_jobs" -v l="$load" 'BEGIN {
      printf "| %s | %d | %d | %d | %.0f | %.0f | %.1f | %.0f | %.2fx | %.2fx | %s |\n",
             s, j, n, f, w, 3600 * n / w, (u + y) / n, t, b / w, (j / bj) * bt / t, l }'
  done
done
