#!/usr/bin/python3
"""linear_solvers_same_state: every linear solver gives the same run.

The default cantilever (its own 16 x 2 x 2 Q2 mesh, 5 steps of dt = 0.01 s,
Newton, relative_gradient 1e-9) solved with Linear solver/Solver = klu,
mumps (also with the projected Hessian, MUMPS' positive definite mode),
cg + amg (adaptive hierarchy reuse with Eisenstat-Walker forcing,
the default, and a fresh hierarchy every iteration with fixed forcing),
auto (cg + amg at this size), gmres + ilu and cg + jacobi (Relative
tolerance 1e-8, the default). Not the coarse 8 x 1 x 1 mesh of the other tests: its 459 dofs
are below ML's coarse-grid size (2000 in deal.II's PreconditionAMG), so
there AMG is a direct solve and CG stops after 1 iteration; with 2400 dofs
the hierarchy has two levels (measured ~17 CG iterations per solve). Checks

  * every run: exit 0, every step converged without retries;
  * the iterative solvers really iterate (linear_iterations > 2 *
    newton_iterations in every step), the direct ones count one
    "iteration" per Newton step;
  * probe displacements and energies of every step agree with the KLU run
    within solver_common.AGREEMENT = 1e-7 (relative to the largest probe
    displacement / to the energy scale of the step); the derivation from
    the Newton tolerance 1e-9 and the linear tolerance 1e-8 is in
    solver_common.py.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

# (label, solver, preconditioner, extra overrides). cg-amg is the default
# iterative setting (adaptive AMG reuse, Eisenstat-Walker forcing);
# cg-amg-rebuild is the wave-1 one (fresh hierarchy every Newton iteration,
# fixed forcing), so reuse and forcing must give the same run; auto resolves
# to cg + amg on these 2475 dofs.
SOLVERS = (("klu", "klu", None, []), ("mumps", "mumps", None, []),
           # Projected Hessian: MUMPS in its positive definite mode (SYM = 1).
           ("mumps-spd", "mumps", None,
            ["Nonlinear solver/Hessian projection=quadrature_point"]),
           ("cg-amg", "cg", "amg", []),
           ("cg-amg-rebuild", "cg", "amg",
            ["Linear solver/AMG reuse=interval",
             "Linear solver/AMG rebuild interval=1",
             "Linear solver/Forcing term=fixed"]),
           ("auto", "auto", "amg", []),
           ("gmres-ilu", "gmres", "ilu", []), ("cg-jacobi", "cg", "jacobi", []))
LINEAR_TOLERANCE = 1e-8


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("linear_solvers_same_state", args)
    runs = []
    for label, solver, preconditioner, extra in SOLVERS:
        overrides = ["Time/End time=%g" % common.END_TIME,
                     "Linear solver/Solver=" + solver,
                     "Linear solver/Relative tolerance=%g" % LINEAR_TOLERANCE]
        overrides += extra
        if preconditioner:
            overrides.append("Linear solver/Preconditioner=" + preconditioner)
        run = common.run_vbe(c, args.vbe, args.scene, work, label, overrides)
        if not common.check_every_step_converged(c, run, common.N_STEPS):
            continue
        for r in run.stats[1:]:
            if preconditioner:
                c.check(r["linear_iterations"] > 2 * r["newton_iterations"],
                        "%s: step %d: %d linear iterations for %d Newton "
                        "iterations" % (label, r["step"],
                                        r["linear_iterations"],
                                        r["newton_iterations"]))
            else:
                c.check(r["linear_iterations"] == r["newton_iterations"],
                        "%s: step %d: %d linear iterations for %d Newton "
                        "iterations (a direct solve counts 1)"
                        % (label, r["step"], r["linear_iterations"],
                           r["newton_iterations"]))
        print("%s: Newton iterations %d, linear iterations %d"
              % (label, sum(r["newton_iterations"] for r in run.stats),
                 sum(r["linear_iterations"] for r in run.stats)), flush=True)
        runs.append(run)
    if runs and runs[0].label == "klu":
        for run in runs[1:]:
            common.compare_runs(c, runs[0], run, common.AGREEMENT)
    else:
        c.check(False, "the KLU run failed: nothing to compare with")
    c.finish()


if __name__ == "__main__":
    main()
