#!/usr/bin/python3
"""The report of a `vbe sweep`: sweep.md and sweep.png from sweep.csv.

    /usr/bin/python3 scripts/plot_sweep.py DIR     # reads DIR/sweep.csv

* Work-precision diagram: the error against the reference (mass-weighted L2
  at the end time) against wall time, log-log, one curve per family (the
  first axis varies along a curve; each combination of the other axes is a
  family), the Pareto front (no other run is both faster and more
  accurate) marked.
* Orders: for every numeric axis among time step and global refinements
  (mesh size h ~ 2^-r), and every family along it, the least-squares
  slope of log(error) against log(value) with its standard error (n >= 3
  points; n = 2 gives the slope alone).
* Error split at the first probe, end time, where the grid allows: the
  solver part |u - u(tightest tolerance of the grid)|, the time part
  |u(dt) - u*(dt -> 0)| and the space part |u(h) - u*(h -> 0)|, with u* the
  Richardson extrapolation of the two finest grid values at the order
  fitted on that family, or the theoretical one (1 for dt, degree + 1 for
  h) where the fit is missing or below half of it (not yet asymptotic).
The standard library and matplotlib only; without matplotlib, no PNG.
"""
import csv
import math
import sys

TIME, REFINE, TOL = "Time/Time step", "Mesh/Global refinements", \
    "Nonlinear solver/Tolerance"


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def read(directory):
    with open(f"{directory}/sweep.csv") as f:
        rows = list(csv.DictReader(f))
    fixed = {"label", "success", "converged_steps", "planned_steps", "retries",
             "wall_seconds", "iterations", "linear_iterations", "l2_error",
             "max_probe_error", "relative_energy_error", "failure"}
    axes = [k for k in rows[0] if k not in fixed and not k.startswith("probe")]
    probe = [k for k in rows[0] if k.startswith("probe0_")]
    return rows[0], rows[1:], axes, probe


def fit(xs, ys):
    """Slope of log y against log x and its standard error (or None)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    n = len(pts)
    if n < 2:
        return None, None
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None, None
    slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    if n < 3:
        return slope, None
    ssr = sum((p[1] - my - slope * (p[0] - mx)) ** 2 for p in pts)
    return slope, math.sqrt(ssr / (n - 2) / sxx)


def fit_against_reference(xs, ys, x_ref):
    """Order p and its standard error (or None) of |u(x) - u_ref| ~
    C (x^p - x_ref^p): the reference's own error C x_ref^p is part of the
    model, so that a reference only a few times finer does not bias p
    upwards (with x_ref = 0 this is the plain log-log slope)."""
    pts = [(x, y) for x, y in zip(xs, ys) if x > x_ref > 0 and y > 0]
    n = len(pts)
    if n < 2:
        return None, None

    def model(p):
        return [math.log(x ** p - x_ref ** p) for x, _ in pts]

    def ssr(p):
        m = model(p)
        c = sum(math.log(y) - mi for (_, y), mi in zip(pts, m)) / n
        return sum((math.log(y) - c - mi) ** 2 for (_, y), mi in zip(pts, m))

    # SSR(p) is smooth on [0.05, 10]; a coarse scan, then golden section.
    grid = [0.05 * 1.05 ** k for k in range(110)]
    best = min(range(len(grid)), key=lambda k: ssr(grid[k]))
    a, b = grid[max(best - 1, 0)], grid[min(best + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        c1, c2 = b - g * (b - a), a + g * (b - a)
        if ssr(c1) < ssr(c2):
            b = c2
        else:
            a = c1
    p = (a + b) / 2
    if n < 3:
        return p, None
    # Standard error of the linearized model: d/dp log(x^p - x_ref^p).
    d = [(x ** p * math.log(x) - x_ref ** p * math.log(x_ref))
         / (x ** p - x_ref ** p) for x, _ in pts]
    md = sum(d) / n
    sdd = sum((v - md) ** 2 for v in d)
    return p, (math.sqrt(ssr(p) / (n - 2) / sdd) if sdd > 0 else None)


def size(axis, value):
    """What an order is measured against: h ~ 2^-r for refinements."""
    v = float(value)
    return 2.0 ** -v if axis == REFINE else v


def families(runs, axes, along):
    """Runs grouped by the values of every axis but `along`."""
    groups = {}
    for r in runs:
        key = tuple((a, r[a]) for a in axes if a != along)
        groups.setdefault(key, []).append(r)
    return groups


def ok(r):
    return r["success"] == "1" and (number(r["l2_error"]) or 0) > 0


def orders(runs, axes, reference=None):
    """Fitted orders along the time step and the refinements, against the
    reference's value of the axis where it has one (see
    fit_against_reference)."""
    lines = []
    for axis in axes:
        if axis not in (TIME, REFINE) or any(number(r[axis]) is None
                                                  for r in runs):
            continue
        for key, group in families(runs, axes, axis).items():
            good = sorted((r for r in group if ok(r)), key=lambda r: -size(axis, r[axis]))
            xs = [size(axis, r[axis]) for r in good]
            ys = [float(r["l2_error"]) for r in good]
            x_ref = number(reference.get(axis)) if reference else None
            if x_ref is not None:
                slope, se = fit_against_reference(xs, ys, size(axis, x_ref))
            else:
                slope, se = fit(xs, ys)
            if slope is None:
                continue
            fam = ", ".join("%s = %s" % (a.split("/")[-1], v) for a, v in key) or "all"
            against = "h ~ 2^-r" if axis == REFINE else axis.split("/")[-1]
            lines.append((axis, against, fam, len(good), slope, se, key))
    return lines


def probe_vector(r, probe):
    return [number(r[k]) for k in probe]


def distance(a, b):
    if any(x is None or not math.isfinite(x) for x in a + b):
        return None
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def richardson(fine, coarse, ratio, order):
    factor = ratio ** order - 1
    return [f + (f - c) / factor for f, c in zip(fine, coarse)]


def theory_order(axis, r):
    if axis == TIME:
        return 1.0
    degree = number(r.get("Discretization/Finite element degree"))
    return (degree or 2.0) + 1.0


def split(runs, axes, probe, fitted):
    """Per run: (time part, space part, solver part) at probe 0."""
    if not probe:
        return {}
    def key(r, skip):
        return tuple(r[a] for a in axes if a not in skip)
    tightest = min((float(r[TOL]) for r in runs), default=None) if TOL in axes else None
    def converged(r):
        if tightest is None:
            return r
        for s in runs:
            if key(s, (TOL,)) == key(r, (TOL,)) and float(s[TOL]) == tightest:
                return s
        return None
    def extrapolated(r, axis):
        """u*(axis -> 0) on the family of r at the tightest tolerance."""
        family = [s for s in runs if key(s, (axis, TOL)) == key(r, (axis, TOL))
                  and (tightest is None or float(s[TOL]) == tightest) and ok(s)]
        family.sort(key=lambda s: size(axis, s[axis]))
        if len(family) < 2:
            return None
        f, c = family[0], family[1]
        ratio = size(axis, c[axis]) / size(axis, f[axis])
        family_key = tuple((a, f[a]) for a in axes if a != axis)
        expected = theory_order(axis, f)
        order = fitted.get((axis, family_key))
        if order is None or order < 0.5 * expected:
            order = expected
        return richardson(probe_vector(f, probe), probe_vector(c, probe), ratio, order)
    out = {}
    for r in runs:
        if not ok(r):
            continue
        u = probe_vector(r, probe)
        c = converged(r)
        solver = distance(u, probe_vector(c, probe)) if tightest is not None and c else None
        base = probe_vector(c, probe) if c else u
        time = space = None
        if TIME in axes:
            star = extrapolated(r, TIME)
            time = distance(base, star) if star else None
        if REFINE in axes:
            star = extrapolated(r, REFINE)
            space = distance(base, star) if star else None
        out[r["label"]] = (time, space, solver)
    return out


def pareto(runs):
    good = sorted((r for r in runs if ok(r)),
                  key=lambda r: (float(r["wall_seconds"]), float(r["l2_error"])))
    front, best = [], float("inf")
    for r in good:
        e = float(r["l2_error"])
        if e < best:
            front.append(r)
            best = e
    return front


def fmt(x):
    return "-" if x is None else "%.3g" % x


COLUMNS = ["ok", "wall s", "iterations", "L2 error (m)", "probe error (m)",
           "energy error", "time part", "space part", "solver part", "Pareto"]

LEGEND = """Columns:

- wall s: the fastest of Sweep/Repeats runs of the grid point.
- L2 error (m): mass-weighted RMS of u - u_ref at the end time,
  sqrt(int rho |u - u_ref|^2 dV / int rho dV), at the quadrature points of
  the scene's mesh; absolute.
- probe error (m): the largest |u - u_ref| at a probe point over the times
  both runs have; absolute.
- energy error: |E - E_ref| of the total energy at the end time over the
  reference's largest elastic + kinetic energy; relative.
- time, space, solver part (m): the error at the first probe split by
  Richardson extrapolation along each swept axis (see scripts/plot_sweep.py);
  '-' where the grid does not allow it.
- Pareto: on the front of runs that no other run beats in both wall time
  and L2 error.
"""


def reference_text(directory):
    """What vbe sweep wrote about its reference run (older sweeps: none)."""
    try:
        with open(f"{directory}/reference.txt") as f:
            return f.read().strip()
    except OSError:
        return "the sweep's reference run"


def write_markdown(directory, reference, runs, axes, order_lines, parts, front):
    names = [a.split("/")[-1] for a in axes]
    with open(f"{directory}/sweep.md", "w") as md:
        md.write("Reference: %s. Errors are against it, at the end time.\n\n"
                 % reference_text(directory))
        md.write(LEGEND + "\n")
        md.write("| " + " | ".join(names + COLUMNS) + " |\n")
        md.write("|" + "---|" * (len(names) + len(COLUMNS)) + "\n")
        on_front = {r["label"] for r in front}
        for r in runs:
            t, s, v = parts.get(r["label"], (None, None, None))
            md.write("| " + " | ".join(r[a] for a in axes) + " | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n" % (
                "yes" if r["success"] == "1" else "no: " + r["failure"][:60],
                fmt(number(r["wall_seconds"])), r["iterations"],
                fmt(number(r["l2_error"]) if ok(r) else None),
                fmt(number(r["max_probe_error"]) if ok(r) else None),
                fmt(number(r["relative_energy_error"]) if ok(r) else None),
                fmt(t), fmt(s), fmt(v), "*" if r["label"] in on_front else ""))
        if order_lines:
            md.write("\nFitted orders (L2 error ~ C |x^p - x_ref^p|, x_ref "
                     "the reference's value of the axis, so that its own "
                     "error is part of the model; C x^p where the reference "
                     "is not finer along the axis):\n\n| axis | x | family | points | p | std. error |\n|---|---|---|---|---|---|\n")
            for axis, against, fam, n, p, se, _ in order_lines:
                md.write("| %s | %s | %s | %d | %.3f | %s |\n" % (
                    axis.split("/")[-1], against, fam, n, p,
                    "%.3f" % se if se is not None else "-"))


def plot(directory, runs, axes, order_lines, front):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: no sweep.png")
        return
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.2))
    along = axes[0]
    for key, group in families(runs, axes, along).items():
        good = [r for r in group if ok(r)]
        if not good:
            continue
        label = ", ".join("%s=%s" % (a.split("/")[-1], v) for a, v in key) or along
        ax1.loglog([float(r["wall_seconds"]) for r in good],
                   [float(r["l2_error"]) for r in good], "o-", label=label)
        if number(good[0][along]) is not None:
            ax2.loglog([size(along, r[along]) for r in good],
                       [float(r["l2_error"]) for r in good], "o-", label=label)
    if front:
        ax1.step([float(r["wall_seconds"]) for r in front],
                 [float(r["l2_error"]) for r in front], "k--", where="post",
                 lw=1, label="Pareto front")
        ax1.plot([float(r["wall_seconds"]) for r in front],
                 [float(r["l2_error"]) for r in front], "k*", ms=10)
    ax1.set_xlabel("wall time [s]")
    ax1.set_ylabel("L2 displacement error at end time [m]")
    ax1.set_title("work-precision (curves: %s varies)" % along.split("/")[-1])
    ax1.grid(True, which="both", lw=0.3)
    ax1.legend(fontsize=7)
    ax2.set_xlabel("h ~ 2^-r" if along == REFINE else along.split("/")[-1])
    ax2.set_ylabel("L2 displacement error at end time [m]")
    fitted = [l for l in order_lines if l[0] == along]
    ax2.set_title("error against %s; fitted p: %s" % (
        along.split("/")[-1], ", ".join("%.2f" % l[4] for l in fitted) or "-"))
    ax2.grid(True, which="both", lw=0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{directory}/sweep.png", dpi=110)


def main(directory):
    reference, runs, axes, probe = read(directory)
    order_lines = orders(runs, axes, reference)
    # Orders per family, with the tolerance at its tightest value where the
    # family still varies it (the split extrapolates converged runs only).
    fitted = {}
    for axis, _, _, _, p, _, key in order_lines:
        fitted[(axis, key)] = p
    parts = split(runs, axes, probe, fitted)
    front = pareto(runs)
    write_markdown(directory, reference, runs, axes, order_lines, parts, front)
    plot(directory, runs, axes, order_lines, front)


if __name__ == "__main__":
    main(sys.argv[1])
