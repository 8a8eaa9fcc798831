#!/usr/bin/python3
"""Two MPI ranks against one, with each core measured on its own.

    /usr/bin/python3 bench/performance/scaling.py        (after scripts/build)

The 2 cores of a virtual machine need not be equally fast (they share
host cores with other machines), so 'np 1' alone is not one number: a
single process runs at the speed of whichever core it lands on.
This bench runs the bench cantilever at 70k dofs (Q1 80 x 16 x 16, Q2
40 x 8 x 8) with one rank and one thread pinned to core 0, the same pinned
to core 1, and with two ranks, interleaved for several rounds, and writes
doc/scaling.md. Equal halves of the mesh finish when the slower core
finishes, so the speed-up two ranks can reach on this machine is
2 x (faster core time / slower core time) against the faster core and 2
against the slower one.
"""
import argparse
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, machine_note, vt  # noqa: E402

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cantilever.prm")
CASES = [(1, 16), (2, 8)]  # (degree, k): 70,227 dofs each
RUNS = [("np 1, core 0", ["taskset", "-c", "0"], 1),
        ("np 1, core 1", ["taskset", "-c", "1"], 1),
        ("np 2", [], 2)]


def seconds_per_step(degree, k, prefix, ranks, out_dir):
    """Mean wall seconds of steps 2 and 3 (as bench/performance/run.py)."""
    cmd = prefix + vt.vbe_command(VBE, "run", SCENE, [
        f"Mesh/Generator arguments={5 * k}, {k}, {k} : 0, 0, 0 : 1, 0.2, 0.2 : true",
        f"Discretization/Finite element degree={degree}",
        "Discretization/Assembly threads=1", f"Output/Directory={out_dir}"])
    # Without --oversubscribe, as the runs measured so far: 2 ranks, 2 cores.
    vt.run(vt.on_ranks(cmd, ranks, oversubscribe=False), check=True)
    rows = vt.read_rows(os.path.join(out_dir, "statistics.csv"))
    wall = [float(r["wall_seconds"]) for r in rows]
    return (wall[-1] - wall[1]) / (len(wall) - 2)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=4)
    args = parser.parse_args()
    times = {(d, label): [] for d, _ in CASES for label, _, _ in RUNS}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):
            for degree, k in CASES:
                for label, prefix, ranks in RUNS:
                    t = seconds_per_step(degree, k, prefix, ranks, tmp)
                    times[(degree, label)].append(t)
                    print(degree, label, f"{t:.3f}", flush=True)

    lines = ["# Two ranks against one, per core", "",
             f"Made by `/usr/bin/python3 bench/performance/scaling.py` on {machine_note()}: "
             "the bench cantilever (`bench/performance/cantilever.prm`) at 70,227 dofs, "
             "one thread per rank, 3 steps, seconds per step of steps 2 and 3, "
             f"{args.rounds} interleaved rounds; the table gives the median of the rounds "
             "(min - max). 'np 1, core c' is one rank pinned to core c (`taskset -c c`).", "",
             "| element | np 1, core 0 | np 1, core 1 | np 2 | core speed ratio | "
             "np 2 speed-up against the slower core (reachable: 2) | "
             "against the faster core (reachable: 2 x ratio) |",
             "|---|---|---|---|---|---|---|"]
    readings = []
    for degree, _ in CASES:
        med = {label: statistics.median(times[(degree, label)]) for label, _, _ in RUNS}
        span = {label: (min(times[(degree, label)]), max(times[(degree, label)]))
                for label, _, _ in RUNS}
        slow = max(med["np 1, core 0"], med["np 1, core 1"])
        fast = min(med["np 1, core 0"], med["np 1, core 1"])
        ratio = fast / slow
        cells = [f"{med[l]:.3f} ({span[l][0]:.3f} - {span[l][1]:.3f})" for l, _, _ in RUNS]
        lines.append(f"| Q{degree} | " + " | ".join(cells) +
                     f" | {ratio:.2f} | {slow / med['np 2']:.2f} | {fast / med['np 2']:.2f} |")
        readings.append(
            f"- Q{degree}: two ranks run {slow / med['np 2']:.2f}x faster than one rank on the "
            f"slower core and {fast / med['np 2']:.2f}x faster than one on the faster core, "
            f"where equal halves can reach at most {2 * ratio:.2f}x; that is "
            f"{100 * fast / med['np 2'] / (2 * ratio):.0f}% of what the machine allows.")
    lines += ["", "## Reading", ""] + readings + [
        "", "Against the slower core the speed-up measures the code's parallel "
        "efficiency: the second rank has no other core to run on. Against the "
        "faster core it also holds the difference between the cores.", ""]
    with open(os.path.join(ROOT, "doc", "scaling.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
