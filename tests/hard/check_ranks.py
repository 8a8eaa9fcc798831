#!/usr/bin/python3
"""hard_<case>_ranks: a hard case gives the same answer on 1, 2 and 3 ranks
(3 oversubscribed on 2 cores).

The hard cases converge to a relative gradient of 1e-6, so two runs whose
sums are ordered differently (another partition) end within the solver's
tolerance of each other, not at round-off: the final probe displacements
must agree to 1e-6 of the largest probe displacement and the final
elastic energy to 1e-6 relative (measured: about 1e-8 for huge_dt and
extreme_stretch), with the same number of accepted steps, every one
converged. Iteration counts may differ by one where a line search sits at
the round-off of E, so they are reported, not compared. Cases whose path
through inverted states depends on round-off (the inversion recoveries:
900 to 1061 Newton iterations on 1 to 3 ranks for inversion_point) are
not compared this way.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hard_common as hc  # noqa: E402
from hard_common import sc  # noqa: E402


def main():
    args = hc.arguments(__doc__.split("\n")[0],
                        lambda p: p.add_argument("--mpiexec", required=True))
    c, work = sc.begin("hard_ranks " + os.path.basename(args.scene), args)
    finals = {}
    for ranks in (1, 2, 3):
        out = os.path.join(work, "np%d" % ranks)
        # Under mpiexec on 1 rank too, started as the others are.
        command = sc.mpi_prefix(ranks, args.mpiexec) + sc.vbe_command(
            args.vbe, "run", args.scene, sc.output_sets(out) + args.set)
        result = sc.run(command, cwd=work, timeout=300)
        sc.require_success(c, result, "vbe run on %d ranks" % ranks)
        stats = sc.statistics(out)
        probes = sc.probes(out)
        c.check(all(r["converged"] == 1 for r in stats[1:]),
                "%d ranks: a step did not converge" % ranks)
        last = [r for r in probes if r["step"] == stats[-1]["step"]]
        finals[ranks] = (len(stats), stats[-1]["elastic_energy"],
                         [r[k] for r in last for k in ("ux", "uy", "uz") if k in r],
                         sum(r["newton_iterations"] for r in stats))
        print("%d ranks: %d steps, W_end %.12g, Newton its %d"
              % (ranks, finals[ranks][0], finals[ranks][1], finals[ranks][3]))
    steps, energy, u, _ = finals[1]
    scale = max(abs(x) for x in u)
    for ranks in (2, 3):
        s, e, v, _ = finals[ranks]
        c.check(s == steps, "%d ranks: %d rows, 1 rank: %d" % (ranks, s, steps))
        c.check(sc.close(e, energy, 1e-6, 1e-12),
                "%d ranks: W_end %.12g, 1 rank %.12g" % (ranks, e, energy))
        worst = max(abs(a - b) for a, b in zip(u, v))
        c.check(len(u) == len(v) and worst <= 1e-6 * scale,
                "%d ranks: final probes differ by %.3g (> 1e-6 x %.3g)"
                % (ranks, worst, scale))
    c.finish()


if __name__ == "__main__":
    main()
