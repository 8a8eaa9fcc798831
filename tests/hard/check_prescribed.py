#!/usr/bin/python3
"""hard_extreme_stretch / hard_extreme_twist: prescribed motion of one end
(parameters/hard/extreme_stretch.prm, extreme_twist.prm), quasi-static.

Exit 0, every load step converged, the run reaches End time, min J > 0 at
every step, and the elastic energy grows with the load (each step's W at
least that of the previous one minus 1e-8 of the largest W). Reported:
iterations, retries, min J, the final probe displacement.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402


def main():
    args = hc.arguments(__doc__.split("\n")[0])
    name = "hard_" + os.path.basename(args.scene)[:-4]
    c, work = hc.sc.begin(name, args)
    run = hc.Run(args.vbe, args.scene, work, "run", args.set)
    print(run.summary())
    hc.require_converged(c, run, 1.0)
    for r in run.stats:
        c.check(r["min_J"] > 0, "step %d: min J = %.6g <= 0" %
                (r["step"], r["min_J"]))
    W = [r["elastic_energy"] for r in run.stats]
    tol = 1e-8 * max(W)
    drops = [int(run.stats[n]["step"]) for n in range(1, len(W))
             if W[n] < W[n - 1] - tol]
    c.check(not drops, "elastic energy decreased at load steps %s" % drops)
    p = run.probes[-1] if run.probes else {}
    print("measured: steps %d, newton %d (max %d per step), retries %d, "
          "min J %.4g, W_end %.6g, probe u = (%.4g, %.4g, %.4g), wall %.2f s"
          % (len(run.steps()), run.newton(),
             max(int(r["newton_iterations"]) for r in run.steps()),
             run.retries(), run.min_J(), W[-1], p.get("ux", 0),
             p.get("uy", 0), p.get("uz", 0), run.wall()))
    c.finish()


if __name__ == "__main__":
    main()
