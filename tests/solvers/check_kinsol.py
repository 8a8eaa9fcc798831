#!/usr/bin/python3
"""kinsol_matches_newton: the KINSOL backend reaches Newton's states.

The default cantilever (coarse 8 x 1 x 1 Q2 mesh, 5 steps of dt = 0.01 s,
KLU, relative_gradient 1e-9) with

  * Nonlinear solver/Backend = newton (the reference),
  * Backend = kinsol, KINSOL/Strategy = linesearch,
  * Backend = kinsol, Strategy = fixed_point, Anderson subspace size = 5,
    Maximum iterations = 200 (a fixed-point iteration converges linearly).

Checks: every run exits 0 and converges every step without retries; each
step of the KINSOL runs ends on the common convergence measure
(gradient_norm <= 1e-9 |g_0|, or the 1e-10 N absolute test, with |g_0| the
initial row of that step in the iteration log); and both KINSOL runs
agree with Newton within solver_common.AGREEMENT = 1e-7 (probes and energies
of every step; derivation in solver_common.py: KINSOL's result is judged by
the same gradient test as Newton's, so the same tau-ball argument holds).
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

TOLERANCE = 1e-9  # default.prm, relative_gradient
LOG = "iterations.csv"
VARIANTS = (
    ("newton", ["Nonlinear solver/Backend=newton"]),
    ("kinsol-linesearch", ["Nonlinear solver/Backend=kinsol",
                           "Nonlinear solver/KINSOL/Strategy=linesearch"]),
    ("kinsol-anderson", ["Nonlinear solver/Backend=kinsol",
                         "Nonlinear solver/KINSOL/Strategy=fixed_point",
                         "Nonlinear solver/KINSOL/Anderson subspace size=5",
                         "Nonlinear solver/Maximum iterations=200"]),
)


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("kinsol_matches_newton", args)
    runs = {}
    for label, extra in VARIANTS:
        run = common.run_vbe(c, args.vbe, args.scene, work, label,
                             [common.COARSE_MESH,
                              "Time/End time=%g" % common.END_TIME,
                              "Nonlinear solver/Tolerance=%g" % TOLERANCE,
                              "Linear solver/Solver=klu"] + extra,
                             iteration_log=LOG)
        if common.check_every_step_converged(c, run, common.N_STEPS):
            runs[label] = run
        print("%s: iterations per step %s, final |g| per step %s"
              % (label, [int(r["newton_iterations"]) for r in run.stats[1:]],
                 ["%.2g" % r["gradient_norm"] for r in run.stats[1:]]),
              flush=True)
    if "newton" not in runs:
        c.fatal("the Newton run failed: nothing to compare with")
    newton = runs["newton"]
    for label in ("kinsol-linesearch", "kinsol-anderson"):
        if label not in runs:
            continue
        run = runs[label]
        # |g_0| of each step: row 0 of the accepted attempt in the log.
        groups = sc.by_attempt(run.log)
        for r in run.stats[1:]:
            n = int(r["step"])
            rows = groups.get((n, int(r["retries"])), [])
            if not c.check(bool(rows) and int(rows[0]["iteration"]) == 0,
                           "%s: step %d: no initial row in the iteration log"
                           % (label, n)):
                continue
            bound = TOLERANCE * rows[0]["gradient_norm"] * (1 + 1e-11)
            c.check(r["gradient_norm"] <= max(bound, 1e-10),
                    "%s: step %d ended at |g| = %.3g N > 1e-9 |g_0| = %.3g N"
                    % (label, n, r["gradient_norm"], bound))
        common.compare_runs(c, newton, run, common.AGREEMENT)
    c.finish()


if __name__ == "__main__":
    main()
