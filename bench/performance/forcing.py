#!/usr/bin/python3
"""The inexact-Newton forcing under a strict and a loose stopping test.

    /usr/bin/python3 bench/performance/forcing.py                (after scripts/build)
    /usr/bin/python3 bench/performance/forcing.py --also "before=/tmp/vbe_old"

The bench cantilever (bench/performance/cantilever.prm, Q1, CG + AMG) on
two ranks of one thread at 9,963 dofs (10 steps) and 70,227 dofs (3 steps),
|g| <= rtol |g_0| or 1e-10 with rtol 1e-10 (strict) and 1e-6 (loose), with
the Eisenstat-Walker forcing of each vbe binary and with the fixed linear
tolerance 1e-8. Newton and CG iterations over the run and seconds per step
(all steps; the fastest of --repeat rounds). Writes doc/forcing.md.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, keep_faster, machine_note, vt  # noqa: E402

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cantilever.prm")
SIZES = ((8, 10), (16, 3))
TESTS = (("strict", 1e-10), ("loose", 1e-6))


def run(binary, k, steps, rtol, forcing, out):
    sets = [f"Mesh/Generator arguments={5 * k}, {k}, {k} : 0, 0, 0 : 1, 0.2, 0.2 : true",
            f"Time/End time={0.01 * steps:.10g}",
            f"Nonlinear solver/Tolerance={rtol:g}",
            "Nonlinear solver/Absolute tolerance=1e-10",
            "Linear solver/Forcing term=" + forcing,
            "Discretization/Assembly threads=1", "Output/Directory=" + out]
    done = vt.run(vt.on_ranks(vt.vbe_command(binary, "run", SCENE, sets), 2),
                  ROOT, timeout=3600, echo=False)
    if done.returncode != 0:
        return {"rc": done.returncode}
    rows = vt.read_rows(os.path.join(out, "statistics.csv"))
    wall = [float(r["wall_seconds"]) for r in rows]
    return {"rc": 0, "seconds_per_step": (wall[-1] - wall[0]) / (len(rows) - 1),
            "newton": sum(int(r["newton_iterations"]) for r in rows[1:]),
            "linear": sum(int(r["linear_iterations"]) for r in rows[1:])}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--also", action="append", default=[],
                        help="label=path of another vbe binary")
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--output", default=os.path.join(ROOT, "doc"))
    args = parser.parse_args()
    columns = [(label, path, "eisenstat_walker") for label, path in
               [("vbe", VBE)] + [tuple(a.split("=", 1)) for a in args.also]]
    columns.append(("fixed 1e-8", VBE, "fixed"))
    best = {}
    with tempfile.TemporaryDirectory() as work:
        for _ in range(args.repeat):
            for k, steps in SIZES:
                for test, rtol in TESTS:
                    for label, path, forcing in columns:
                        result = run(path, k, steps, rtol, forcing,
                                     os.path.join(work, "out"))
                        keep_faster(best, (k, test, label), result)
                        print(k, test, label, result, flush=True)
    lines = ["# Inexact-Newton forcing and the stopping test", "",
             "Made by `/usr/bin/python3 bench/performance/forcing.py%s` on "
             "%s. The bench cantilever (Q1, CG + AMG) on `mpirun -np 2` with "
             "one thread per rank; Newton / CG iterations over the run, "
             "seconds per step over all steps (fastest of %d rounds)." % (
                 "".join(" --also %s" % a for a in args.also), machine_note(),
                 args.repeat), "",
             "| dofs (steps), test | " + " | ".join(
                 label if forcing == "fixed" else label + " forcing"
                 for label, _, forcing in columns) + " |",
             "|---|" + "---|" * len(columns)]
    for k, steps in SIZES:
        for test, rtol in TESTS:
            cells = []
            for label, _, _ in columns:
                r = best[(k, test, label)]
                cells.append("failed" if r["rc"] else "%d / %d, %.3g s" % (
                    r["newton"], r["linear"], r["seconds_per_step"]))
            lines.append("| %s (%d), %s %g | %s |" % (
                format(3 * (5 * k + 1) * (k + 1) ** 2, ","), steps, test,
                rtol, " | ".join(cells)))
    with open(os.path.join(args.output, "forcing.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
