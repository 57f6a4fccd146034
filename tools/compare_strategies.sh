#!/usr/bin/env bash
# Issue 6's expected-result measurement: the three strategies on the four paper piles
# over several seeds (paired: every strategy meets the same piles), then the Table II
# report beside the paper's figures (assets/reference/paper_table2.csv).
#
#   tools/compare_strategies.sh [-o OUT] [-n EPISODES] [-c MAX_ACTIONS] [-j JOBS]
#
# Defaults: out/compare, 10 episodes, action cap 400 (the config default), all cores.
# Re-running resumes the batch in OUT.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/compare
episodes=10
cap=400
jobs=$(nproc)
while getopts "o:n:c:j:" opt; do
  case $opt in
    o) out=$OPTARG ;;
    n) episodes=$OPTARG ;;
    c) cap=$OPTARG ;;
    j) jobs=$OPTARG ;;
    *) exit 2 ;;
  esac
done
bin=build/release/tools/singulate
"$bin" batch --scenarios scenarios/paper_a.yaml scenarios/paper_b.yaml scenarios/paper_c.yaml scenarios/paper_d.yaml \
  --strategies grasp-only fixed adaptive --episodes "$episodes" --jobs "$jobs" --set "max_actions=$cap" \
  --out "$out" --resume
"$bin" report "$out" --out "$out/report" --force
