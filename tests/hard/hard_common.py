"""Shared helpers of the hard-case checkers (standard library only).

Builds on tests/scenes/scene_common.py (Checker, run, read_csv): runs one
scene with --set overrides in its own folder and measures what every hard
case reports: convergence of every step (or which step failed and why),
min J over the run, total energy per step with every rise above the
tolerance, iterations and wall time.
"""

import os
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scenes"))
import scene_common as sc  # noqa: E402,F401

Checker = sc.Checker


def arguments(description, extra=None):
    """--vbe, --scene, --work-dir (absolute) and --set, and what
    extra(parser) adds."""
    parser = sc.parser(description, scene=True)
    parser.add_argument("--set", action="append", default=[],
                        help="extra 'Subsection/Entry=value' overrides")
    if extra:
        extra(parser)
    return sc.parse(parser)


class Run:
    """One `vbe run` with its exit code, output and statistics."""

    def __init__(self, vbe, scene, work, label, overrides=(), timeout=300):
        self.label = label
        self.out = os.path.join(work, label)
        command = sc.vbe_command(vbe, "run", scene,
                                 sc.output_sets(self.out) + list(overrides))
        result = sc.run(command, cwd=work, timeout=timeout)
        self.returncode = result.returncode
        self.stdout, self.stderr = result.stdout, result.stderr
        self.stats = sc.statistics(self.out, missing_ok=True)
        self.probes = sc.probes(self.out, missing_ok=True)

    def error(self):
        lines = [l for l in (self.stderr + self.stdout).splitlines()
                 if "error" in l.lower()]
        return lines[-1] if lines else ""

    def steps(self):
        return self.stats[1:]

    def min_J(self):
        return min(r["min_J"] for r in self.stats) if self.stats else None

    def newton(self):
        return sc.total(self.steps(), "newton_iterations")

    def linear(self):
        return sc.total(self.steps(), "linear_iterations")

    def retries(self):
        return sc.total(self.steps(), "retries")

    def wall(self):
        return self.stats[-1]["wall_seconds"] if self.stats else 0.0

    def energy_scale(self):
        return sc.energy_scale(self.stats)

    def energy_rises(self, relative=1e-8):
        """(step, rise) for every step whose total energy exceeds the
        previous one by more than relative * the largest energy term of the
        run (the solver tolerance in energy terms: |g| dx is ~1e-6 |g_0| dx,
        below 1e-8 of the energies moved for the scenes here)."""
        return sc.energy_rises(self.stats, relative * self.energy_scale())

    def summary(self):
        s = ("%s: exit %d, %d steps, newton %d, linear %d, retries %d, "
             "min J %.4g, wall %.2f s" %
             (self.label, self.returncode, len(self.steps()), self.newton(),
              self.linear(), self.retries(), self.min_J() or float("nan"),
              self.wall()))
        if self.returncode:
            s += "; " + self.error()
        return s


def require_converged(c, run, end_time=None):
    """Exit 0, every step converged, the run reached end_time."""
    if run.returncode != 0:
        c.fatal("%s exited with %d: %s\n--- stderr:\n%s" %
                (run.label, run.returncode, run.error(), run.stderr[-3000:]))
    if not run.stats:
        c.fatal("%s wrote no statistics.csv" % run.label)
    bad = [int(r["step"]) for r in run.steps() if r["converged"] != 1]
    c.check(not bad, "%s: steps not converged: %s" % (run.label, bad))
    if end_time is not None:
        c.check(sc.close(run.stats[-1]["time"], end_time, 1e-9, 1e-12),
                "%s ended at t = %r, expected %r" %
                (run.label, run.stats[-1]["time"], end_time))
