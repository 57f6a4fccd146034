#!/usr/bin/env python3
"""Draws the figure of a `singulate sweep` from its sweep.csv.

Usage: plot_sweep.py SWEEP_CSV OUT_PNG --params N

SWEEP_CSV is written by `singulate sweep`: N parameter columns, then label,
scenario, strategy, episodes_done, episodes_failed and for each metric
<metric>,<metric>_lo,<metric>_hi (95 % intervals; empty cells where undefined).
One panel per metric, the parameter combination on the x axis, one line with
error bars per (scenario, strategy).
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("count_accuracy", "counted / actual (mean)"),
    ("single_per_attempt", "single / grasp attempt"),
    ("grasp_errors_per_attempt", "grasp errors / attempt"),
    ("pushes_per_counted", "pushes / counted item"),
    ("minutes_per_counted", "minutes / counted item"),
]


def number(text):
    return float(text) if text not in ("", None) else math.nan


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("png")
    parser.add_argument("--params", type=int, required=True, help="number of parameter columns")
    args = parser.parse_args()

    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{args.csv}: no rows")
    param_names = list(rows[0].keys())[: args.params]

    # The x axis: combinations in file order; numeric when one numeric parameter is swept.
    labels = []
    for r in rows:
        if r["label"] not in labels:
            labels.append(r["label"])
    numeric = len(param_names) == 1
    if numeric:
        try:
            xs = {r["label"]: float(r[param_names[0]]) for r in rows}
        except ValueError:
            numeric = False
    if not numeric:
        xs = {label: i for i, label in enumerate(labels)}

    series = {}
    for r in rows:
        series.setdefault((r["scenario"], r["strategy"]), []).append(r)

    # Five metric panels and a sixth for the legend.
    fig, grid = plt.subplots(2, 3, figsize=(13.0, 7.0))
    axes = grid.flatten()
    for ax, (key, title) in zip(axes, METRICS):
        for (scenario, strategy), points in series.items():
            x = [xs[p["label"]] for p in points]
            y = [number(p[key]) for p in points]
            if all(math.isnan(v) for v in y):
                ax.plot([], [], marker="o", label=f"{scenario} {strategy}")  # keeps colours aligned
                continue
            lo = [number(p[key + "_lo"]) for p in points]
            hi = [number(p[key + "_hi"]) for p in points]
            err = [[0 if math.isnan(v - l) else v - l for v, l in zip(y, lo)],
                   [0 if math.isnan(h - v) else h - v for v, h in zip(y, hi)]]
            ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label=f"{scenario} {strategy}")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(", ".join(param_names))
        if not numeric:
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels([lbl.replace(",", "\n") for lbl in labels], fontsize=7)
        ax.grid(True, alpha=0.3)
    handles, names = axes[0].get_legend_handles_labels()
    axes[-1].axis("off")
    axes[-1].legend(handles, names, loc="center", fontsize=9, title="scenario, strategy")
    fig.suptitle("Sensitivity sweep (95 % intervals)")
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)


if __name__ == "__main__":
    main()
