#!/usr/bin/python3
"""hard_near_incompressible: nu = 0.45, 0.49, 0.499 with Q1 and Q2
(parameters/hard/near_incompressible.prm, one static load step).

Every run exits 0 with every step converged; Q2 does not lock: its tip
deflection changes by less than 10% between nu = 0.45 and 0.499 (beam
theory: the bending stiffness depends on E only). Reported: tip
deflections, the Q1/Q2 ratio (locking: < 1), Newton iterations.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402

NUS = (0.45, 0.49, 0.499)


def main():
    args = hc.arguments(__doc__.split("\n")[0])
    c, work = hc.sc.begin("hard_near_incompressible", args)
    tip = {}
    for degree in (1, 2):
        for nu in NUS:
            run = hc.Run(args.vbe, args.scene, work, "q%d_nu%g" % (degree, nu),
                         ["Materials/Material 0/Poisson's ratio=%r" % nu,
                          "Discretization/Finite element degree=%d" % degree]
                         + args.set)
            print(run.summary())
            hc.require_converged(c, run, 1.0)
            tip[degree, nu] = -run.probes[-1]["uz"]
            print("measured: Q%d nu %g: tip deflection %.6g m, newton %d" %
                  (degree, nu, tip[degree, nu], run.newton()))
    change = abs(tip[2, 0.499] / tip[2, 0.45] - 1)
    c.check(change < 0.1, "Q2 tip deflection changes by %.3g (> 10%%) from "
            "nu 0.45 to 0.499: %.6g -> %.6g" %
            (change, tip[2, 0.45], tip[2, 0.499]))
    for nu in NUS:
        c.check(tip[2, nu] > 0, "Q2 nu %g: the bar does not sag" % nu)
        print("measured: locking Q1/Q2 at nu %g: %.4f" %
              (nu, tip[1, nu] / tip[2, nu]))
    c.finish()


if __name__ == "__main__":
    main()
