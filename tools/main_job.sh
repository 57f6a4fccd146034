#!/usr/bin/env bash
# The README's main job: a small comparison of the three strategies on the default
# scenario (scenarios/default.yaml, the scenario embedded in the binary), a few seeded
# episodes each, then the Table II comparison with 95% intervals.
#
#   tools/main_job.sh [OUT]        # default out/main; re-running resumes, never deletes
#
# Results: OUT/results.jsonl, OUT/episodes/..., OUT/report/ (report.md, CSVs, PNGs).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/main}
bin=build/release/tools/singulate
# 6 episodes x 3 strategies, capped at 100 actions each: the adaptive episodes take 40-75
# actions to finish, and a lower cap cuts them short and biases the comparison. About 1.5
# minutes on 2 cores.
"$bin" batch --scenarios scenarios/default.yaml --strategies grasp-only fixed adaptive --episodes 6 \
  --set max_actions=100 --out "$out" --resume
"$bin" report "$out" --out "$out/report" --force
