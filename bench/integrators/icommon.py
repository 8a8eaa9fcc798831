"""Shared pieces of bench/integrators: the accuracy bench's helpers
(bench/accuracy/common.py: running vbe, fits, plot look), the integrators,
one-thread runs, probe histories and their interpolation in time."""
import bisect
import math
import os
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(1, os.path.join(os.path.dirname(HERE), "accuracy"))
from common import (DOC, ROOT, fit, g, label_axes, lame, norm, plt, pm,  # noqa: E402,F401
                    read_rows, run_vbe, save, sub, vb, vt)

INTEGRATORS = ["backward_euler", "bdf2", "newmark", "implicit_midpoint"]
SHORT = {"backward_euler": "BE", "bdf2": "BDF2", "newmark": "Newmark",
         "implicit_midpoint": "midpoint"}
COLORS = {"backward_euler": "C0", "bdf2": "C1", "newmark": "C2",
          "implicit_midpoint": "C3"}
# Every run on one thread: the machine has 2 cores and another benchmark
# may run on the other one.
THREADS = "Discretization/Assembly threads=1"


def run(verb, scene, sets, out, cwd):
    """vbe verb scene --set THREADS --set sets... into out (quiet, no VTU
    frames); the CompletedProcess. A failed run stops the bench."""
    return run_vbe(verb, scene, [THREADS] + list(sets), out, cwd)


def shown(verb, scene, sets):
    """The documented command (repository-relative scene)."""
    return vt.shown_command(verb, os.path.relpath(scene, ROOT), [THREADS] + list(sets))


def history(folder, probe=0):
    """(times, displacements) of one probe from a run's probes.csv, in
    step order (a repeated time keeps the last row)."""
    rows = [r for r in read_rows(os.path.join(folder, "probes.csv"))
            if int(float(r["probe"])) == probe]
    ts, us = [], []
    for r in rows:
        t = float(r["time"])
        u = [float(r[k]) for k in ("ux", "uy", "uz") if k in r]
        if ts and abs(t - ts[-1]) < 1e-12:
            us[-1] = u
        else:
            ts.append(t)
            us.append(u)
    return ts, us


def at(hist, t):
    """The history linearly interpolated at time t."""
    ts, us = hist
    k = bisect.bisect_left(ts, t - 1e-12)
    if k < len(ts) and abs(ts[k] - t) < 1e-12:
        return us[k]
    if k == 0 or k >= len(ts):
        k = min(max(k, 1), len(ts) - 1)
    w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
    return [a + w * (b - a) for a, b in zip(us[k - 1], us[k])]


def largest_error(hist, ref):
    """(largest |u(t) - u_ref(t)| over the run's times, at t, largest |u_ref|)."""
    errs = [(norm(sub(u, at(ref, t))), t) for t, u in zip(*hist) if t > 0]
    return max(errs) + (max(norm(u) for u in ref[1]),)


def stats(folder):
    """steps, Newton iterations, rejections, retries, wall s of a run."""
    rows = read_rows(os.path.join(folder, "statistics.csv"))
    t = vt.totals(rows)
    t["rejections"] = sum(int(float(r.get("rejections", 0) or 0)) for r in rows[1:])
    t["end"] = float(rows[-1]["time"])
    return t


def ratios(xs):
    return [xs[i] / xs[i + 1] if xs[i + 1] > 0 else None for i in range(len(xs) - 1)]


def listing(xs, fmt="%.2f"):
    return ", ".join("-" if x is None else fmt % x for x in xs)


def loglog_at(xs, ys, x):
    """y at x on the piecewise log-log line through the points sorted by x
    (None outside their range)."""
    pts = sorted(zip(xs, ys))
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if min(x0, x1) <= x <= max(x0, x1) and x0 != x1:
            w = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + w * (math.log(y1) - math.log(y0)))
    return None


def loglog_extrapolate(xs, ys, x):
    """y at x on the least-squares log-log line of all points: (y, slope)."""
    lx = [math.log(v) for v in xs]
    ly = [math.log(v) for v in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    s = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
    return math.exp(my + s * (math.log(x) - mx)), s
