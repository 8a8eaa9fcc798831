#!/usr/bin/python3
"""scene_energy_decay: backward Euler is dissipative (energy_decay.prm).

Scene: clamped Neo-Hookean bar, no gravity, initial velocity (0, 0, A x^2),
small strains, 40 steps. Checks

  * exit 0, every step converged, min_J stays within 1e-2 of 1 (small
    strain, where the elastic energy W is convex);
  * the initial kinetic energy equals 1/2 rho int |v0|^2 = 1/2 rho A^2 b h
    L^5 / 5 (checks the mass matrix and the interpolation of v0);
  * total energy never increases: E[n+1] <= E[n] + tol;
  * backward Euler's energy balance: for convex W and the exact minimizer
    x_{n+1} of E_n(x) = 1/(2 dt^2) |x - x_n - dt v_n|_M^2 + W(x), the
    optimality condition M (v_{n+1} - v_n)/dt = -grad W(x_{n+1}) and
    W(x_n) >= W(x_{n+1}) + grad W(x_{n+1}).(x_n - x_{n+1}) give
        E[n] - E[n+1] >= D_n = 1/2 |v_{n+1} - v_n|_M^2 >= 0,
    and D_n is the inertia term at x_{n+1}, i.e. potential_final -
    elastic_energy. So the loss must be at least D_n - tol;
  * potential_start[n] = E[n-1] (the inertia term at x_n is the kinetic
    energy 1/2 v_n^T M v_n);
  * the energy decays overall, E_end < 0.95 E_0, but is not lost at once,
    E_1 > 0.5 E_0, and it really oscillates: the kinetic energy drops below
    0.1 E_0 near the quarter period while the elastic energy rises above
    0.5 E_0.

Tolerances.
  * Kinetic energy: Q2 interpolates v0 = A x^2 exactly and the 3-point
    Gauss rule integrates |v0|^2 (degree 4 in x) exactly, so the discrete
    1/2 v^T M v equals the integral up to floating-point round-off
    (~1e-15) and the 12-digit CSV output (5e-13): relative 1e-9. (With Q1
    the interpolation error would be O(h^2) ~ 1e-2 and this check would
    need Q2.)
  * Energy monotonicity: the solver stops at |g| <= 1e-9 |g_0|. The inexact
    minimizer adds r.(x_{n+1} - x_n) to the energy balance, |r| <= 1e-9
    |g_0|, and |g_0| |x_{n+1} - x_n| is of the order of the energy moved in
    one step (<= E_0): 1e-9 E_0. On top of it comes the round-off of the
    energies themselves, which at small strain is absolute, not relative:
    psi = mu/2 (F:F - 3) - mu ln J + lambda/2 ln^2 J is evaluated from
    F:F ~ 3 and ln J, so each quadrature point carries |d psi| <~ 6 mu eps
    (nine squares and a logarithm), in total 6 mu eps V for the body
    (1e-11 J here, 2.5e-8 E_0; the line search of newton.cc accepts a
    Newton step that halves |g| within such a round-off band). Two energies
    are compared, so
        tol = 1e-9 E_0 + 2 * 6 mu eps V.
    The dissipation itself is ~ (omega dt)^2 E ~ 1e-2 E per step (measured:
    every step loses > 2e-6 J = 6e-3 E_0), five orders above tol, so an
    integrator that gains energy is caught.
  * The decay bounds: for the first mode (omega dt ~ 0.09) backward Euler
    multiplies the energy by 1/(1 + (omega dt)^2) per step, ~0.72 after 40
    steps (measured: see the printed numbers); 0.95 leaves a wide margin,
    while an energy-conserving or energy-gaining integrator fails it.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

# Must match energy_decay.prm.
A = 0.02              # v_z = A x^2, m/s
L, B, H = 1.0, 0.1, 0.1
RHO = 1000.0
YOUNG, POISSON = 2e6, 0.3
MU = YOUNG / (2 * (1 + POISSON))
EPS = 2.0 ** -52
N_STEPS = 40
TIME_STEP = 0.02
END_TIME = 0.8


def main():
    args = sc.parse(sc.parser(__doc__, scene=True))  # energy_decay.prm
    c, work = sc.begin("scene_energy_decay", args)
    out = os.path.join(work, "output")
    result = sc.run(sc.vbe_command(args.vbe, "run", args.scene,
                                   ["Output/Directory=" + out]), cwd=work)
    sc.require_success(c, result, "vbe run energy_decay.prm")

    stats = sc.statistics(out)
    steps = [int(r["step"]) for r in stats]
    if steps != list(range(len(stats))) or len(stats) < 2:
        c.fatal("statistics.csv has steps %s, expected 0, 1, 2, ..." % steps)
    if not sc.close(stats[-1]["time"], END_TIME, 1e-12, 0):
        c.fatal("the run ended at t = %r, expected End time = %r"
                % (stats[-1]["time"], END_TIME))
    # A small-strain problem that Newton solves in 2 iterations per step: no
    # step may fail. (Failed steps are retried with dt/2, so the energy
    # checks below hold for any sequence of steps; they run regardless.)
    retried = ["step %d (t = %g, dt = %g, %d retries)"
               % (r["step"], r["time"], r["dt"], r["retries"])
               for r in stats[1:] if r["retries"] != 0]
    c.check(not retried and len(stats) == N_STEPS + 1,
            "expected %d steps of dt = %g without retries; got %d steps, "
            "%d with retries: %s" % (N_STEPS, TIME_STEP, len(stats) - 1,
                                     len(retried), "; ".join(retried)))
    for r in stats[1:]:
        c.check(r["converged"] == 1,
                "step %d: converged = %r" % (r["step"], r["converged"]))
    for r in stats:
        n = int(r["step"])
        c.check(abs(r["min_J"] - 1) < 1e-2,
                "step %d: min_J = %.6g; the scene is meant to stay at small "
                "strain (|J - 1| < 1e-2)" % (n, r["min_J"]))
        c.check(r["gravitational_energy"] == 0,
                "step %d: gravitational_energy = %r with Gravity = 0"
                % (n, r["gravitational_energy"]))

    # --- the mass matrix: kinetic energy of v0 -------------------------------
    e0 = stats[0]
    exact = 0.5 * RHO * A ** 2 * B * H * L ** 5 / 5
    c.check(sc.close(e0["kinetic_energy"], exact, 1e-9, 0),
            "step 0: kinetic energy %.12g != 1/2 rho int |v0|^2 = %.12g "
            "(relative difference %.3g > 1e-9)"
            % (e0["kinetic_energy"], exact,
               abs(e0["kinetic_energy"] - exact) / exact))
    c.check(e0["elastic_energy"] == 0,
            "step 0: elastic energy %r of the undeformed bar is not 0"
            % e0["elastic_energy"])
    c.check(sc.close(e0["total_energy"], e0["kinetic_energy"], 1e-12, 0),
            "step 0: total_energy %.12g != kinetic_energy %.12g"
            % (e0["total_energy"], e0["kinetic_energy"]))

    # --- energy balance of every step --------------------------------------
    E = [r["total_energy"] for r in stats]
    E0 = E[0]
    tol = 1e-9 * E0 + 2 * 6 * MU * EPS * (L * B * H)
    worst_gain = -float("inf")
    worst_balance = float("inf")
    for n in range(1, len(stats)):
        r = stats[n]
        c.check(E[n] <= E[n - 1] + tol,
                "step %d: total energy rose from %.12g to %.12g (by %.3g, tol "
                "%.3g)" % (n, E[n - 1], E[n], E[n] - E[n - 1], tol))
        worst_gain = max(worst_gain, E[n] - E[n - 1])
        dissipation = r["potential_final"] - r["elastic_energy"]
        worst_balance = min(worst_balance, E[n - 1] - E[n] - dissipation)
        c.check(dissipation >= -tol,
                "step %d: inertia term 1/2 |v_n+1 - v_n|_M^2 = %.6g < 0"
                % (n, dissipation))
        c.check(E[n - 1] - E[n] >= dissipation - tol,
                "step %d: energy lost %.6g is less than the backward Euler "
                "dissipation 1/2 |v_n+1 - v_n|_M^2 = %.6g (tol %.3g)"
                % (n, E[n - 1] - E[n], dissipation, tol))
        c.check(abs(r["potential_start"] - E[n - 1]) <= tol,
                "step %d: potential_start %.12g != total energy of step %d "
                "%.12g" % (n, r["potential_start"], n - 1, E[n - 1]))
        c.check(r["potential_final"] <= r["potential_predictor"] + tol and
                r["potential_final"] <= r["potential_start"] + tol,
                "step %d: potential_final %.12g above potential_start %.12g or "
                "potential_predictor %.12g" % (n, r["potential_final"],
                                               r["potential_start"],
                                               r["potential_predictor"]))

    c.check(E[-1] < 0.95 * E0,
            "no decay: E_end = %.6g, E_0 = %.6g (ratio %.6f, expected < 0.95)"
            % (E[-1], E0, E[-1] / E0))
    c.check(E[1] > 0.5 * E0,
            "energy lost at once: E_1 = %.6g, E_0 = %.6g (ratio %.6f, expected "
            "> 0.5)" % (E[1], E0, E[1] / E0))
    min_kinetic = min(r["kinetic_energy"] for r in stats)
    max_elastic = max(r["elastic_energy"] for r in stats)
    c.check(min_kinetic < 0.1 * E0 and max_elastic > 0.5 * E0,
            "the bar does not oscillate: min kinetic %.6g, max elastic %.6g, "
            "E_0 %.6g" % (min_kinetic, max_elastic, E0))
    print("measured: KE_0 = %.12g (exact %.12g), E_1/E_0 = %.6f, "
          "E_end/E_0 = %.6f, max step gain %.3g (tol %.3g), min KE/E_0 = "
          "%.4f, max W/E_0 = %.4f, min J = %.8f, min (loss - dissipation) "
          "= %.3g" % (e0["kinetic_energy"], exact, E[1] / E0, E[-1] / E0,
                      worst_gain, tol, min_kinetic / E0, max_elastic / E0,
                      min(r["min_J"] for r in stats), worst_balance))
    c.finish()


if __name__ == "__main__":
    main()
