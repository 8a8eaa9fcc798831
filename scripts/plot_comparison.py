#!/usr/bin/python3
"""Plots a `vbe compare` result into DIR/comparison.png, two panels:

1. error against wall time (log-log): one point per variant, its L2 error
   (mass-weighted RMS displacement difference to the reference at the end
   time) against its wall time; a failed variant is a vertical line at its
   wall time; the reference (error 0 by definition) a black dotted vertical
   line at its own. With the columns `repeats` and `wall_seconds_max`
   (repeats > 1) the point is the fastest run and a horizontal bar reaches
   to the slowest.
2. the gradient norm over the nonlinear iterations of one step
   (comparison_history.csv, iteration 0 = the initial guess), one curve per
   variant, the reference black and dashed on top.

Each variant has one colour in both panels (tab20, by its row in
comparison.csv); one legend names them, failed ones marked.

    /usr/bin/python3 scripts/plot_comparison.py DIR   # reads DIR/comparison*.csv

Standard library and matplotlib only; old CSVs without the repeat columns
still plot.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import LogFormatter  # noqa: E402

REFERENCE = "reference"


def number(cell, default=math.nan):
    try:
        return float(cell)
    except (TypeError, ValueError):
        return default


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(directory):
    rows = read(f"{directory}/comparison.csv")
    histories = {}
    for r in read(f"{directory}/comparison_history.csv"):
        g = number(r["gradient_norm"])
        if g > 0 and math.isfinite(g):  # a log axis: drop 0, inf, nan
            histories.setdefault(r["label"], []).append((int(number(r["iteration"])), g))

    variants = [r for r in rows if r["label"] != REFERENCE]
    palette = plt.get_cmap("tab20").colors
    colour = {r["label"]: palette[i % len(palette)] for i, r in enumerate(variants)}
    runs = {r["label"]: int(n) if (n := number(r.get("repeats"), 1)) >= 1 else 1
            for r in rows}  # 1 without the column (an old CSV)
    repeats = set(runs.values())

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(15, 5.8))
    handles = []
    for r in variants:
        label, c = r["label"], colour[r["label"]]
        t, e = number(r["wall_seconds"]), number(r["l2_error"])
        t_max = number(r.get("wall_seconds_max"))
        failed = r["success"] != "1"
        if failed or not e > 0:
            # no error to plot: failed, or exactly the reference's answer
            ax1.axvline(t, color=c, lw=1.2, ls="--" if failed else "-")
            note = " (failed)" if failed else " (error 0)" if e == 0 else " (no error)"
            handles.append(Line2D([], [], color=c, ls="--" if failed else "-",
                                  label=label + note))
            continue
        bar = [[0], [t_max - t]] if runs[label] > 1 and t_max >= t else None
        ax1.errorbar(t, e, xerr=bar, fmt="o", color=c, ms=6, capsize=3, lw=1)
        handles.append(Line2D([], [], color=c, marker="o", label=label))

    reference = [r for r in rows if r["label"] == REFERENCE]
    if reference:
        ax1.axvline(number(reference[0]["wall_seconds"]), color="k", ls=":", lw=1.5)
    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.xaxis.set_minor_formatter(LogFormatter(minor_thresholds=(2, 0.5)))
    ax1.set_xlabel("wall time [s]")
    ax1.set_ylabel("L2 displacement error at end time [m]")
    title = "speed against error (vs. reference)"
    if max(repeats) > 1:
        n = max(repeats) if len(repeats) == 1 else f"up to {max(repeats)}"
        title += f"\nwall time: fastest of {n} runs, bar: slowest"
    ax1.set_title(title)
    ax1.grid(True, lw=0.3)
    ax1.grid(True, which="minor", axis="x", lw=0.2)

    longest = 0
    for label, h in histories.items():
        x, g = zip(*h)
        longest = max(longest, max(x))
        if label == REFERENCE:
            ax2.plot(x, g, "k--", lw=1.8, zorder=10)
        else:
            ax2.plot(x, g, ".-", color=colour.get(label, "0.5"), lw=1, ms=4)
    ax2.set_yscale("log")
    if longest > 50:  # L-BFGS takes hundreds: linear to 10, logarithmic beyond
        ax2.set_xscale("symlog", linthresh=10, linscale=1)
    ax2.set_xlim(left=0)
    ax2.set_xlabel("nonlinear iteration (each backend's iterates, from the "
                   "initial guess = 0)")
    ax2.set_ylabel("|grad E| [N]")
    ax2.set_title("gradient norm within one step")
    ax2.grid(True, which="both", lw=0.3)

    handles = [Line2D([], [], color="k", ls=":", lw=1.5, label="reference run"),
               Line2D([], [], color="k", ls="--", lw=1.8,
                      label="reference (dt / divisor, tight tolerance)")] + handles
    fig.legend(handles=handles, loc="center right", fontsize=7, frameon=False)
    fig.text(0.01, 0.01, "L2: mass-weighted RMS displacement difference to the "
             "reference at the end time", fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 0.83, 1))
    fig.savefig(f"{directory}/comparison.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
