#!/usr/bin/env bash
# Issue 6's expected-result measurement: runs the three strategies on the paper
# piles over several seeds and sums their Table II rows, to compare grasp errors
# (multiple + empty) per grasp attempt with the paper's Table II
# (shared/reference/paper-table2.csv). Also lists every evaluated push (motion,
# dense score, ratio, true items in the target) to check the likelihood model.
#
#   tools/compare_strategies.sh [-b BINARY] [-o OUT] [-n SEEDS] [-s FIRST_SEED] [-c MAX_ACTIONS] [PILE...]
#
# Defaults: build/release/tools/singulate, out/compare, 10 seeds from 1, no action
# cap, piles paper_a paper_b paper_c paper_d. Episodes that end in a simulation
# error still count with the actions they completed (summary.json says so).
set -euo pipefail
cd "$(dirname "$0")/.."

binary=build/release/tools/singulate
out=out/compare
seeds=10
first=1
cap=""
while getopts "b:o:n:s:c:" opt; do
  case $opt in
    b) binary=$OPTARG ;;
    o) out=$OPTARG ;;
    n) seeds=$OPTARG ;;
    s) first=$OPTARG ;;
    c) cap=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
piles=("${@:-paper_a paper_b paper_c paper_d}")
read -r -a piles <<<"${piles[*]}"

mkdir -p "$out"
for pile in "${piles[@]}"; do
  for ((seed = first; seed < first + seeds; ++seed)); do
    for strategy in grasp-only fixed adaptive; do
      dir="$out/${pile}_${strategy}_${seed}"
      [[ -f $dir/summary.json ]] && continue
      args=(run -q --scenario "scenarios/$pile.yaml" --strategy "$strategy" --seed "$seed" --force --out "$dir")
      [[ -n $cap ]] && args+=(--set "max_actions=$cap")
      echo "$pile $strategy seed $seed" >&2
      "$binary" "${args[@]}" >"$out/${pile}_${strategy}_${seed}.log" 2>&1 || true
    done
  done
done

python3 - "$out" <<'EOF'
import glob, json, os, sys
from collections import defaultdict
out = sys.argv[1]
keys = ["actual", "counted", "grasp_attempts", "pushes", "single", "lucky", "cluttered", "multiple",
        "empty_single", "empty_multiple", "lost"]
tot = defaultdict(lambda: defaultdict(float))
n = defaultdict(int)
blowups = defaultdict(int)
pushes = []
for path in sorted(glob.glob(os.path.join(out, "*", "summary.json"))):
    s = json.load(open(path))
    strat = s["strategy"]
    n[strat] += 1
    blowups[strat] += 1 if s.get("simulation_error") else 0
    for k in keys:
        tot[strat][k] += s["table2"][k]
    tot[strat]["robot_time_s"] += s["table2"]["robot_time_s"]
    for line in open(os.path.join(os.path.dirname(path), "episode.jsonl")):
        r = json.loads(line)
        e = r.get("push_evaluation")
        if r["kind"] == "push" and e:
            m = e.get("best_motion") or {}
            best = e.get("best_candidate", -1)
            score = e["candidates"][best]["dense_score"] if best is not None and best >= 0 else None
            pushes.append((strat, e["outcome"], len(r["truth"]["target_item_ids"]), m.get("translation_m"),
                           m.get("rotation_deg"), score, e.get("likelihood_ratio"),
                           r["truth"]["target_item_displacement_m"],
                           len(r["truth"]["moved_item_ids"]),
                           set(r["truth"]["moved_item_ids"]) <= set(r["truth"]["target_item_ids"]),
                           r["robot_report"]["status"],
                           min(r["truth"].get("still_unit_unchanged_fraction") or [1.0])))
print("strategy,episodes,blowups," + ",".join(keys) + ",errors_per_attempt,single_per_attempt,minutes_per_counted")
for strat in ["grasp-only", "fixed", "adaptive"]:
    t = tot[strat]
    att = t["grasp_attempts"] or 1
    errors = t["multiple"] + t["empty_single"] + t["empty_multiple"]
    print(f"{strat},{n[strat]},{blowups[strat]}," + ",".join(str(int(t[k])) for k in keys) +
          f",{errors / att:.3f},{t['single'] / att:.3f},{t['robot_time_s'] / 60 / (t['counted'] or 1):.2f}")
with open(os.path.join(out, "pushes.csv"), "w") as f:
    f.write("strategy,outcome,true_items,translation_m,rotation_deg,score,ratio,true_displacement_m,"
            "true_moved_items,only_target_moved,robot_status,min_still_unchanged_fraction\n")
    for p in pushes:
        f.write(",".join("" if v is None else str(v) for v in p[:7]) + "," + "/".join(map(str, p[7])) + "," +
                ",".join(str(v) for v in p[8:]) + "\n")
outcomes = defaultdict(int)
for p in pushes:
    outcomes[(p[1], "only target moved" if p[9] else "others moved", p[10])] += 1
print("push outcomes (perception outcome, ground truth, robot status): count")
for k, v in sorted(outcomes.items()):
    print("  ", k, v)
print("->", os.path.join(out, "pushes.csv"))
EOF
