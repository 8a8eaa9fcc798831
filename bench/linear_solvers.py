#!/usr/bin/python3
"""Linear solvers on the default scene and on a refined version of it:
time per Newton iteration and linear iterations. Writes doc/linear_solvers.md.

    /usr/bin/python3 bench/linear_solvers.py      (after scripts/build)
"""
import os
import tempfile

from vbe_bench import ROOT, machine_note, run, totals

SOLVERS = [
    ("klu", "amg"), ("mumps", "amg"),
    ("cg", "amg"), ("gmres", "amg"), ("cg", "ic"), ("gmres", "ilu"),
    ("cg", "ssor"), ("cg", "jacobi"),
]
ALL = [s for s in SOLVERS]
# One-level preconditioners (IC, SSOR, Jacobi) need thousands of CG
# iterations on the refined mesh: a first attempt with cg+ic ran for more
# than 10 minutes, so the refined case keeps the scalable ones.
SCALABLE = [("klu", "amg"), ("mumps", "amg"), ("cg", "amg"), ("gmres", "amg"),
            ("gmres", "ilu")]
CASES = [
    ("default, 16x2x2 Q2 (2475 dofs)", ["Mesh/Global refinements=0"], ALL),
    ("refined, 32x4x4 Q2 (15795 dofs)", ["Mesh/Global refinements=1",
                                         "Time/End time=0.05"], SCALABLE),
]


def main():
    scene = os.path.join(ROOT, "parameters", "default.prm")
    lines = ["# Linear solvers on the default scene", "",
             "Made by `/usr/bin/python3 bench/linear_solvers.py` on "
             f"{machine_note()}, 1 MPI rank, OpenBLAS (serial). Each run is "
             "the default cantilever (Newton, relative gradient 1e-9); the "
             "default case runs 0.2 s (20 steps), the refined one 0.05 s "
             "(5 steps). Iterative solvers: relative tolerance 1e-8 with the "
             "default Eisenstat-Walker forcing and adaptive AMG reuse "
             "(doc/solvers.md); `linear solve` is setup (factorization, "
             "preconditioner) plus solve.", ""]
    with tempfile.TemporaryDirectory() as tmp:
        for title, case, solvers in CASES:
            lines += [f"## {title}", "",
                      "| solver | preconditioner | Newton its | linear its / Newton it "
                      "| linear solve s / Newton it | assembly s / Newton it | total s | rel. end-energy difference vs klu (12-digit CSV) |",
                      "|---|---|---|---|---|---|---|---|"]
            reference = None
            for solver, prec in solvers:
                out = os.path.join(tmp, f"{solver}-{prec}")
                rows, timing, rc = run(scene, ["Time/End time=0.2"] + case + [
                    "Linear solver/Maximum iterations=2000",
                    f"Linear solver/Solver={solver}",
                    f"Linear solver/Preconditioner={prec}"], out)
                t = totals(rows)
                tip = [float(rows[-1][k]) for k in ("total_energy",)]
                if reference is None:
                    reference = tip
                diff = abs(tip[0] - reference[0]) / max(abs(reference[0]), 1e-300)
                n = max(t["newton"], 1)
                lin = sum(timing.get(s, (0, 0.0))[1] for s in ("linear setup", "linear solve"))
                asm = timing.get("assembly", (0, 0.0))[1]
                status = "" if rc == 0 else " (failed)"
                lines.append(
                    f"| {solver} | {prec if solver in ('cg', 'gmres') else '-'} | "
                    f"{t['newton']}{status} | {t['linear'] / n:.1f} | {lin / n:.4f} | "
                    f"{asm / n:.4f} | {t['wall']:.2f} | {diff:.1e} |")
            lines.append("")
    with open(os.path.join(ROOT, "doc", "linear_solvers.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
