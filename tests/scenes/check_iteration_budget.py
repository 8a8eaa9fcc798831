#!/usr/bin/python3
"""scene_iteration_budget: Newton with a fixed budget of iterations per step.

  * linear: on a linear-elastic cantilever (quadratic potential, direct
    solver) one Newton step from any guess lands on the minimizer, so
    `Iteration budget = 1` must give the converged run's probes (relative
    1e-9) at every step, and every step converges within the budget
    (converged = 1);
  * budget: on the Neo-Hookean default cantilever with a tight tolerance
    (1e-12, relative), which takes 3-4 iterations per step, a budget of 1
    is exhausted at every step: each step is accepted (the run completes,
    no retries), has newton_iterations = 1 and converged = 0 in
    statistics.csv, and the trajectory differs from the converged one
    (the budget really cut the iterations);
  * KINSOL with a budget is bad input (one line naming the entry, exit 2).
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

COMMON = ["Mesh/Generator arguments=8, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true",
          "Time/End time=0.05", "Output/Quiet=true", "Output/Interval=0",
          "Linear solver/Solver=klu"]


def run(c, vbe, scene, work, label, extra):
    out, _ = sc.run_scene(c, vbe, scene, work, label, COMMON + extra)
    return sc.statistics(out), sc.probes(out)


def main():
    args = sc.parse(sc.parser(__doc__, scene=True))  # parameters/default.prm
    vbe, scene = args.vbe, args.scene
    c, work = sc.begin("scene_iteration_budget", args)

    linear = ["Materials/Material 0/Model=linear",
              "Nonlinear solver/Tolerance=1e-12"]
    s_conv, p_conv = run(c, vbe, scene, work, "linear_converged", linear)
    s_one, p_one = run(c, vbe, scene, work, "linear_budget1",
                       linear + ["Nonlinear solver/Iteration budget=1"])
    largest = max(abs(r[k]) for r in p_conv for k in ("ux", "uy", "uz"))
    for a, b in zip(p_conv, p_one):
        for k in ("ux", "uy", "uz"):
            c.check(abs(a[k] - b[k]) <= 1e-9 * largest,
                    "linear, step %d probe %d %s: budget 1 %r, converged %r"
                    % (a["step"], a["probe"], k, b[k], a[k]))
    for r in s_one[1:]:
        c.check(r["newton_iterations"] == 1 and r["converged"] == 1,
                "linear, step %d: %d iterations, converged %d (one Newton "
                "step solves a quadratic)" % (r["step"], r["newton_iterations"],
                                              r["converged"]))

    tight = ["Nonlinear solver/Tolerance=1e-12"]
    s_full, p_full = run(c, vbe, scene, work, "neo_hookean_converged", tight)
    s_cut, p_cut = run(c, vbe, scene, work, "neo_hookean_budget1",
                       tight + ["Nonlinear solver/Iteration budget=1"])
    c.check(all(r["newton_iterations"] >= 2 for r in s_full[1:]),
            "the converged run should need >= 2 iterations per step: %r"
            % [r["newton_iterations"] for r in s_full])
    c.check(len(s_cut) == len(s_full), "budget run has %d rows, converged %d"
            % (len(s_cut), len(s_full)))
    for r in s_cut[1:]:
        c.check(r["newton_iterations"] == 1 and r["converged"] == 0 and
                r["retries"] == 0,
                "budget 1, step %d: iterations %d, converged %d, retries %d; "
                "expected 1, 0 (flagged), 0" % (r["step"], r["newton_iterations"],
                                                r["converged"], r["retries"]))
    tip_full = [r["uz"] for r in sc.probe_rows(p_full, 0)]
    tip_cut = [r["uz"] for r in sc.probe_rows(p_cut, 0)]
    c.check(abs(tip_full[-1] - tip_cut[-1]) > 1e-12 * abs(tip_full[-1]),
            "the budget of 1 changed nothing (tip %r vs %r)"
            % (tip_cut[-1], tip_full[-1]))

    bad = sc.run(sc.vbe_command(vbe, "run", scene, [
        "Nonlinear solver/Backend=kinsol", "Nonlinear solver/Iteration budget=2",
        "Output/Directory=" + os.path.join(work, "bad")]), cwd=work)
    lines = bad.stderr.strip().splitlines()
    c.check(bad.returncode == 2 and len(lines) == 1 and
            "Nonlinear solver/Iteration budget" in lines[0],
            "KINSOL with a budget: exit %d, stderr %r" % (bad.returncode, bad.stderr))
    c.finish()


if __name__ == "__main__":
    main()
