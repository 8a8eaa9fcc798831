#!/usr/bin/python3
"""mpi_iterative_two_ranks: iterative solvers and MUMPS give the same run on 2 ranks.

The default cantilever (its own 16 x 2 x 2 Q2 mesh, 2400 dofs, so that ML
builds a real two-level hierarchy, see check_linear_solvers.py; 5 steps of
dt = 0.01 s) with cg + amg, with gmres + ilu and with mumps (each rank
hands MUMPS its own rows of the upper triangle), each on 1 rank and under
`mpirun -np 2 --oversubscribe`. Checks

  * every run: exit 0, every step converged without retries, and the
    Krylov solver iterates (linear_iterations > 2 * newton_iterations;
    MUMPS counts one per Newton iteration);
  * 1 rank vs 2 ranks, for each solver: probe displacements and energies of
    every step agree within solver_common.AGREEMENT = 1e-7 (derivation in
    solver_common.py). The preconditioners are not the same on 2 ranks:
    ILU factors each rank's diagonal block, ML aggregates per rank, so the
    Krylov iterates and counts differ (printed), at the level of the linear
    tolerance 1e-8; every run still stops at |g| <= 1e-9 |g_0| on the true
    gradient, which is what the bound rests on. Exact agreement of the
    Krylov iteration counts is deliberately not asserted.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

SOLVERS = (("cg", "amg"), ("gmres", "ilu"), ("mumps", None))


def main():
    args = common.arguments(__doc__)
    if not args.mpiexec:
        print("--mpiexec is required")
        sys.exit(2)
    c, work = sc.begin("mpi_iterative_two_ranks", args)
    for solver, preconditioner in SOLVERS:
        overrides = ["Time/End time=%g" % common.END_TIME,
                     "Linear solver/Solver=" + solver]
        if preconditioner:
            overrides.append("Linear solver/Preconditioner=" + preconditioner)
        pair = []
        for ranks in (1, 2):
            label = "%s-%s-np%d" % (solver, preconditioner or "direct", ranks)
            run = common.run_vbe(c, args.vbe, args.scene, work, label, overrides,
                                 mpiexec=args.mpiexec, ranks=ranks)
            if common.check_every_step_converged(c, run, common.N_STEPS):
                pair.append(run)
            for r in run.stats[1:]:
                if not preconditioner:
                    c.check(r["linear_iterations"] == r["newton_iterations"],
                            "%s: step %d: %d linear iterations for %d Newton "
                            "iterations (a direct solve counts 1)"
                            % (label, r["step"], r["linear_iterations"],
                               r["newton_iterations"]))
                    continue
                c.check(r["linear_iterations"] > 2 * r["newton_iterations"],
                        "%s: step %d: %d linear iterations for %d Newton "
                        "iterations: the Krylov solver did not iterate"
                        % (label, r["step"], r["linear_iterations"],
                           r["newton_iterations"]))
            print("%s: Newton iterations %s, linear iterations %s"
                  % (label, [int(r["newton_iterations"])
                             for r in run.stats[1:]],
                     [int(r["linear_iterations"]) for r in run.stats[1:]]),
                  flush=True)
        if len(pair) == 2:
            common.compare_runs(c, pair[0], pair[1], common.AGREEMENT)
    c.finish()


if __name__ == "__main__":
    main()
