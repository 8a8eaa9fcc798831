#!/usr/bin/env python3
"""Matrix-free Newton gives the assembled Hessian's answer (issue 28).

Newton on the matrix-free tangent (Linear solver/Matrix free = on) and on
the assembled Hessian stop by the same test, so their answers may differ
by what two iterates within the test may: per step |u_a - u_b| <= (|g_a| +
|g_b|) / lambda_min(H), lambda_min(H) >= lambda_min(M) / dt^2 (the elastic
Hessian is positive at these strains) and lambda_min(M) >= rho hx hy hz
mu^3 with mu = 0.0804, the smallest eigenvalue of the 1D quadratic element
mass matrix h/30 [4 2 -1; 2 16 2; -1 2 4] over h (eigenvalues of
[[3, 2], [4, 16]] / 30 and 1/6); summed over the steps and doubled for the
velocity a step passes on. Checked on

- the bench cantilever (bench/performance/cantilever.prm) at Q2, 9,963
  dofs, 3 steps: matrix-free on 1, 2 and 3 ranks against the assembled
  Hessian with its p-multigrid on one rank, and the same mesh made as two
  refinements of 5 x 1 x 1 (the multigrid's geometric levels) on 1 and 2
  ranks against the same;
- the default scene (parameters/default.prm, Q2, KLU as shipped) for 20
  steps: matrix-free CG against the shipped KLU answer;

the momenta (the mass applied matrix-free against the mass matrix) within
the same bound carried through M; and 'on' where it cannot apply (a direct solver, the kinsol backend, lumped
mass) stops in one line naming the entry and the reason, exit 1 or 2,
before any step.
"""

import math
import os

import scene_common as sc

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
MU = 0.0804  # lambda_min of the 1D Q2 element mass matrix / h


def bound(rows_a, rows_b, rho, cell, dt):
    lam = rho * cell[0] * cell[1] * cell[2] * MU ** 3 / dt ** 2
    return 2 * sum((a["gradient_norm"] + b["gradient_norm"]) / lam
                   for a, b in zip(rows_a, rows_b))


def run(checker, args, scene, work, label, sets, ranks=1):
    out, result = sc.run_scene(checker, args.vbe, scene, work, label, sets,
                               ranks=ranks, mpiexec=args.mpiexec)
    rows = sc.statistics(out)[1:]
    checker.check(all(r["converged"] == 1 for r in rows),
                  "%s: %d steps, all converged" % (label, len(rows)))
    tip = sc.probe_rows(sc.probes(out))[-1]
    return rows, [tip["ux"], tip["uy"], tip["uz"]], result.stdout


def compare(checker, what, a, b, rho, cell, dt, volume):
    rows_a, tip_a, _ = a
    rows_b, tip_b, _ = b
    checker.check(len(rows_a) == len(rows_b) and len(rows_a) > 0,
                  "%s: the same steps (%d, %d)" % (what, len(rows_a),
                                                  len(rows_b)))
    difference = math.dist(tip_a, tip_b)
    limit = bound(rows_a, rows_b, rho, cell, dt)
    print("%s: tip difference %.3g m, bound %.3g m; Newton %d / %d, CG %d / %d"
          % (what, difference, limit, sc.total(rows_a, "newton_iterations"),
             sc.total(rows_b, "newton_iterations"),
             sc.total(rows_a, "linear_iterations"),
             sc.total(rows_b, "linear_iterations")), flush=True)
    checker.check(difference <= limit, "%s: tips differ by %.3g m <= %.3g m,"
                  " the stopping test's bound" % (what, difference, limit))
    # The momenta t^T M v (matrix-free: MassOperator; assembled: the mass
    # matrix): by Cauchy-Schwarz in M, |p_a - p_b| <= sqrt(t^T M t)
    # sqrt(lambda_max(M)) |v_a - v_b|, t^T M t = rho V, lambda_max(M) <=
    # |M|_inf <= 16 rho V_cell (8 cells at a node, sum_j |N_j| < 2 for Q2),
    # |v_a - v_b| <= 2 limit / dt.
    scale = math.sqrt(rho * volume * 16 * rho * cell[0] * cell[1] * cell[2])
    p_limit = scale * 2 * limit / dt
    p_difference = math.dist(
        [rows_a[-1]["momentum_" + c] for c in "xyz"],
        [rows_b[-1]["momentum_" + c] for c in "xyz"])
    checker.check(p_difference <= p_limit, "%s: momenta differ by %.3g <= "
                  "%.3g kg m/s" % (what, p_difference, p_limit))


def cantilever(checker, args, work):
    scene = os.path.join(ROOT, "bench", "performance",
                         "cantilever.prm")
    common = ["Discretization/Finite element degree=2",
              "Mesh/Generator arguments=20, 4, 4 : 0, 0, 0 : 1, 0.2, 0.2 : true",
              "Nonlinear solver/Tolerance=1e-10",
              "Nonlinear solver/Absolute tolerance=1e-12",
              "Linear solver/Solver=cg", "Output/Quiet=false"]
    assembled = run(checker, args, scene, work, "assembled",
                    common + ["Linear solver/Matrix free=off",
                              "Linear solver/Preconditioner=pmg"])
    checker.check("cg+pmg" in assembled[2], "the assembled run says cg+pmg")
    cell = (1 / 20, 0.2 / 4, 0.2 / 4)
    for ranks in (1, 2, 3):
        mf = run(checker, args, scene, work, "matrix_free_np%d" % ranks,
                 common + ["Linear solver/Matrix free=on"], ranks)
        checker.check("cg+matrix-free pmg" in mf[2],
                      "np %d: the header says cg+matrix-free pmg" % ranks)
        compare(checker, "cantilever Q2, matrix-free np %d vs assembled"
                % ranks, mf, assembled, 1000.0, cell, 0.01, 0.04)
    # The same mesh as two refinements of 5 x 1 x 1: the multigrid goes
    # down them at Q2 (Matrix free mesh levels, the default).
    refined = [s for s in common if not s.startswith("Mesh/")] + [
        "Mesh/Generator arguments=5, 1, 1 : 0, 0, 0 : 1, 0.2, 0.2 : true",
        "Mesh/Global refinements=2", "Linear solver/Matrix free=on"]
    for ranks in (1, 2):
        mf = run(checker, args, scene, work, "mesh_levels_np%d" % ranks,
                 refined, ranks)
        checker.check("cg+matrix-free pmg (2 coarser mesh levels)" in mf[2],
                      "np %d: the header names the 2 coarser mesh levels"
                      % ranks)
        compare(checker, "cantilever Q2 refined from 5 x 1 x 1, matrix-free "
                "with mesh levels np %d vs assembled" % ranks, mf, assembled,
                1000.0, cell, 0.01, 0.04)


def default_scene(checker, args, work):
    scene = os.path.join(ROOT, "parameters", "default.prm")
    short = ["Time/End time=0.2", "Output/Interval=0"]
    shipped = run(checker, args, scene, work, "default_klu", short)
    mf = run(checker, args, scene, work, "default_matrix_free",
             short + ["Linear solver/Solver=cg",
                      "Linear solver/Matrix free=on"])
    compare(checker, "default scene, matrix-free CG vs shipped KLU", mf,
            shipped, 1000.0, (1 / 16, 0.1 / 2, 0.1 / 2), 0.01, 0.01)


def refusals(checker, args, work):
    scene = os.path.join(ROOT, "parameters", "default.prm")
    cases = [("a direct solver", ["Linear solver/Solver=klu"], "Solver = cg"),
             ("kinsol", ["Linear solver/Solver=cg",
                         "Nonlinear solver/Backend=kinsol"], "newton"),
             ("lumped mass", ["Linear solver/Solver=cg",
                              "Discretization/Lumped mass=true"], "lumped")]
    for what, sets, reason in cases:
        out = os.path.join(work, "refused_" + what.replace(" ", "_"))
        result = sc.run(sc.vbe_command(args.vbe, "run", scene, sets + [
            "Linear solver/Matrix free=on", "Output/Directory=" + out]), work)
        text = result.stderr + result.stdout
        checker.check(result.returncode in (1, 2) and
                      "Linear solver/Matrix free" in text and reason in text,
                      "%s: 'on' refused naming the entry and '%s' (exit %d)"
                      % (what, reason, result.returncode))
        checker.check(not os.path.exists(os.path.join(out, "statistics.csv"))
                      or len(sc.statistics(out)) <= 1,
                      "%s: no step was taken" % what)


def main():
    p = sc.parser(__doc__)
    p.add_argument("--mpiexec", required=True)
    args = sc.parse(p)
    checker, work = sc.begin("matrix_free", args)
    cantilever(checker, args, work)
    default_scene(checker, args, work)
    refusals(checker, args, work)
    checker.finish()


if __name__ == "__main__":
    main()
