#!/usr/bin/env python3
"""ROC curves of the accumulated-ratio classifier (paper Fig. 7 analogue).

Usage: plot_roc.py ROC_CSV AUC_CSV OUT_PNG [--title TEXT]

ROC_CSV is `singulate roc`'s roc.csv (push_count, threshold, tpr, fpr); AUC_CSV its
auc.csv (push_count, ..., auc, threshold, tpr_at_threshold, fpr_at_threshold). One curve
per push count, the operating point of the marked threshold (`singulate roc --threshold`: the adaptive strategy's r) on each.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roc_csv")
    parser.add_argument("auc_csv")
    parser.add_argument("out_png")
    parser.add_argument("--title", default="")
    args = parser.parse_args()

    curves = {}
    with open(args.roc_csv, newline="") as f:
        for row in csv.DictReader(f):
            k = int(row["push_count"])
            curves.setdefault(k, ([], []))
            curves[k][0].append(float(row["fpr"]))
            curves[k][1].append(float(row["tpr"]))
    marks = {}
    with open(args.auc_csv, newline="") as f:
        for row in csv.DictReader(f):
            marks[int(row["push_count"])] = row
    if not curves:
        sys.exit(f"{args.roc_csv}: no ROC points")

    fig, ax = plt.subplots(figsize=(5.5, 5.0), dpi=120)
    for i, k in enumerate(sorted(curves)):
        colour = f"C{i}"
        fpr, tpr = curves[k]
        m = marks.get(k)
        label = f"{k} push{'es' if k > 1 else ''}"
        if m:
            label += f" (AUC {float(m['auc']):.3f}, n={m['single_segments']}+{m['multiple_segments']})"
        ax.plot(fpr, tpr, drawstyle="default", color=colour, label=label)
        if m:
            ax.plot(float(m["fpr_at_threshold"]), float(m["tpr_at_threshold"]), "o", color=colour, markersize=7,
                    markeredgecolor="black")
    threshold = next(iter(marks.values()))["threshold"] if marks else "?"
    ax.plot([0, 1], [0, 1], ":", color="grey", linewidth=0.8)
    ax.set_xlim(-0.02, 1.02)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("false positive rate (multiple-item piles called single)")
    ax.set_ylabel("true positive rate (single items called single)")
    ax.set_title(args.title or "Singulation detection", fontsize=9)
    ax.legend(loc="lower right", fontsize=7, title=f"dots: ratio threshold r = {threshold}", title_fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out_png)


if __name__ == "__main__":
    main()
