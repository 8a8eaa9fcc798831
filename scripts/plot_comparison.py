#!/usr/bin/python3
"""Plots a `vbe compare` result: error against wall time (log-log, one
labelled point per variant) and the gradient norm per iteration of one step.

    /usr/bin/python3 scripts/plot_comparison.py DIR   # reads DIR/comparison*.csv
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(directory):
    with open(f"{directory}/comparison.csv") as f:
        rows = list(csv.DictReader(f))
    histories = {}
    with open(f"{directory}/comparison_history.csv") as f:
        for r in csv.DictReader(f):
            histories.setdefault(r["label"], []).append(float(r["gradient_norm"]))

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.2))
    for r in rows:
        if r["label"] == "reference":
            continue
        t = float(r["wall_seconds"])
        e = float(r["l2_error"])
        if r["success"] == "1" and e > 0:
            ax1.loglog(t, e, "o")
            ax1.annotate(r["label"], (t, e), fontsize=7,
                         xytext=(4, 3), textcoords="offset points")
        else:
            ax1.axvline(t, color="0.85", lw=0.8)
            ax1.annotate(r["label"] + " (failed)", (t, 1), fontsize=7,
                         rotation=90, xycoords=("data", "axes fraction"),
                         va="top", color="0.4")
    ax1.set_xlabel("wall time [s]")
    ax1.set_ylabel("mass-weighted L2 displacement error at end time [m]")
    ax1.set_title("speed against error (vs. reference)")
    ax1.grid(True, which="both", lw=0.3)

    for label, h in histories.items():
        h = [g for g in h if g > 0]
        if h:
            ax2.semilogy(range(len(h)), h, ".-", label=label)
    ax2.set_xlabel("iteration (KINSOL: function evaluation)")
    ax2.set_ylabel("|grad E| [N]")
    ax2.set_title("gradient norm within one step")
    ax2.grid(True, which="both", lw=0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{directory}/comparison.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
