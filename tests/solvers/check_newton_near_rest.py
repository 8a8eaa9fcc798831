#!/usr/bin/python3
"""newton_converges_near_rest: Newton converges when the body is at rest.

Quasi-static runs of compressed_bar.prm (clamped bar, no load, so the
minimizer of every step is the bar at rest, E = 0):

  * snh-second-step: stable_neo_hookean, Hessian projection =
    quadrature_point, End time = 2: step 1 releases the bar from F =
    diag(0.5, 1, 1) to rest (converges, see projection_compressed_bar);
    step 2 starts at that equilibrium (|g| ~ 4e-6 N) and must converge too;
  * snh-near-rest: stable_neo_hookean, projection = quadrature_point,
    starting at u_0 = (-1e-9 x, 0, 0), a strain of 1e-9;
  * nh-release: neo_hookean, projection = quadrature_point, the release of
    compressed_bar.prm itself;
  * fc-near-rest: fixed_corotated, projection = quadrature_point, u_0 =
    (-1e-9 x, 0, 0) (the control: its energy density has no cancelling
    summands at F = I).

Each must exit 0 with every step converged. The minimizations are
solvable: the gradient's round-off floor is ~1e-11 N, below the 1e-10 N
absolute tolerance (fixed_corotated and linear reach 2-3e-11 N; KINSOL's
undamped Newton, Backend = kinsol / Strategy = newton, takes snh-near-rest
from |g| = 4.5e-5 N to 1.1e-11 N in one iteration, and nh-release to
1.9e-11 N). Near rest the energy change of a Newton step, ~|g|^2 / k
~ 1e-14 J, is far below the round-off of E itself: the Neo-Hookean and
stable Neo-Hookean densities are sums of O(mu) terms that cancel at F = I
(mu/2 (I_C - 3) - mu ln J ..., or mu'/2 (I_C - 3) - mu'/2 ln(I_C + 1) +
lambda'/2 (J - alpha)^2 - psi_0), so E carries ~eps mu V ~ 1e-12 J of
noise (E of the bar at rest is printed as -7e-13 J). Newton's line search
then has to accept the full step on the gradient decrease ("within noise"
in newton.cc), and must not estimate that noise from |E| ~ 0 alone.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

LOG = "iterations.csv"
NEAR_REST = "Initial conditions/Initial displacement=-1e-9 * x; 0; 0"
QP = "Nonlinear solver/Hessian projection=quadrature_point"
CASES = (
    ("snh-second-step", ["Materials/Material 0/Model=stable_neo_hookean", QP,
                         "Time/End time=2"], 2),
    ("snh-near-rest", ["Materials/Material 0/Model=stable_neo_hookean", QP,
                       NEAR_REST], 1),
    ("nh-release", ["Materials/Material 0/Model=neo_hookean", QP], 1),
    ("fc-near-rest", ["Materials/Material 0/Model=fixed_corotated", QP,
                      NEAR_REST], 1),
)


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("newton_converges_near_rest", args)
    for label, overrides, n_steps in CASES:
        out = os.path.join(work, label)
        # Not run_vbe: a failed run is reported with its last attempt.
        result = sc.run(common.run_command(args.vbe, args.scene, out,
                                           overrides, LOG), cwd=work)
        run = common.Run(label, out, result)
        if os.path.isfile(os.path.join(out, "statistics.csv")):
            run.load(LOG if os.path.isfile(os.path.join(out, LOG)) else None)
        summary = ""
        if run.log:
            last = run.log[-1]
            gs = [r["gradient_norm"] for r in sc.by_attempt(run.log)[
                int(last["step"]), int(last["attempt"])]]
            summary = ("; last attempt (step %d): %d iterations, |g| %.3g -> "
                       "%.3g N, energy %.3g J"
                       % (int(last["step"]), len(gs) - 1, gs[0], min(gs),
                          last["energy"]))
        ok = c.check(result.returncode == 0,
                     "%s: vbe exited with %d: %s%s"
                     % (label, result.returncode, result.stderr.strip(),
                        summary))
        if ok:
            common.check_every_step_converged(c, run, n_steps)
        print("%s: exit %d%s" % (label, result.returncode, summary),
              flush=True)
    c.finish()


if __name__ == "__main__":
    main()
