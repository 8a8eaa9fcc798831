"""Shared helpers of the solver checkers (standard library only).

Builds on tests/scenes/scene_common.py (Checker, run, read_csv, ...): runs
`vbe run` with a list of --set overrides into a folder of its own, reads
statistics.csv / probes.csv back, and compares two runs step by step.
"""

import os
import sys

sys.dont_write_bytecode = True
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(_HERE), "scenes"))
import scene_common as sc  # noqa: E402,F401  (re-exported)

# The default cantilever (1 x 0.1 x 0.1 m) on a coarse Q2 mesh: 8 x 1 x 1
# cells, 459 dofs. Every solver test uses it, so a run takes ~1-2 s.
COARSE_MESH = "Mesh/Generator arguments=8, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true"
ENERGY_KEYS = ("elastic_energy", "kinetic_energy", "gravitational_energy",
               "total_energy")
FALLBACK_KEYS = ("projected_fallbacks", "regularized_fallbacks",
                 "gradient_fallbacks")
DIRECTIONS = ("newton", "projected", "regularized", "gradient")

# AGREEMENT: two runs of the same scene whose minimizations are each solved
# to the scene's convergence test agree to this relative accuracy
# (probe displacements relative to the largest probe displacement, energies
# relative to the largest energy of the step).
#
# Derivation, for default.prm (relative_gradient, Tolerance tau = 1e-9) and
# a linear tolerance eta = 1e-8 (Linear solver/Relative tolerance):
#  * Each step stops at |g| <= tau |g_0| on the true gradient, whatever the
#    linear solver, the Newton backend or the number of ranks. The linear
#    tolerance only decides how fast that is reached: an inexact Newton step
#    with relative residual eta leaves |g_k+1| <= eta |g_k| + O(|g_k|^2),
#    and since eta < tau the iteration cannot stall above the test (a direct
#    solve has eta ~ 1e-15). So every run ends within the same tau-ball.
#  * Error of one step: e = x - x* ~ H^-1 g, against the step's correction
#    c = x* - x_0 ~ H^-1 g_0: |e| <= tau kappa_r |c|, where kappa_r (<=
#    kappa(H)) compares the compliance of H along the final and the initial
#    residual; both excite the same low (bending) modes, kappa_r <~ 10.
#  * Backward Euler does not amplify perturbations (it is dissipative), so
#    after N steps the error is <= N tau kappa_r max|c_n| <= N tau kappa_r U
#    (the corrections are fractions of the displacement U). Two runs differ
#    by at most twice that: with N = 5 steps, 2 * 5 * 1e-9 * 10 = 1e-7.
#  * The energies reported (elastic, kinetic, gravitational, total) are not
#    stationary at the step minimizer, so their error is first order in e:
#    relative to the energy scale it is the same 1e-7.
# In practice Newton converges quadratically and overshoots the test by
# orders of magnitude (measured differences ~1e-12), so 1e-7 is a bound, not
# a fit; a solver that returns a wrong state (a stalled Krylov solve
# accepted as converged, a rank-dependent assembly error) is off by far more.
AGREEMENT = 1e-7
N_STEPS = 5           # dt = 0.01 of default.prm: End time 0.05
END_TIME = 0.05


def arguments(doc, extra=None):
    """--vbe, --scene, --work-dir (absolute) and --mpiexec, and what
    extra(parser) adds."""
    parser = sc.parser(doc, scene=True)
    parser.add_argument("--mpiexec", default="")
    if extra:
        extra(parser)
    return sc.parse(parser)


class Run:
    """The output of one `vbe run`: statistics rows, probe rows per probe."""

    def __init__(self, label, directory, result):
        self.label = label
        self.directory = directory
        self.result = result
        self.stats = []
        self.probes = {}
        self.log = []

    def load(self, iteration_log=None):
        self.stats = sc.statistics(self.directory)
        for row in sc.probes(self.directory, missing_ok=True):
            self.probes.setdefault(int(row["probe"]), []).append(row)
        if iteration_log:
            self.log = sc.read_csv(os.path.join(self.directory,
                                                iteration_log))
        return self

    def components(self):
        first = self.probes[min(self.probes)][0] if self.probes else {}
        return [k for k in ("ux", "uy", "uz") if k in first]

    def final_probe(self, probe=0):
        return self.probes[probe][-1]

    def displacement_scale(self):
        """Largest probe displacement component over all steps (m)."""
        return max([abs(r[k]) for rows in self.probes.values() for r in rows
                    for k in self.components()] + [0.0])


def run_command(vbe, scene, out, overrides, iteration_log=None):
    """The command of `vbe run scene --set ...` into out, quiet and without
    VTU frames (with the iteration log if named)."""
    sets = list(overrides) + sc.output_sets(out)
    if iteration_log:
        sets.append("Nonlinear solver/Iteration log=" + iteration_log)
    return sc.vbe_command(vbe, "run", os.path.abspath(scene), sets)


def run_vbe(checker, vbe, scene, work, label, overrides, mpiexec="",
            ranks=1, iteration_log=None, expect=0, timeout=300):
    """vbe run scene --set ... into work/label; a fatal failure unless the
    exit code is `expect`. Returns a loaded Run (if expect == 0)."""
    out = os.path.join(work, label)
    command = sc.on_ranks(run_command(vbe, scene, out, overrides,
                                      iteration_log), ranks, mpiexec)
    result = sc.run(command, cwd=work, timeout=timeout)
    run = Run(label, out, result)
    if result.returncode != expect:
        checker.fatal("%s: vbe exited with %d (expected %d)\n--- stdout:\n%s\n"
                      "--- stderr:\n%s" % (label, result.returncode, expect,
                                          result.stdout[-3000:],
                                          result.stderr[-3000:]))
    if expect == 0:
        run.load(iteration_log)
    return run


def check_every_step_converged(checker, run, n_steps, retries=0):
    """n_steps recorded steps after the initial row, each converged, with at
    most `retries` retries, min_J > 0 and finite energies."""
    steps = [int(r["step"]) for r in run.stats]
    if not checker.check(steps == list(range(n_steps + 1)),
                         "%s: statistics.csv has steps %s, expected 0..%d"
                         % (run.label, steps, n_steps)):
        return False
    ok = True
    for r in run.stats[1:]:
        n = int(r["step"])
        ok &= checker.check(r["converged"] == 1, "%s: step %d converged = %r"
                            % (run.label, n, r["converged"]))
        ok &= checker.check(r["retries"] <= retries,
                            "%s: step %d needed %d retries (expected <= %d)"
                            % (run.label, n, r["retries"], retries))
        ok &= checker.check(sc.is_number(r["min_J"]) and r["min_J"] > 0,
                            "%s: step %d min_J = %r, expected > 0"
                            % (run.label, n, r["min_J"]))
        for key in ENERGY_KEYS:
            ok &= checker.check(sc.is_number(r[key]),
                                "%s: step %d %s = %r is not a finite number"
                                % (run.label, n, key, r[key]))
    return ok


def compare_runs(checker, a, b, relative, energy_keys=ENERGY_KEYS,
                 steps="all"):
    """Same probe displacements and energies at every step (or only the
    last: steps="final"): |p_a - p_b| <= relative * U (U the largest probe
    displacement of a), |E_a - E_b| <= relative * S_n (S_n the largest
    energy magnitude of that step). Returns the worst relative differences
    (probe, energy)."""
    worst_probe, worst_energy = 0.0, 0.0
    if not checker.check(len(a.stats) == len(b.stats),
                         "%s has %d statistics rows, %s has %d"
                         % (a.label, len(a.stats), b.label, len(b.stats))):
        return None, None
    rows = list(zip(a.stats, b.stats))
    if steps == "final":
        rows = rows[-1:]
    for ra, rb in rows:
        n = int(ra["step"])
        checker.check(sc.close(ra["time"], rb["time"], 1e-11, 1e-14),
                      "step %d: time %r (%s) != %r (%s)"
                      % (n, ra["time"], a.label, rb["time"], b.label))
        # The energies of the step partly cancel: the largest is the scale.
        scale = sc.energy_scale([ra], ENERGY_KEYS)
        for key in energy_keys:
            d = abs(ra[key] - rb[key]) / scale
            worst_energy = max(worst_energy, d)
            checker.check(d <= relative,
                          "step %d: %s = %.12g (%s) vs %.12g (%s): |diff| / "
                          "energy scale %.3g = %.3g > %g"
                          % (n, key, ra[key], a.label, rb[key], b.label,
                             scale, d, relative))
    U = max(a.displacement_scale(), 1e-300)
    checker.check(sorted(a.probes) == sorted(b.probes),
                  "probes of %s %s != probes of %s %s"
                  % (a.label, sorted(a.probes), b.label, sorted(b.probes)))
    for p in sorted(set(a.probes) & set(b.probes)):
        pa, pb = a.probes[p], b.probes[p]
        if not checker.check(len(pa) == len(pb),
                             "probe %d: %d rows in %s, %d in %s"
                             % (p, len(pa), a.label, len(pb), b.label)):
            continue
        pairs = list(zip(pa, pb))
        if steps == "final":
            pairs = pairs[-1:]
        for qa, qb in pairs:
            for k in a.components():
                d = abs(qa[k] - qb[k]) / U
                worst_probe = max(worst_probe, d)
                checker.check(d <= relative,
                              "step %d, probe %d: %s = %.12g (%s) vs %.12g "
                              "(%s): |diff| / %.3g m = %.3g > %g"
                              % (qa["step"], p, k, qa[k], a.label, qb[k],
                                 b.label, U, d, relative))
    print("%s vs %s: max probe difference %.3g (relative to %.3g m), max "
          "energy difference %.3g (relative to the step's energy scale)"
          % (a.label, b.label, worst_probe, U, worst_energy), flush=True)
    return worst_probe, worst_energy
