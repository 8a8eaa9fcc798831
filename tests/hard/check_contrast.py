#!/usr/bin/python3
"""hard_stiffness_contrast: 1e4 ratio of Young's moduli in one bar
(parameters/hard/stiffness_contrast.prm).

klu, cg + amg and gmres + ilu each exit 0 with every step converged; the
iterative runs agree with klu on the tip displacement within 1e-6 of the
bar length (1 m) and really iterate (more than one linear iteration per
Newton iteration on average: on a mesh so small that ML's coarse solve is
the whole problem, cg would take one). Reported: linear iterations.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402

VARIANTS = (("klu", "amg"), ("cg", "amg"), ("gmres", "ilu"))


def main():
    args = hc.arguments(__doc__.split("\n")[0])
    c, work = hc.sc.begin("hard_stiffness_contrast", args)
    tips = {}
    for solver, preconditioner in VARIANTS:
        label = "%s_%s" % (solver, preconditioner)
        run = hc.Run(args.vbe, args.scene, work, label,
                     ["Linear solver/Solver=" + solver,
                      "Linear solver/Preconditioner=" + preconditioner]
                     + args.set)
        print(run.summary())
        hc.require_converged(c, run, 0.1)
        p = run.probes[-1]
        tips[label] = (p["ux"], p["uy"], p["uz"])
        per = run.linear() / max(run.newton(), 1)
        if solver != "klu":
            c.check(per > 1.5, "%s: %.2f linear iterations per Newton "
                    "iteration: the preconditioner is a direct solve" %
                    (label, per))
        print("measured: %s: newton %d, linear %d (%.1f per Newton "
              "iteration), tip u_z %.9g, wall %.2f s" %
              (label, run.newton(), run.linear(), per, p["uz"], run.wall()))
    for label, tip in tips.items():
        d = max(abs(a - b) for a, b in zip(tip, tips["klu_amg"]))
        c.check(d <= 1e-6, "%s tip differs from klu by %.3g m" % (label, d))
    c.finish()


if __name__ == "__main__":
    main()
