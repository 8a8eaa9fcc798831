#!/usr/bin/python3
"""projection_compressed_bar: release of a bar compressed to half its length.

Scene tests/solvers/compressed_bar.prm: the clamped bar starts at
F = diag(0.5, 1, 1) and is released in one quasi-static step (the minimizer
of the elastic energy is the bar at rest). For stable_neo_hookean and
fixed_corotated, each with Hessian projection = none, quadrature_point and
element, checks

  * the initial state: min_J = 0.5 and the elastic energy is psi(diag(0.5,
    1, 1)) * V exactly (Q2 interpolates u_0 = (-0.5 x, 0, 0) exactly, F is
    constant, so quadrature is exact): relative 1e-9 (12-digit CSV and
    round-off are ~1e-12);
  * exit 0, the step converged without retries;
  * with a projection (quadrature_point, element) the projected Hessian is
    positive definite (positive semi-definite elastic part + the clamp), so
    every Newton direction is a descent direction: all fallback counters 0;
  * with projection = none the exact Hessian at the compressed start is
    indefinite. For stable_neo_hookean the fallback chain is used at least
    once (projected + regularized + gradient fallbacks > 0; measured: one
    projected fallback at iteration 7 of 11). For fixed_corotated the run
    converges without any fallback (measured: 5 Newton iterations, every
    KLU direction of the indefinite Hessian happened to be a descent
    direction), so only convergence is asserted there and the counters are
    printed;
  * in every run the iteration log agrees with the counters: the number of
    iterations whose direction is projected / regularized / gradient equals
    projected_fallbacks / regularized_fallbacks / gradient_fallbacks;
  * the bar is back at rest: |elastic energy| <= 1e-9 E_0, |u_tip| <= 1e-4 *
    0.5 m (the initial tip displacement), |min_J - 1| <= 1e-6.

Tolerances of the final state. The step stops at |g| <= 1e-9 |g_0| (|g_0|
~ 1e4 N here, so |g| <= ~1e-5 N). Near rest E is quadratic, E ~ 1/2 e^T K e
with g = K e, so |e| <= |g| / lambda_min(K) and E <= |g|^2 / (2 lambda_min).
lambda_min of the clamped bar (its first bending mode: tip stiffness 3 EI /
L^3 = 50 N/m, spread over the dofs) is >~ 1 N/m, giving |e| <= 1e-5 m
(2e-5 of the initial 0.5 m, bound 1e-4) and E <= 1e-10 J; on top of that
E carries the round-off of its summands, eps * mu V ~ 1e-12 J (measured
E_end ~ -7e-13 J for stable Neo-Hookean). 1e-9 E_0 ~ 3e-6 J bounds both
with a wide margin; a solver that stalls half way (E ~ E_0 / 100) fails.
"""

import math
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

# Of compressed_bar.prm.
YOUNG, NU, VOLUME, TIP_U0 = 2e6, 0.3, 0.01, 0.5
LOG = "iterations.csv"


def initial_energy(model):
    """psi(F) V for F = diag(0.5, 1, 1) (see material docs in vbe
    parameters)."""
    mu = YOUNG / (2 * (1 + NU))
    lam = YOUNG * NU / ((1 + NU) * (1 - 2 * NU))
    if model == "fixed_corotated":
        # R = I for a symmetric positive F: |F - I|^2 = 0.25, (J - 1)^2 = 0.25
        return VOLUME * (mu * 0.25 + lam / 2 * 0.25)
    mu_s = 4.0 / 3.0 * mu
    lam_s = lam + 5.0 / 6.0 * mu
    alpha = 1 + 3 * mu_s / (4 * lam_s)

    def psi(ic, j):
        return (mu_s / 2 * (ic - 3) + lam_s / 2 * (j - alpha) ** 2
                - mu_s / 2 * math.log(ic + 1))
    return VOLUME * (psi(2.25, 0.5) - psi(3.0, 1.0))


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("projection_compressed_bar", args)
    for model in ("stable_neo_hookean", "fixed_corotated"):
        for projection in ("none", "quadrature_point", "element"):
            label = "%s-%s" % (model, projection)
            run = common.run_vbe(
                c, args.vbe, args.scene, work, label,
                ["Materials/Material 0/Model=" + model,
                 "Nonlinear solver/Hessian projection=" + projection],
                iteration_log=LOG)
            row0 = run.stats[0]
            e0 = initial_energy(model)
            c.check(sc.close(row0["elastic_energy"], e0, 1e-9, 0),
                    "%s: initial elastic energy %.12g J, expected psi(F) V "
                    "= %.12g J" % (label, row0["elastic_energy"], e0))
            c.check(sc.close(row0["min_J"], 0.5, 1e-9, 0),
                    "%s: initial min_J = %.12g, expected 0.5"
                    % (label, row0["min_J"]))
            if not common.check_every_step_converged(c, run, 1):
                continue
            last = run.stats[-1]
            counters = {k: int(last[k]) for k in common.FALLBACK_KEYS}

            # Counters against the iteration log.
            directions = [r["direction"] for r in run.log]
            c.check(all(d in common.DIRECTIONS for d in directions),
                    "%s: unknown directions in the iteration log: %s"
                    % (label, sorted(set(directions)
                                     - set(common.DIRECTIONS))))
            for key, name in zip(common.FALLBACK_KEYS,
                                 ("projected", "regularized", "gradient")):
                logged = sum(1 for r in run.log if r["direction"] == name
                             and int(r["iteration"]) > 0)
                c.check(logged == counters[key],
                        "%s: the iteration log has %d '%s' directions, "
                        "statistics.csv says %s = %d"
                        % (label, logged, name, key, counters[key]))

            if projection != "none":
                c.check(sum(counters.values()) == 0,
                        "%s: fallbacks %s with a projected (positive "
                        "definite) Hessian, expected none" % (label, counters))
            elif model == "stable_neo_hookean":
                c.check(sum(counters.values()) > 0,
                        "%s: no fallback at all (%s) although the exact "
                        "Hessian at F = diag(0.5, 1, 1) is indefinite "
                        "(measured: 1 projected fallback)" % (label, counters))

            e_end = last["elastic_energy"]
            c.check(abs(e_end) <= 1e-9 * e0,
                    "%s: elastic energy at the end %.3g J, expected |E| <= "
                    "1e-9 E_0 = %.3g J (back at rest)" % (label, e_end,
                                                          1e-9 * e0))
            tip = run.final_probe(0)
            tip_u = math.sqrt(sum(tip[k] ** 2 for k in run.components()))
            c.check(tip_u <= 1e-4 * TIP_U0,
                    "%s: tip displacement at the end %.3g m, expected <= "
                    "%.3g m (back at rest)" % (label, tip_u, 1e-4 * TIP_U0))
            c.check(abs(last["min_J"] - 1) <= 1e-6,
                    "%s: min_J at the end %.12g, expected 1 within 1e-6"
                    % (label, last["min_J"]))
            print("%s: %d iterations, fallbacks %s, feasibility cuts %d, "
                  "E_end = %.3g J (E_0 = %.6g J), |u_tip| = %.3g m"
                  % (label, last["newton_iterations"], counters,
                     last["feasibility_cuts"], e_end, e0, tip_u), flush=True)
    c.finish()


if __name__ == "__main__":
    main()
