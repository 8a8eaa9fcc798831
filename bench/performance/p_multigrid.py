#!/usr/bin/python3
"""The p-multigrid against ML on Q2, on the bench cantilever at 10k, 70k and
526k dofs (Q2 on 5k x k x k cells, k = 4, 8, 16; 3 steps, one rank).
Writes doc/p_multigrid.md.

    /usr/bin/python3 bench/performance/p_multigrid.py     (after scripts/build)

Two kinds of run: with the defaults (Eisenstat-Walker forcing, adaptive
hierarchy reuse), which is what a user gets, and with every solve to the
fixed 1e-8 and a hierarchy built for its own matrix, whose CG counts
measure the preconditioner alone. The default rows are interleaved and the
best of the rounds is kept (this VM's wall times vary by tens of percent).
"""
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
from run import run_vbe, dofs_of  # noqa: E402
from vbe_bench import ROOT, keep_faster, machine_note  # noqa: E402

SIZES = [4, 8, 16]
FRESH = ["Linear solver/Forcing term=fixed", "Linear solver/AMG reuse=interval"]
VARIANTS = [
    ("cg + amg (the Q2 default before)", ["Linear solver/Solver=cg",
                                          "Linear solver/Preconditioner=amg"]),
    ("cg + pmg (default)", []),
    ("cg + amg, fixed 1e-8, fresh", ["Linear solver/Solver=cg",
                                     "Linear solver/Preconditioner=amg"] + FRESH),
    ("cg + pmg, fixed 1e-8, fresh", ["Linear solver/Solver=cg",
                                     "Linear solver/Preconditioner=pmg"] + FRESH),
]
# Settings of the p-multigrid (fresh, fixed 1e-8: CG counts are exact
# numbers, not timings). pmg entry -> value.
SETTINGS = [
    ("default (degree 3, range 15, coarse sweeps 3)", {}),
    ("smoother degree 2", {"P-multigrid smoother degree": "2"}),
    ("smoother degree 4", {"P-multigrid smoother degree": "4"}),
    ("smoothing range 8", {"P-multigrid smoothing range": "8"}),
    ("smoothing range 30", {"P-multigrid smoothing range": "30"}),
    ("coarse sweeps 2", {"P-multigrid coarse sweeps": "2"}),
]


def main():
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        for k in SIZES:
            rounds = 2 if k <= 8 else 1
            for r in range(rounds):
                for label, overrides in VARIANTS:
                    if "fresh" in label and r > 0:
                        continue  # deterministic counts; one run is enough
                    res = run_vbe(k, 2, overrides, 1, out)
                    keep_faster(results, (label, k), res)
                    print(label, k, res.get("seconds_per_step"), res.get("linear"),
                          flush=True)
        settings = {}
        for label, change in SETTINGS:
            for k in SIZES if label.startswith(("default", "coarse")) else SIZES[:2]:
                overrides = ["Linear solver/Solver=cg",
                             "Linear solver/Preconditioner=pmg"] + FRESH + \
                    [f"Linear solver/{e}={v}" for e, v in change.items()]
                res = run_vbe(k, 2, overrides, 1, out)
                settings[(label, k)] = res
                print(label, k, res.get("linear"), flush=True)

    lines = ["# p-multigrid for Q2", "",
             f"Made by `/usr/bin/python3 bench/performance/p_multigrid.py` on "
             f"{machine_note()}: `bench/performance/cantilever.prm` in Q2 with "
             "5k x k x k cells, 3 steps, one rank, 2 threads. 'pmg' smooths the "
             "Q2 Hessian with Chebyshev (Jacobi) and corrects on the Galerkin "
             "Q1 operator with ML (`src/solvers/linear/p_multigrid.cc`); "
             "'amg' is ML on the Q2 matrix. CG its are per Newton iteration; "
             "s/step are steps 2-3, best of 2 interleaved rounds (1 at 526k); "
             "setup and solve are seconds per Newton iteration.", "",
             "| variant | dofs | CG its / Newton | setup s | solve s | s/step | peak RSS MB | tip u_z |",
             "|---|---|---|---|---|---|---|---|"]
    for label, _ in VARIANTS:
        for k in SIZES:
            res = results[(label, k)]
            if res["rc"] != 0:
                lines.append(f"| {label} | {dofs_of(k, 2):,} | failed: {res.get('error')} | | | | | |")
                continue
            it = res["per_iteration"]
            lines.append(
                f"| {label} | {dofs_of(k, 2):,} | {res['linear'] / res['newton']:.1f} | "
                f"{it['linear setup']:.3f} | {it['linear solve']:.3f} | "
                f"{res['seconds_per_step']:.3f} | {res['peak_rss_mb']:.0f} | "
                f"{res['tip'][2]:.12e} |")

    def flatness(label):
        counts = [results[(label, k)]["linear"] / results[(label, k)]["newton"]
                  for k in SIZES if results[(label, k)]["rc"] == 0]
        return max(counts) / min(counts) if counts else float("nan")

    lines += ["", "Growth of the fresh, fixed-tolerance CG counts from "
              f"{dofs_of(SIZES[0], 2):,} to {dofs_of(SIZES[-1], 2):,} dofs "
              "(max / min; the issue's bound is 1.3): "
              f"amg {flatness(VARIANTS[2][0]):.2f}, pmg {flatness(VARIANTS[3][0]):.2f}.", ""]
    speedups = []
    for k in SIZES:
        a, p = results[(VARIANTS[0][0], k)], results[(VARIANTS[1][0], k)]
        if a["rc"] == 0 and p["rc"] == 0:
            speedups.append(f"{dofs_of(k, 2):,} dofs {a['seconds_per_step'] / p['seconds_per_step']:.2f}x")
    lines += ["Default pmg against default amg, s/step: " + ", ".join(speedups) + ".", ""]

    lines += ["## Settings", "",
              "CG iterations per Newton iteration, fixed 1e-8, fresh hierarchy.", "",
              "| pmg setting | " + " | ".join(f"{dofs_of(k, 2):,}" for k in SIZES) + " |",
              "|---|" + "---|" * len(SIZES)]
    for label, _ in SETTINGS:
        cells = []
        for k in SIZES:
            res = settings.get((label, k))
            cells.append("" if res is None else
                         f"{res['linear'] / res['newton']:.1f}" if res["rc"] == 0 else "failed")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    with open(os.path.join(ROOT, "doc", "p_multigrid.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
