#!/usr/bin/python3
"""hard_*: inversion recovery and random start (parameters/hard/*.prm).

--expect recover: exit 0, every step converged, the body returns to its
rest shape modulo rigid motion: elastic energy at the end below
--energy-ratio (default 1e-2) of its start and min J at the end in
(0.5, 1.5); the total energy per step is reported, every rise above 1e-8
of the largest energy term flagged (and failed with --monotone).
--expect refuse: exit 1 with "the initial guess is infeasible" in the
report and nothing but the initial state in statistics.csv.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402


def extra(parser):
    parser.add_argument("--expect", choices=("recover", "refuse"),
                        default="recover")
    parser.add_argument("--energy-ratio", type=float, default=1e-2)
    parser.add_argument("--monotone", action="store_true")


def main():
    args = hc.arguments(__doc__.split("\n")[0], extra)
    name = "hard_" + os.path.basename(args.scene)[:-4]
    c, work = hc.sc.begin(name, args)
    run = hc.Run(args.vbe, args.scene, work, "run", args.set)
    print(run.summary())
    if args.expect == "refuse":
        report = run.stderr + run.stdout
        c.check(run.returncode == 1,
                "expected exit 1 (refused start), got %d" % run.returncode)
        c.check("the initial guess is infeasible" in report,
                "the report does not say 'the initial guess is infeasible':"
                "\n" + report[-2000:])
        c.check(len(run.stats) <= 1,
                "statistics.csv has %d rows after a refused start" %
                len(run.stats))
        c.finish()
    hc.require_converged(c, run)
    first, last = run.stats[0], run.stats[-1]
    W0, W1 = first["elastic_energy"], last["elastic_energy"]
    c.check(W0 > 0, "the start has no elastic energy (W0 = %r)" % W0)
    c.check(W1 <= args.energy_ratio * W0,
            "not back to rest: elastic energy %.6g at the end, %.6g at the "
            "start (ratio %.3g > %g)" % (W1, W0, W1 / W0, args.energy_ratio))
    c.check(0.5 < last["min_J"] < 1.5,
            "min J at the end %.6g not in (0.5, 1.5)" % last["min_J"])
    rises = run.energy_rises()
    for step, rise in rises:
        print("energy rise: step %d by %.3g" % (step, rise))
    if args.monotone:
        c.check(not rises, "total energy rose in %d steps" % len(rises))
    print("measured: W_end/W_0 = %.3g, min J start %.4g, min J run %.4g, "
          "min J end %.4g, energy rises %d, newton %d, wall %.2f s" %
          (W1 / W0, first["min_J"], run.min_J(), last["min_J"], len(rises),
           run.newton(), run.wall()))
    c.finish()


if __name__ == "__main__":
    main()
