#!/usr/bin/python3
"""mpi_default_two_ranks: 1 rank and 2 ranks give the same run
(mpi_default_three_ranks: --ranks 3, oversubscribed on 2 cores).

Runs the default scene shortened to 0.3 s once serially and once under
`mpirun -np 2`, then compares statistics.csv and probes.csv row by row and
checks the parallel VTU layout (solution-NNNNN.pvtu + one .RRRR.vtu piece
per rank).

Tolerances. The two runs take the same Newton path; only the order of the
floating-point sums (assembly over cells, MPI reductions) differs, so the
results differ at round-off amplified by the conditioning of the Newton
systems. Integer columns (step, iteration and evaluation counts, retries,
fallback counters, convergence flag: every column not named below) must
match exactly. Energies, min_J, momentum, time and dt: relative 1e-8 +
absolute 1e-12 (J, kg m/s). gradient_norm and max_step_over_dt are the round-off left after
convergence (|g| ~ 1e-9 |g_0|) and are not compared; neither is
wall_seconds. Probe displacements: absolute 1e-9 + 1e-8 * (largest probe
displacement), i.e. 1e-8 relative to the probe magnitude.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

END_TIME = 0.3
INTERVAL = 5
# Every column not listed in CLOSE or IGNORED is compared exactly: the
# iteration counts, retries, convergence flags and any other counter.
CLOSE = ("time", "dt", "elastic_energy", "kinetic_energy",
         "gravitational_energy", "total_energy", "potential_start",
         "potential_predictor", "potential_final", "min_J", "momentum_x",
         "momentum_y", "momentum_z",
         # The integrator's error estimate: a norm of the solution's
         # difference from an estimate, with the round-off of the solution.
         "error_estimate")
IGNORED = ("gradient_norm", "max_step_over_dt", "wall_seconds")


def main():
    parser = sc.parser(__doc__, scene=True)  # parameters/default.prm
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--ranks", type=int, default=2)
    args = sc.parse(parser)

    c, work = sc.begin("mpi_default_%d_ranks" % args.ranks, args)
    ranks = args.ranks
    sets = ["Time/End time=%g" % END_TIME, "Output/Quiet=true"]
    serial, _ = sc.run_scene(c, args.vbe, args.scene, work, "np1", sets)
    parallel, _ = sc.run_scene(c, args.vbe, args.scene, work, "np2", sets,
                               ranks=ranks, mpiexec=args.mpiexec)

    s1 = sc.statistics(serial)
    s2 = sc.statistics(parallel)
    n_steps = int(round(END_TIME / 0.01))
    c.check(len(s1) == n_steps + 1,
            "1 rank: statistics.csv has %d rows, expected %d"
            % (len(s1), n_steps + 1))
    if not c.check(len(s1) == len(s2),
                   "statistics.csv: %d rows on 1 rank, %d rows on N ranks"
                   % (len(s1), len(s2))):
        c.finish()
    c.check(list(s1[0]) == list(s2[0]),
            "statistics.csv columns differ: %s on 1 rank, %s on N ranks"
            % (list(s1[0]), list(s2[0])))
    missing = [k for k in CLOSE + IGNORED + ("step", "newton_iterations",
                                             "converged") if k not in s1[0]]
    c.check(not missing, "statistics.csv lacks the columns %s" % missing)
    EXACT = tuple(k for k in s1[0] if k not in CLOSE + IGNORED)
    print("compared exactly: " + ", ".join(EXACT))
    worst = {}
    for a, b in zip(s1, s2):
        n = int(a["step"])
        for key in EXACT:
            c.check(a.get(key) == b.get(key), "step %d: %s = %r on 1 rank, %r on 2 "
                    "ranks (must match exactly)" % (n, key, a[key], b[key]))
        for key in CLOSE:
            if key not in a or key not in b:
                continue
            ok = sc.close(a[key], b[key], 1e-8, 1e-12)
            diff = abs(a[key] - b[key])
            worst[key] = max(worst.get(key, 0.0),
                             diff / max(abs(a[key]), abs(b[key]), 1e-300))
            c.check(ok, "step %d: %s = %.12g on 1 rank, %.12g on N ranks "
                    "(|diff| %.3g > 1e-8 relative + 1e-12)"
                    % (n, key, a[key], b[key], diff))
    print("measured max relative differences: " +
          ", ".join("%s %.2g" % (k, v) for k, v in sorted(worst.items())))

    p1 = sc.probes(serial)
    p2 = sc.probes(parallel)
    c.check(len(p1) == 2 * (n_steps + 1),
            "1 rank: probes.csv has %d rows, expected %d"
            % (len(p1), 2 * (n_steps + 1)))
    if c.check(len(p1) == len(p2), "probes.csv: %d rows on 1 rank, %d on 2"
               % (len(p1), len(p2))):
        magnitude = max(abs(r[k]) for r in p1 for k in ("ux", "uy", "uz"))
        tol = 1e-9 + 1e-8 * magnitude
        worst_probe = 0.0
        for a, b in zip(p1, p2):
            c.check((a["step"], a["probe"]) == (b["step"], b["probe"]),
                    "probes.csv rows out of step: %s vs %s" % (a, b))
            for k in ("ux", "uy", "uz"):
                worst_probe = max(worst_probe, abs(a[k] - b[k]))
                c.check(abs(a[k] - b[k]) <= tol,
                        "step %d, probe %d: %s = %.12g on 1 rank, %.12g on 2 "
                        "ranks (|diff| %.3g > %.3g)"
                        % (a["step"], a["probe"], k, a[k], b[k],
                           abs(a[k] - b[k]), tol))
        print("measured max probe difference %.3g m (tol %.3g m)"
              % (worst_probe, tol))

    frames = list(range(0, n_steps + 1, INTERVAL))
    if frames[-1] != n_steps:
        frames.append(n_steps)
    sc.check_pvd(c, serial, frames)
    sc.check_pvd(c, parallel, frames, rank_pieces=ranks)
    for d in (serial, parallel):
        c.check(os.path.isfile(os.path.join(d, "parameters.prm")),
                "%s/parameters.prm does not exist" % d)
    c.finish()


if __name__ == "__main__":
    main()
