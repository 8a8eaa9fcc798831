#!/usr/bin/python3
"""MUMPS' fill-reducing ordering on the bench cantilever (Q1 and Q2 at 10k
and 70k dofs, 3 steps, one rank, Solver = mumps): factorization time, peak
memory, seconds per step. Writes doc/mumps_ordering.md.

    /usr/bin/python3 bench/performance/mumps_ordering.py   (after scripts/build)

Interleaved, 2 rounds, the faster of the two kept (this VM's wall times
vary by tens of percent).
"""
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
from run import run_vbe, dofs_of  # noqa: E402
from vbe_bench import ROOT, keep_faster, machine_note  # noqa: E402

CASES = [(1, 8), (1, 16), (2, 4), (2, 8)]  # (degree, k)
ORDERINGS = ["metis", "pord", "amd"]
ROUNDS = 2


def main():
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        for _ in range(ROUNDS):
            for degree, k in CASES:
                for ordering in ORDERINGS:
                    res = run_vbe(k, degree, ["Linear solver/Solver=mumps",
                                              f"Linear solver/MUMPS ordering={ordering}"],
                                  1, out)
                    keep_faster(best, (degree, k, ordering), res)
                    print((degree, k, ordering), res.get("seconds_per_step"), flush=True)
    lines = ["# MUMPS orderings", "",
             f"Made by `/usr/bin/python3 bench/performance/mumps_ordering.py` on "
             f"{machine_note()}: `bench/performance/cantilever.prm` with `Solver = "
             "mumps` (symmetric indefinite LDL^T), 3 steps, one rank. Factorization "
             "is the linear setup time per Newton iteration (the first one also "
             "holds the analysis); s/step are steps 2-3; faster of 2 interleaved "
             "rounds.", "",
             "| element | dofs | ordering | factorization s | s/step | peak RSS MB | tip u_z |",
             "|---|---|---|---|---|---|---|"]
    for degree, k in CASES:
        for ordering in ORDERINGS:
            r = best[(degree, k, ordering)]
            if r["rc"] != 0:
                lines.append(f"| Q{degree} | {dofs_of(k, degree):,} | {ordering} | failed | | | |")
                continue
            lines.append(f"| Q{degree} | {dofs_of(k, degree):,} | {ordering} | "
                         f"{r['per_iteration']['linear setup']:.3f} | "
                         f"{r['seconds_per_step']:.3f} | {r['peak_rss_mb']:.0f} | "
                         f"{r['tip'][2]:.12e} |")
    with open(os.path.join(ROOT, "doc", "mumps_ordering.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
