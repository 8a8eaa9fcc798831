#!/usr/bin/python3
"""hard_huge_dt_*: huge time steps on a stiff bar (parameters/hard/huge_dt.prm).

Run with --dt: exit 0, every step converged without retries, the run
reaches End time, and no blow-up: the total energy never exceeds its
initial value by more than 1e-8 of the largest energy term (the bar starts
at rest and undeformed: E_0 = 0). Every rise of the total energy between
steps above that tolerance is reported (backward Euler is dissipative, so
rises point at an inexact minimization), and so is the tip sag.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402


def extra(parser):
    parser.add_argument("--dt", type=float, required=True)
    parser.add_argument("--end-time", type=float, default=2.0)


def main():
    args = hc.arguments(__doc__.split("\n")[0], extra)
    c, work = hc.sc.begin("hard_huge_dt dt=%g" % args.dt, args)
    run = hc.Run(args.vbe, args.scene, work, "run",
                 ["Time/Time step=%r" % args.dt,
                  "Time/End time=%r" % args.end_time] + args.set)
    print(run.summary())
    hc.require_converged(c, run, args.end_time)
    c.check(run.retries() == 0, "%d retries (dt halved)" % run.retries())
    E = [r["total_energy"] for r in run.stats]
    tol = 1e-8 * run.energy_scale()
    above = [(int(r["step"]), r["total_energy"]) for r in run.stats
             if r["total_energy"] > E[0] + tol]
    c.check(not above, "total energy above its initial value %.6g (tol "
            "%.3g) at steps %s" % (E[0], tol, above))
    rises = run.energy_rises()
    for step, rise in rises:
        print("energy rise: step %d by %.3g (tol %.3g)" % (step, rise, tol))
    sag = run.probes[-1]["uz"] if run.probes else float("nan")
    print("measured: dt %g, steps %d, newton %d (max %d per step), E_0 %.6g, "
          "E_end %.6g, max E %.6g, energy rises %d, tip u_z %.6g, min J %.6g,"
          " wall %.2f s" %
          (args.dt, len(run.steps()), run.newton(),
           max(int(r["newton_iterations"]) for r in run.steps()), E[0], E[-1],
           max(E), len(rises), sag, run.min_J(), run.wall()))
    c.finish()


if __name__ == "__main__":
    main()
