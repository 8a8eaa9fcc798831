"""Section 1: backward Euler's order in dt on the peer cantilever, with
the scene's step load (gravity from t = 0) and with the same weight ramped
in smoothly."""
import math
import os
import sys

from common import (ROOT, fit, label_axes, norm, plt, pm, probe_rows,
                    read_rows, save, sub, sweep)

TIME_STEPS = ["0.02", "0.01", "0.005", "0.0025"]
DIVISOR = 8
END = 0.2
# The same weight, switched on smoothly: rho g sin^2(pi t / (2 T)), T = end time.
RAMP = "0; 0; -9810*sin(pi*t/%g)^2" % (2 * END)
VARIANTS = [
    ("gravity", "gravity switched on at t = 0 (the scene as it is)", []),
    ("ramp", "the same weight ramped in smoothly",
     ["Loads/Gravity=0, 0, 0", "Loads/Body force=" + RAMP]),
]


def tip_history(folder):
    """time -> tip displacement (probe 0) from a run's probes.csv."""
    rows = probe_rows(read_rows(os.path.join(folder, "probes.csv")), 0)
    return {round(float(r["time"]), 9): [float(r[k]) for k in ("ux", "uy", "uz")]
            for r in rows}


def run_folder(sweep_dir, label):
    """Where vbe sweep ran a grid point (its folder_name of the label)."""
    name = "".join(c if c.isalnum() or c in ".-" else "-" if c == "=" else "_"
                   for c in label)
    return os.path.join(os.path.dirname(sweep_dir), "sweep-runs", name)


def analysis(sweep_dir, rows):
    ref, runs = rows[0], rows[1:]
    if not all(r["success"] == "1" for r in runs):
        sys.exit("order in dt: a run failed: %r" % [r["failure"] for r in runs])
    dts = [float(r["Time/Time step"]) for r in runs]
    dt_ref = min(dts) / DIVISOR
    href = tip_history(run_folder(sweep_dir, "reference"))
    hist = [tip_history(run_folder(sweep_dir, r["label"])) for r in runs]
    l2 = [float(r["l2_error"]) for r in runs]
    end = max(href)
    tip_end = [norm(sub(h[end], href[end])) for h in hist]
    # Largest tip error over the run (the times every run shares with the
    # reference) and when it happens.
    peak = []
    for h in hist:
        errs = [(norm(sub(u, href[t])), t) for t, u in h.items() if t in href and t > 0]
        peak.append(max(errs))
    tip_max = [e for e, _ in peak]
    # Reference-free, Richardson at order 1: u(dt) - u* ~ 2 (u(dt) - u(dt/2)),
    # at the end time and as the largest difference over the coarser run's times.
    d_end = [norm(sub(hist[i][end], hist[i + 1][end])) for i in range(len(runs) - 1)]
    d_max = [max(norm(sub(u, hist[i + 1][t])) for t, u in hist[i].items() if t > 0)
             for i in range(len(runs) - 1)]

    def ratios(xs):
        return [xs[i] / xs[i + 1] for i in range(len(xs) - 1)]

    def local(xs):
        return [math.log2(x) for x in ratios(xs)]

    return {
        "dt_ref": dt_ref, "reference_wall": float(ref["wall_seconds"]),
        "tip_ref_end": href[end],
        "runs": [{"dt": d, "steps": int(r["planned_steps"]),
                  "wall": float(r["wall_seconds"]),
                  "iterations": int(r["iterations"]), "l2": e, "tip_end": te,
                  "tip_max": tm, "t_max": p[1],
                  "richardson_end": 2 * d_end[i] if i < len(d_end) else None,
                  "richardson_max": 2 * d_max[i] if i < len(d_max) else None}
                 for i, (d, r, e, te, tm, p) in enumerate(
                     zip(dts, runs, l2, tip_end, tip_max, peak))],
        "ratios": {"l2": ratios(l2), "tip_end": ratios(tip_end),
                   "tip_max": ratios(tip_max)},
        "bias_ratios": [(dts[i] - dt_ref) / (dts[i + 1] - dt_ref)
                        for i in range(len(dts) - 1)],
        "fit": {"l2": fit(dts, l2), "tip_end": fit(dts, tip_end),
                "tip_max": fit(dts, tip_max),
                "l2_corrected": fit([d - dt_ref for d in dts], l2),
                "tip_max_corrected": fit([d - dt_ref for d in dts], tip_max)},
        "richardson_orders": {"tip_end": local(d_end), "tip_max": local(d_max)},
        "richardson_fit": {"tip_end": fit(dts[:-1], d_end),
                           "tip_max": fit(dts[:-1], d_max)},
    }


def run(work):
    scene = os.path.join(ROOT, "bench", "performance", "cantilever.prm")
    out = {}
    for name, title, extra in VARIANTS:
        sets = ["Time/End time=%g" % END] + extra + [
            "Sweep/Axes=Time/Time step = " + ", ".join(TIME_STEPS),
            "Sweep/Reference refinements=0",
            "Sweep/Reference time step divisor=%d" % DIVISOR]
        command, directory, rows = sweep(scene, sets, work, "time_" + name)
        out[name] = dict(analysis(directory, rows), command=command, title=title)
    return out


def plot(res):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    for ax, (name, title, _) in zip(axes, VARIANTS):
        v = res[name]
        runs = v["runs"]
        dts = [r["dt"] for r in runs]
        ax.loglog(dts, [r["tip_max"] for r in runs], "s-",
                  label="largest tip error over the run")
        ax.loglog(dts[:-1], [r["richardson_max"] for r in runs[:-1]], "^--",
                  label="its Richardson estimate 2 max|u(dt) - u(dt/2)|")
        ax.loglog(dts, [r["tip_end"] for r in runs], "d-",
                  label="tip error at the end time")
        ax.loglog(dts, [r["l2"] for r in runs], "o-",
                  label="mass-weighted L2 error at the end time")
        c = runs[-1]["tip_max"] / dts[-1]
        ax.loglog(dts, [c * d for d in dts], "k:", lw=1, label="slope 1")
        label_axes(ax, "time step dt [s]", title="%s\nfitted p: L2 %s, largest "
                   "tip error %s" % (title, pm(*v["fit"]["l2"]),
                                     pm(*v["fit"]["tip_max"])))
    axes[0].set_ylabel("error against the reference [m]")
    fig.suptitle("backward Euler, peer cantilever (Q1 20 x 4 x 4, Neo-Hookean), "
                 "%g s, reference dt / %d on the same mesh" % (END, DIVISOR),
                 fontsize=10)
    save(fig, "accuracy_time.png")


def listing(xs):
    return ", ".join("%.2f" % x for x in xs)


def table(v):
    r = v["runs"]
    q = v["ratios"]

    def ratio(key, i):
        return "%.2f" % q[key][i] if i < len(q[key]) else ""

    lines = [
        "| dt (s) | steps | Newton its | wall s | L2 error, end (m) | ratio | tip error, end (m) | ratio | largest tip error (m) | at t (s) | ratio | its Richardson estimate (m) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, x in enumerate(r):
        lines.append("| %g | %d | %d | %.2f | %.3e | %s | %.3e | %s | %.3e | %g | %s | %s |" % (
            x["dt"], x["steps"], x["iterations"], x["wall"], x["l2"], ratio("l2", i),
            x["tip_end"], ratio("tip_end", i), x["tip_max"], x["t_max"],
            ratio("tip_max", i),
            "%.3e" % x["richardson_max"] if x["richardson_max"] else ""))
    f, ro = v["fit"], v["richardson_orders"]
    lines += [
        "",
        "- Fitted orders (least squares of log error against log dt, ± "
        "standard error): L2 at the end time **%s** (what sweep.md reports), "
        "tip at the end time %s, largest tip error **%s**; against dt - dt_ref "
        "(the reference's own error makes a first-order error C (dt - dt_ref), "
        "whose ratios here are %s): L2 %s, largest tip error %s." % (
            pm(*f["l2"]), pm(*f["tip_end"]), pm(*f["tip_max"]),
            listing(v["bias_ratios"]), pm(*f["l2_corrected"]),
            pm(*f["tip_max_corrected"])),
        "- Richardson, without the reference: the observed order log2(|u(4dt) "
        "- u(2dt)| / |u(2dt) - u(dt)|) is %s for the largest difference over the "
        "run and %s at the end time (triples from dt = 0.02 and 0.01); the "
        "estimate 2 max|u(dt) - u(dt/2)| of the largest error is in the last "
        "column." % (listing(ro["tip_max"]), listing(ro["tip_end"])),
        ""]
    return lines


def doc(res):
    gr, ra = res["gravity"], res["ramp"]
    peak, first = gr["runs"][-1], gr["runs"][0]
    lines = [
        "## 1. Order in dt (the peer cantilever)", "",
        "`bench/performance/cantilever.prm` (the scene compared with FEniCSx in "
        "[performance.md](performance.md): 1 x 0.2 x 0.2 m, 20 x 4 x 4 Q1, "
        "Neo-Hookean E = 1e6 Pa, gravity, consistent mass, Newton at relative "
        "gradient tolerance 1e-8), shortened to %g s (a fifth of the first "
        "bending period; the tip falls %.2f m):" % (END, -gr["tip_ref_end"][2]), "",
        "    " + gr["command"], "",
        "Reference: Newton at 1e-11, dt = %g s (the smallest dt / %d), the same "
        "mesh (`Reference refinements = 0`): the errors are time errors only. "
        "L2: the mass-weighted L2 error of the displacement at the end time "
        "(sweep.csv `l2_error`); tip: |u(1, 0.1, 0.1) - u_ref| at the end time "
        "and the largest over the run (from each run's probes.csv, at the times "
        "it shares with the reference); ratio: error(dt) / error(dt/2). The "
        "reference took %.0f s." % (gr["dt_ref"], DIVISOR, gr["reference_wall"]),
        "", "### Gravity switched on at t = 0 (the scene as it is)", ""]
    lines += table(gr)
    lines += [
        "The largest error over the run halves with dt from dt = 0.01 s on "
        "(ratios %s, fitted %s; against the ratios of an exact order 1 it is "
        "still slightly pre-asymptotic at dt = 0.02 s). The errors at the end "
        "time do not yet (ratios %s for L2): "
        "the step load excites the higher bending modes too, which BE damps "
        "strongly at these dt (beam theory: the second mode has omega_2 = 6.27 "
        "omega_1 = 40 rad/s, omega_2 dt = 0.8 at dt = 0.02 s, an energy factor "
        "0.61 per step (section 3), and 0.1 at dt = 0.0025 s), and the tip "
        "error peaks at t = %g to %g s and is %.0fx (dt = %g s) to %.0fx (dt = %g "
        "s) smaller at the end time, where it "
        "is the remainder of terms of both signs that are not yet asymptotic. "
        "The same run with the weight switched on smoothly excites those modes "
        "only weakly:" % (
            listing(gr["ratios"]["tip_max"]), pm(*gr["fit"]["tip_max"]),
            listing(gr["ratios"]["l2"]),
            min(x["t_max"] for x in gr["runs"]), max(x["t_max"] for x in gr["runs"]),
            peak["tip_max"] / peak["tip_end"], peak["dt"],
            first["tip_max"] / first["tip_end"], first["dt"]),
        "", "### The same weight ramped in smoothly", "",
        "`Loads/Gravity = 0, 0, 0`, `Loads/Body force = %s` (rho g sin^2(pi t / "
        "%g): load, rate and jerk-free start at t = 0, the full weight at t = "
        "%g s):" % (RAMP, 2 * END, END), "",
        "    " + ra["command"], ""]
    lines += table(ra)
    lines += [
        "What holds: backward Euler in vbe is first order in dt. With the smooth "
        "load every measure shows it (fitted %s on the L2 error, %s against dt - "
        "dt_ref; ratios %s against the %s of an exact order 1 with this "
        "reference), and the Richardson estimate 2 |u(dt) - u(dt/2)| predicts "
        "the error. With the scene's step load the largest error over the run "
        "nearly does (ratios %s), but the end-time L2 error that vbe sweep fits "
        "gives %s over this dt range: an order fitted at one instant is the "
        "method's order only once the solution is smooth in time there." % (
            pm(*ra["fit"]["l2"]), pm(*ra["fit"]["l2_corrected"]),
            listing(ra["ratios"]["l2"]), listing(ra["bias_ratios"]),
            listing(gr["ratios"]["tip_max"]), pm(*gr["fit"]["l2"])),
        "", "![order in dt](accuracy_time.png)", ""]
    return lines


def summary(res):
    out = []
    for name, title, _ in VARIANTS:
        v = res[name]
        out.append("| order in dt, peer cantilever, %s: largest tip error / L2 "
                   "error at the end time (fitted) | %s / %s (ratios per halving "
                   "%s / %s) | 1 |" % (
                       title, pm(*v["fit"]["tip_max"]), pm(*v["fit"]["l2"]),
                       listing(v["ratios"]["tip_max"]), listing(v["ratios"]["l2"])))
    return out
