#!/usr/bin/python3
"""scene_energy_conservation: implicit midpoint and Newmark conserve the
total energy of a free linear-elastic body (energy_conservation.prm).

Scene: a free plate, linear material (W = 1/2 u^T K u), no loads, a bending
initial velocity, 1000 steps of dt = 0.01 s (omega_max dt ~ 2: the high
modes are resolved by neither scheme, the energy is conserved anyway).

Why it holds (doc/integrators.md). Newmark (beta = 1/4, gamma = 1/2) and
the implicit midpoint rule coincide for a linear system; with
x_{n+1/2} = (x_n + x_{n+1})/2, v_{n+1/2} = (v_n + v_{n+1})/2,
    x_{n+1} - x_n = dt v_{n+1/2},  M (v_{n+1} - v_n) = -dt K x_{n+1/2},
so  1/2 |v_{n+1}|_M^2 - 1/2 |v_n|_M^2 = v_{n+1/2}.M(v_{n+1} - v_n)
    = -(x_{n+1} - x_n).K x_{n+1/2} = -(1/2 |x_{n+1}|_K^2 - 1/2 |x_n|_K^2):
the total energy E = 1/2 |v|_M^2 + 1/2 |x|_K^2 is the same at every step.

Tolerance. The minimizer stops at |g| <= 1e-10 |g_0|; the residual r it
leaves changes the balance above by r.(x_{n+1} - x_n) <= |r| |dx|, and
|g_0| |dx| is at most the energy moved in a step (<= E_0): 1e-10 E_0 per
step, 1e-7 E_0 over 1000 steps; the 12-digit CSV adds 5e-13 E_0. So
|E_n - E_0| <= 1e-7 E_0. (Measured: 0 and 1.6e-11.) Backward Euler on the
same run: every step loses energy (its dissipation 1/2 |v_{n+1} - v_n|_M^2
>= 0, tolerance 1e-10 E_0 per step) and the high modes lose most of it
(E_end < 0.5 E_0; measured 0.26 E_0). BDF2 is L-stable too: it damps the
unresolved modes (E_end < 0.9 E_0; measured 0.44 E_0).
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

N_STEPS = 1000
CONSERVING = ("implicit_midpoint", "newmark")


def run(c, args, work, integrator):
    out = os.path.join(work, integrator)
    result = sc.run(sc.vbe_command(args.vbe, "run", args.scene,
                                   ["Output/Directory=" + out,
                                    "Time/Integrator=" + integrator]),
                    cwd=work)
    sc.require_success(c, result, "vbe run with " + integrator)
    stats = sc.statistics(out)
    c.check(len(stats) == N_STEPS + 1 and
            all(r["retries"] == 0 and r["converged"] == 1 for r in stats[1:]),
            "%s: expected %d converged steps without retries, got %d rows"
            % (integrator, N_STEPS, len(stats) - 1))
    return [r["total_energy"] for r in stats]


def main():
    args = sc.parse(sc.parser(__doc__, scene=True))
    c, work = sc.begin("scene_energy_conservation", args)
    for integrator in CONSERVING:
        E = run(c, args, work, integrator)
        E0 = E[0]
        worst = max(range(len(E)), key=lambda n: abs(E[n] - E0))
        print("%s: largest |E_n - E_0| / E_0 = %.3g at step %d"
              % (integrator, abs(E[worst] - E0) / E0, worst))
        c.check(abs(E[worst] - E0) <= 1e-7 * E0,
                "%s: total energy at step %d is %.12g, E_0 = %.12g "
                "(relative change %.3g > 1e-7)"
                % (integrator, worst, E[worst], E0, abs(E[worst] - E0) / E0))
    E = run(c, args, work, "backward_euler")
    rises = [n for n in range(1, len(E)) if E[n] > E[n - 1] + 1e-10 * E[0]]
    c.check(not rises, "backward_euler: the energy rose at steps %r" % rises[:10])
    print("backward_euler: E_end / E_0 = %.4g" % (E[-1] / E[0]))
    c.check(E[-1] < 0.5 * E[0], "backward_euler: E_end / E_0 = %.4g, expected "
            "< 0.5 (it damps the unresolved modes)" % (E[-1] / E[0]))
    E = run(c, args, work, "bdf2")
    print("bdf2: E_end / E_0 = %.4g" % (E[-1] / E[0]))
    c.check(E[-1] < 0.9 * E[0], "bdf2: E_end / E_0 = %.4g, expected < 0.9 "
            "(L-stable: it damps the unresolved modes)" % (E[-1] / E[0]))
    c.finish()


if __name__ == "__main__":
    main()
