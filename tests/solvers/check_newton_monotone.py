#!/usr/bin/python3
"""newton_monotone_energy: Newton's iterates never raise the energy.

Runs Newton with an iteration log (Nonlinear solver/Iteration log) on

  * the default cantilever (coarse 8 x 1 x 1 Q2 mesh, 10 steps of dt =
    0.01 s: dynamic, large rotations building up);
  * compressed_bar.prm (quasi-static release from F = diag(0.5, 1, 1)) with
    stable_neo_hookean and Hessian projection = none: the exact Hessian is
    indefinite at the start, so this run goes through the fallback chain
    (a projected direction) and through long backtracking;
  * compressed_bar.prm with fixed_corotated and projection = element;

and checks, for every (step, attempt) of every log, failed attempts
included (their iterates were accepted by the same line search):

  * the iterations are numbered 0, 1, 2, ... (0 = the initial guess);
  * every direction is one of newton, projected, regularized, gradient;
  * the energy never rises beyond round-off:
        energy[k+1] <= energy[k] + 1e-10 |energy[k]|.
    The Armijo condition E(x + a dx) <= E(x) + c a g.dx with g.dx < 0 makes
    every accepted step a strict decrease; near the minimum newton.cc also
    accepts a full step that halves |g| and raises E by no more than its
    round-off band, 100 eps times the summed absolute size of the pieces of
    E (logged per iteration as energy_noise). The allowance is the larger of
    that band and 1e-10 |E| (the CSV's 12 significant digits add
    <= 1e-12 |E|).
  * the accepted attempt's last energy is potential_final of
    statistics.csv (relative 1e-11, the CSV rounding).
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

LOG = "iterations.csv"
ROUND_OFF = 1e-10


def main():
    args = common.arguments(__doc__, lambda p: p.add_argument(
        "--bar", required=True, help="compressed_bar.prm"))
    c, work = sc.begin("newton_monotone_energy", args)
    cases = [
        ("cantilever", args.scene, [common.COARSE_MESH, "Time/End time=0.1"],
         10),
        ("bar-snh-none", args.bar,
         ["Materials/Material 0/Model=stable_neo_hookean",
          "Nonlinear solver/Hessian projection=none"], 1),
        ("bar-fc-element", args.bar,
         ["Materials/Material 0/Model=fixed_corotated",
          "Nonlinear solver/Hessian projection=element"], 1),
    ]
    for label, scene, overrides, n_steps in cases:
        run = common.run_vbe(c, args.vbe, scene, work, label,
                             overrides + ["Nonlinear solver/Backend=newton"],
                             iteration_log=LOG)
        if not common.check_every_step_converged(c, run, n_steps):
            continue
        groups = sc.by_attempt(run.log)
        c.check(sorted({s for s, _ in groups}) == list(range(1, n_steps + 1)),
                "%s: the iteration log has steps %s, expected 1..%d"
                % (label, sorted({s for s, _ in groups}), n_steps))
        worst, where, count = -float("inf"), None, 0
        for (step, attempt), rows in sorted(groups.items()):
            its = [int(r["iteration"]) for r in rows]
            c.check(its == list(range(len(rows))),
                    "%s: step %d attempt %d: iterations %s, expected 0..%d"
                    % (label, step, attempt, its, len(rows) - 1))
            for r in rows:
                c.check(r["direction"] in common.DIRECTIONS,
                        "%s: step %d iteration %d: direction %r"
                        % (label, step, r["iteration"], r["direction"]))
            e = [r["energy"] for r in rows]
            for k in range(len(e) - 1):
                count += 1
                # The line search's own round-off band (100 eps times the
                # summed size of E's pieces), logged as energy_noise.
                allowed = max(ROUND_OFF * abs(e[k]),
                              float(rows[k + 1].get("energy_noise", 0.0)))
                excess = (e[k + 1] - e[k]) / max(abs(e[k]), 1e-300)
                if excess > worst:
                    worst, where = excess, (step, attempt, k + 1)
                c.check(e[k + 1] <= e[k] + allowed,
                        "%s: step %d attempt %d: the energy rose from %.12g "
                        "to %.12g at iteration %d (by %.3g > %.3g, direction "
                        "%s)" % (label, step, attempt, e[k], e[k + 1], k + 1,
                                 e[k + 1] - e[k], allowed,
                                 rows[k + 1]["direction"]))
        for r in run.stats[1:]:
            rows = groups.get((int(r["step"]), int(r["retries"])), [])
            if rows:
                c.check(sc.close(rows[-1]["energy"], r["potential_final"],
                                 1e-11, 1e-300),
                        "%s: step %d: last logged energy %.12g != "
                        "potential_final %.12g" % (label, r["step"],
                                                   rows[-1]["energy"],
                                                   r["potential_final"]))
        directions = sorted({r["direction"] for r in run.log})
        print("%s: %d accepted iterations checked, directions %s, largest "
              "relative change (E[k+1] - E[k]) / |E[k]| = %.3g at (step, "
              "attempt, iteration) %s" % (label, count, directions, worst,
                                          where), flush=True)
    c.finish()


if __name__ == "__main__":
    main()
