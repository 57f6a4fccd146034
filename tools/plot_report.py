#!/usr/bin/env python3
"""Figures of a batch report (issue 7), drawn from the CSV files `singulate report` writes.

Usage: plot_report.py REPORT_DIR [--arrangements N]

Reads REPORT_DIR/table2.csv (one row per scenario x strategy, pooled figures with their
95 % intervals and the paper's figures) and REPORT_DIR/arrangements.csv (scenario,
strategy, episode, path of each final-arrangement picture) and writes into REPORT_DIR:
  singulation_rate.png    single grasps / attempts per strategy, Wilson 95 % error bars
  grasp_errors.png        grasp errors (multiple + empty) / attempts, Wilson 95 % error bars
  pushes_per_counted.png  pushes per counted item, ratio t 95 % error bars
  arrangements.png        a few final arrangements, large: one pile under each strategy
The paper's single trial per cell is marked with a black cross where it exists.
Exit codes: 0 done, 2 bad input, 3 matplotlib missing.
"""
import argparse
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt
except ImportError as e:  # the caller prints how to install it
    print(f"plot_report.py: matplotlib is not available ({e}); install python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def number(text):
    """A CSV cell as a float, NaN when empty."""
    return float(text) if text not in ("", None) else math.nan


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_report.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)


def ordered(values):
    """Unique values in order of first appearance."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def bar_chart(rows, column, ylabel, title, path, unit_interval):
    """Grouped bars: scenarios on x, one bar per strategy, asymmetric CI error bars."""
    scenarios = ordered(r["scenario"] for r in rows)
    strategies = ordered(r["strategy"] for r in rows)
    width = 0.8 / max(1, len(strategies))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.6 * len(scenarios) * max(1, len(strategies)) / 2), 4.0))
    paper_labelled = False
    for k, strategy in enumerate(strategies):
        xs, ys, lo, hi, paper_x, paper_y = [], [], [], [], [], []
        for i, scenario in enumerate(scenarios):
            row = next((r for r in rows if r["scenario"] == scenario and r["strategy"] == strategy), None)
            if row is None:
                continue
            x = i - 0.4 + width * (k + 0.5)
            value = number(row[f"{column}_pooled"])
            if not math.isnan(value):
                low, high = number(row[f"{column}_pooled_lo"]), number(row[f"{column}_pooled_hi"])
                xs.append(x)
                ys.append(value)
                lo.append(0.0 if math.isnan(low) else value - low)
                hi.append(0.0 if math.isnan(high) else high - value)
            paper = number(row.get(f"paper_{column}", ""))
            if not math.isnan(paper):
                paper_x.append(x)
                paper_y.append(paper)
        ax.bar(xs, ys, width * 0.9, yerr=[lo, hi], capsize=3, label=strategy)
        if paper_x:
            ax.plot(paper_x, paper_y, "kx", markersize=8, label=None if paper_labelled else "paper (1 trial)")
            paper_labelled = True
    ax.set_xticks(range(len(scenarios)))
    ax.set_xticklabels(scenarios)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if unit_interval:
        ax.set_ylim(0.0, 1.05)
    else:
        ax.set_ylim(bottom=0.0)  # counts per item are never negative; a t interval's lower end may be
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def chosen_arrangements(entries, order, count):
    """A few episodes to show large: one pile under each strategy (the first scenario in the
    report's order, the lowest episode index every strategy has), then further piles of
    that scenario, up to `count` pictures."""
    present = ordered((e["scenario"], e["strategy"]) for e in entries)
    groups = [g for g in order if g in present] + [g for g in present if g not in order]
    scenario = groups[0][0]
    strategies = [g[1] for g in groups if g[0] == scenario]
    by_key = {(e["scenario"], e["strategy"], int(e["episode"])): e for e in entries}
    episodes = sorted({int(e["episode"]) for e in entries if e["scenario"] == scenario})
    shared = [i for i in episodes if all((scenario, s, i) in by_key for s in strategies)] or episodes
    chosen = []
    for i in shared:
        for s in strategies:
            if (scenario, s, i) in by_key and len(chosen) < count:
                chosen.append(by_key[(scenario, s, i)])
    return chosen, len(strategies)


def montage(entries, order, count, path):
    """The paper's Fig. 8: a few final arrangements, large enough to tell every item (each
    picture is the arrangement area at 2 px/mm with the items' ids), one pile per row."""
    chosen, columns = chosen_arrangements(entries, order, count)
    columns = max(1, min(columns, len(chosen)))
    rows = (len(chosen) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 5.4 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        ax.axis("off")
        if k >= len(chosen):
            continue
        e = chosen[k]
        ax.imshow(mpimg.imread(e["path"]))
        ax.set_title(f"{e['scenario']} / {e['strategy']} / episode {int(e['episode']):04d}", fontsize=10)
    fig.suptitle("Final arrangements (every episode's picture is linked from report.html)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("report_dir")
    parser.add_argument("--arrangements", type=int, default=6, choices=range(1, 13), metavar="N",
                        help="final arrangements shown in arrangements.png, in [1, 12] (default 6)")
    args = parser.parse_args()

    rows = read_csv(os.path.join(args.report_dir, "table2.csv"))
    if not rows:
        print(f"plot_report.py: {args.report_dir}/table2.csv has no rows", file=sys.stderr)
        sys.exit(2)
    out = args.report_dir
    bar_chart(rows, "single_per_attempt", "single grasps / attempts",
              "Singulation rate (pooled, Wilson 95 %)", os.path.join(out, "singulation_rate.png"), True)
    bar_chart(rows, "grasp_errors_per_attempt", "(multiple + empty) / attempts",
              "Grasp errors (pooled, Wilson 95 %)", os.path.join(out, "grasp_errors.png"), True)
    bar_chart(rows, "pushes_per_counted", "pushes / counted item",
              "Pushes per counted item (pooled, ratio t 95 %)", os.path.join(out, "pushes_per_counted.png"), False)
    written = ["singulation_rate.png", "grasp_errors.png", "pushes_per_counted.png"]

    arrangements_csv = os.path.join(out, "arrangements.csv")
    entries = read_csv(arrangements_csv) if os.path.exists(arrangements_csv) else []
    if entries:
        order = [(r["scenario"], r["strategy"]) for r in rows]
        montage(entries, order, args.arrangements, os.path.join(out, "arrangements.png"))
        written.append("arrangements.png")
    else:
        print("plot_report.py: no arrangement pictures listed; arrangements.png not drawn", file=sys.stderr)
    print("figures: " + ", ".join(os.path.join(out, w) for w in written))


if __name__ == "__main__":
    main()
