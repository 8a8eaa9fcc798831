#!/usr/bin/python3
"""AMG settings and the forcing term for CG on the bench cantilever at 70k
dofs (3D Q1, k = 16, 3 steps, one rank): CG iterations and seconds per step.
Writes doc/amg_settings.md.

    /usr/bin/python3 bench/performance/amg_settings.py     (after scripts/build)
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, machine_note, read_timings, vt  # noqa: E402

SCENE = os.path.join(ROOT, "bench", "performance", "cantilever.prm")
K = 16
DEFAULT = {"AMG aggregation threshold": "0", "Forcing term": "eisenstat_walker",
           "AMG smoother sweeps": "2", "AMG smoother type": "Chebyshev",
           "AMG reuse": "adaptive"}
VARIANTS = [
    ("default", {}),
    ("fixed forcing", {"Forcing term": "fixed"}),
    ("threshold 0.02 (wave 1)", {"AMG aggregation threshold": "0.02"}),
    ("threshold 0.02, fixed forcing", {"AMG aggregation threshold": "0.02",
                                       "Forcing term": "fixed"}),
    ("threshold 0.01", {"AMG aggregation threshold": "0.01"}),
    ("threshold 0.05", {"AMG aggregation threshold": "0.05"}),
    ("1 smoother sweep", {"AMG smoother sweeps": "1"}),
    ("3 smoother sweeps", {"AMG smoother sweeps": "3"}),
    ("symmetric Gauss-Seidel", {"AMG smoother type": "symmetric Gauss-Seidel"}),
    ("rebuild every iteration", {"AMG reuse": "interval"}),
    ("rebuild every iteration, fixed, 0.02 (wave 1)",
     {"AMG reuse": "interval", "Forcing term": "fixed",
      "AMG aggregation threshold": "0.02"}),
]


def main():
    lines = ["# AMG settings for CG on the bench cantilever", "",
             f"Made by `/usr/bin/python3 bench/performance/amg_settings.py` on "
             f"{machine_note()}: `bench/performance/cantilever.prm` with "
             f"{5 * K} x {K} x {K} Q1 cells (70,227 dofs), `Solver = cg`, "
             "3 steps, one rank, 2 threads. Defaults: "
             + ", ".join(f"{k} = {v}" for k, v in DEFAULT.items()) + ". "
             "Seconds per step are those of steps 2 and 3 (step 1 also "
             "builds the first hierarchy); setup is the AMG build time of "
             "the whole run.", "",
             "| variant | Newton its | CG its | AMG setup s | CG solve s | s/step (steps 2-3) | s/step (all 3) |",
             "|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        for label, change in VARIANTS:
            out = os.path.join(tmp, "run")
            cmd = vt.vbe_command(VBE, "run", SCENE, [
                f"Mesh/Generator arguments={5 * K}, {K}, {K} : 0, 0, 0 : 1, 0.2, 0.2 : true",
                "Linear solver/Solver=cg", f"Output/Directory={out}"] +
                [f"Linear solver/{k}={v}" for k, v in change.items()])
            done = vt.run(cmd)
            if done.returncode != 0:
                lines.append(f"| {label} | failed (exit {done.returncode}) | | | | | |")
                continue
            rows = vt.read_rows(os.path.join(out, "statistics.csv"))
            t = read_timings(os.path.join(out, "timings.txt"))
            w = [float(r["wall_seconds"]) for r in rows]
            newton = vt.total(rows[1:], "newton_iterations")
            cg = vt.total(rows[1:], "linear_iterations")
            lines.append(f"| {label} | {newton} | {cg} | {t.get('linear setup', (0, 0))[1]:.2f} | "
                         f"{t.get('linear solve', (0, 0))[1]:.2f} | {(w[3] - w[1]) / 2:.3f} | "
                         f"{(w[3] - w[0]) / 3:.3f} |")
            print(lines[-1], flush=True)
    with open(os.path.join(ROOT, "doc", "amg_settings.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
