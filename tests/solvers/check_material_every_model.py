#!/usr/bin/python3
"""material_every_model_runs: the default cantilever runs with every model.

Runs parameters/default.prm on the coarse 8 x 1 x 1 Q2 mesh for 5 steps of
dt = 0.01 s with Materials/Material 0/Model = each of linear, stvk,
neo_hookean, stable_neo_hookean, fixed_corotated, and checks for each

  * exit 0 and 5 recorded steps, every one converged without retries,
    min_J > 0, finite energies;
  * the bar starts to sag: the tip u_z < 0 and decreasing every step;
  * the energy went down in step 1 (gravity acts on the bar at rest):
    total_energy[1] < 0 = total_energy[0];
  * for the linear model E_n is quadratic, so a single Newton step (an
    exact linear solve with KLU) is the minimizer: 1 iteration per step;
  * fallback counters are 0: in 5 short steps of dt = 0.01 the inertia term
    M / dt^2 keeps every Hessian positive definite, so Newton's direction
    is always a descent direction.

No tolerances are involved except the solver's own convergence test.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

MODELS = ("linear", "stvk", "neo_hookean", "stable_neo_hookean",
          "fixed_corotated")
N_STEPS = 5
TIME_STEP = 0.01  # of default.prm


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("material_every_model_runs", args)
    for model in MODELS:
        run = common.run_vbe(c, args.vbe, args.scene, work, model,
                             [common.COARSE_MESH,
                              "Time/End time=%g" % (N_STEPS * TIME_STEP),
                              "Materials/Material 0/Model=" + model])
        if not common.check_every_step_converged(c, run, N_STEPS):
            continue
        tip = run.probes[0]
        for a, b in zip(tip, tip[1:]):
            c.check(b["uz"] < 0 and b["uz"] < a["uz"],
                    "%s: tip u_z %.6g at step %d, %.6g at step %d: expected "
                    "negative and decreasing" % (model, a["uz"], a["step"],
                                                 b["uz"], b["step"]))
        c.check(run.stats[1]["total_energy"] < 0.0,
                "%s: total energy after step 1 = %.6g, expected < 0"
                % (model, run.stats[1]["total_energy"]))
        for r in run.stats[1:]:
            for key in common.FALLBACK_KEYS:
                c.check(r[key] == 0, "%s: step %d: %s = %d, expected 0"
                        % (model, r["step"], key, r[key]))
            if model == "linear":
                c.check(r["newton_iterations"] == 1,
                        "linear: step %d took %d Newton iterations; E_n is "
                        "quadratic, one exact Newton step minimizes it"
                        % (r["step"], r["newton_iterations"]))
        print("%s: tip u_z after %d steps = %.9g m, min_J = %.6f, "
              "iterations per step %s" %
              (model, N_STEPS, tip[-1]["uz"],
               min(r["min_J"] for r in run.stats),
               [int(r["newton_iterations"]) for r in run.stats[1:]]),
              flush=True)
    c.finish()


if __name__ == "__main__":
    main()
