#!/usr/bin/env python3
"""Eisenstat-Walker forcing costs no Newton iteration (issue 28).

The bench cantilever (bench/performance/cantilever.prm, Q1, Neo-Hookean,
gravity, CG + AMG) with the inexact-Newton forcing against the fixed
linear tolerance 1e-8 (near-exact solves), under a loose test (|g| <= 1e-6
|g_0|, 1,575 dofs) and a strict one (1e-10, 9,963 dofs; before the forcing
knew the stopping test it took 37 Newton iterations in 10 steps there
against the fixed tolerance's 30, and 25 against 20 under the loose one):

- every step takes no more Newton iterations with the forcing than with
  near-exact solves, and all steps fewer CG iterations;
- both runs pass the stopping test, and their tip displacements differ by
  no more than two solutions within the test may: |u_a - u_b| <=
  (|g_a| + |g_b|) / lambda_min(H) per step, lambda_min(H) >= lambda_min(M)
  / dt^2 >= rho h^3 / (216 dt^2) (the trilinear element mass matrix's
  smallest eigenvalue; the elastic Hessian is positive at these small
  strains), summed over the steps and doubled for the velocity a step
  passes on.
"""

import math

import scene_common as sc

RHO, DT, HEIGHT = 1000.0, 0.01, 0.2


def run(checker, args, work, k, tolerance, forcing, steps):
    label = "k%d_%g_%s" % (k, tolerance, forcing)
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, label, [
        "Mesh/Generator arguments=%d, %d, %d : 0, 0, 0 : 1, 0.2, 0.2 : true"
        % (5 * k, k, k),
        "Nonlinear solver/Tolerance=%g" % tolerance,
        "Nonlinear solver/Absolute tolerance=1e-10",
        "Linear solver/Solver=cg", "Linear solver/Forcing term=" + forcing,
        "Time/End time=%g" % (DT * steps)])
    rows = sc.statistics(out)[1:]
    checker.check(len(rows) == steps and all(r["converged"] == 1
                                             for r in rows),
                  "%s: %d steps, all converged" % (label, len(rows)))
    tip = sc.probe_rows(sc.probes(out))[-1]
    return rows, [tip["ux"], tip["uy"], tip["uz"]]


def compare(checker, args, work, k, tolerance, steps):
    ew, ew_tip = run(checker, args, work, k, tolerance, "eisenstat_walker",
                     steps)
    fixed, fixed_tip = run(checker, args, work, k, tolerance, "fixed", steps)
    what = "k = %d, tolerance %g" % (k, tolerance)
    more = [int(a["step"]) for a, b in zip(ew, fixed)
            if a["newton_iterations"] > b["newton_iterations"]]
    checker.check(not more, "%s: no step takes more Newton iterations with "
                  "the forcing (%d in all) than with fixed 1e-8 (%d); more in "
                  "steps %s" % (what, sc.total(ew, "newton_iterations"),
                                sc.total(fixed, "newton_iterations"), more))
    checker.check(sc.total(ew, "linear_iterations") <
                  sc.total(fixed, "linear_iterations"),
                  "%s: fewer CG iterations with the forcing (%d < %d)" % (
                      what, sc.total(ew, "linear_iterations"),
                      sc.total(fixed, "linear_iterations")))
    h = HEIGHT / k
    lam = RHO * h ** 3 / (216 * DT ** 2)
    bound = 2 * sum((a["gradient_norm"] + b["gradient_norm"]) / lam
                    for a, b in zip(ew, fixed))
    difference = math.dist(ew_tip, fixed_tip)
    print("%s: Newton %d / %d, CG %d / %d (forcing / fixed), tip difference "
          "%.3g m, bound %.3g m" % (
              what, sc.total(ew, "newton_iterations"),
              sc.total(fixed, "newton_iterations"),
              sc.total(ew, "linear_iterations"),
              sc.total(fixed, "linear_iterations"), difference, bound),
          flush=True)
    checker.check(difference <= bound, "%s: tip displacements differ by "
                  "%.3g m <= %.3g m, the stopping test's bound" % (
                      what, difference, bound))


def main():
    p = sc.parser(__doc__, scene=True)
    args = sc.parse(p)
    checker, work = sc.begin("forcing", args)
    compare(checker, args, work, 4, 1e-6, 10)
    compare(checker, args, work, 8, 1e-10, 10)
    checker.finish()


if __name__ == "__main__":
    main()
