"""Section 2: work against precision on the cantilever of section 1: the
fixed-dt runs of section 1 and adaptive runs, against the common reference."""
import math
import os
import subprocess
import time

from icommon import (COLORS, INTEGRATORS, SHORT, THREADS, history, read_rows, label_axes,
                     largest_error, loglog_at, loglog_extrapolate, plt, save, shown, stats,
                     vb, vt)
from orders import LOAD, SCENE

TOLERANCES = [1e-3, 1e-4, 1e-5, 1e-6]
TARGET = 1e-4


def adaptive_sets(name, tol):
    return LOAD + ["Time/Integrator=" + name, "Time/Time step=0.01",
                   "Time/Adaptive=true", "Time/Error tolerance=%g" % tol,
                   "Output/Time interval=0.01"]


TIMEOUT = 300        # s per vbe run


def run_section(work, orders, only=None, runs=("fixed", "adaptive"), old=None):
    """All integrators, or the adaptive runs of only merged into old (the
    fixed-dt rows are section 1's runs, kept as they are)."""
    ref = history(orders["common_folder"])
    res = {"curves": {}, "command": shown("run", SCENE, adaptive_sets("bdf2", 1e-4))}
    if old is not None:
        res["curves"] = dict(old["curves"])
    for name in INTEGRATORS:
        if only is not None and (name not in only or "adaptive" not in runs):
            continue
        fixed = [{"dt": x["dt"], "wall": x["wall"], "steps": x["steps"],
                  "newton": x["newton"], "rejections": x["rejections"],
                  "rel": x["rel_common"]} for x in orders["integrators"][name]["runs"]]
        if old is not None:
            fixed = old["curves"][name]["fixed"]
            res.setdefault("adaptive_before", dict(old.get("adaptive_before", {})))
            res["adaptive_before"][name] = [
                {k: p.get(k) for k in ("tol", "steps", "rejections", "rel", "wall", "pinned",
                                       "max_dt", "binary", "date")}
                for p in old["curves"][name]["adaptive"]]
        adaptive = []
        for tol in TOLERANCES:
            folder = os.path.join(work, "work_%s_%g" % (name, tol))
            cmd = vt.vbe_command(vb.VBE, "run", SCENE, [THREADS] + adaptive_sets(name, tol) +
                                 vt.output_sets(folder))
            try:
                done = vt.run(cmd, work, timeout=TIMEOUT)
            except subprocess.TimeoutExpired:
                done = None
            if done is not None and done.returncode != 0:
                raise SystemExit("work %s %g: vbe exit %d\n%s" % (
                    name, tol, done.returncode, done.stderr))
            e, t, umax = largest_error(history(folder), ref)
            st = stats(folder)
            adaptive.append({"tol": tol, "wall": st["wall"], "steps": st["steps"],
                             "newton": st["newton"], "rejections": st["rejections"],
                             "retries": st["retries"], "rel": e / umax, "t": t,
                             "folder": folder, "timeout": done is None, "binary": vb.VBE,
                             "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
            print("  adaptive %s %g: %d steps, rel error %.2e, %.1f s%s" % (
                name, tol, st["steps"], e / umax, st["wall"],
                ", TIMEOUT" if done is None else ""), flush=True)
        res["curves"][name] = {"fixed": fixed, "adaptive": adaptive}
    res["target"] = target(res)
    return res


def wall_at(points, err):
    return loglog_at([p["rel"] for p in points], [p["wall"] for p in points], err)


def target(res):
    out = {"curves": {}}
    for name, c in res["curves"].items():
        for kind in ("fixed", "adaptive"):
            out["curves"]["%s %s" % (name, kind)] = wall_at(c[kind], TARGET)
    second = {k: v for k, v in out["curves"].items()
              if not k.startswith("backward_euler") and v is not None}
    best = min(second, key=second.get) if second else None
    be = {k: v for k, v in out["curves"].items()
          if k.startswith("backward_euler") and v is not None}
    if be:
        bk = min(be, key=be.get)
        out["be"] = {"curve": bk, "wall": be[bk], "extrapolated": False}
    else:
        # BE does not reach the target: extrapolate each of its curves'
        # least-squares log-log line of wall against error; the cheaper one.
        cands = []
        for kind in ("fixed", "adaptive"):
            pts = res["curves"]["backward_euler"][kind]
            w, s = loglog_extrapolate([p["rel"] for p in pts], [p["wall"] for p in pts], TARGET)
            cands.append((w, kind, s))
        w, kind, s = min(cands)
        out["be"] = {"curve": "backward_euler " + kind, "wall": w, "slope": s,
                     "extrapolated": True,
                     "best_error": min(p["rel"] for k in ("fixed", "adaptive")
                                       for p in res["curves"]["backward_euler"][k])}
    if best:
        out["best"] = {"curve": best, "wall": second[best]}
        out["factor"] = out["be"]["wall"] / second[best]
        out["met"] = out["factor"] >= 5
    return out


def plot(res):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for name in INTEGRATORS:
        c = res["curves"][name]
        for kind, style in (("fixed", "o-"), ("adaptive", "s--")):
            pts = sorted(c[kind], key=lambda p: p["wall"])
            ax.loglog([p["wall"] for p in pts], [p["rel"] for p in pts], style,
                      color=COLORS[name], mfc="none" if kind == "adaptive" else None,
                      label="%s, %s" % (SHORT[name], kind))
    ax.axhline(TARGET, color="k", ls=":", lw=1, label="relative error 1e-4")
    label_axes(ax, "wall time [s] (one thread)", "largest tip error / largest |u_tip|",
               "work-precision, cantilever 0.2 s, ramped weight")
    save(fig, "integrators_work.png")


def pinned(res):
    """For each adaptive run, the steps whose dt is half the output interval
    (0.005 s) and their share: the output times clip dt, and the controller
    grows from the clipped dt. Read once from the run folders, then kept."""
    for c in res["curves"].values():
        for p in c["adaptive"]:
            if "pinned" not in p and os.path.isfile(os.path.join(p["folder"], "statistics.csv")):
                rows = read_rows(os.path.join(p["folder"], "statistics.csv"))[1:]
                p["pinned"] = sum(1 for r in rows if abs(float(r["dt"]) - 0.005) < 1e-9)
                p["max_dt"] = max(float(r["dt"]) for r in rows)
                rs = sorted(float(r["error_estimate"]) / p["tol"] for r in rows
                            if abs(float(r["dt"]) - 0.005) < 1e-9)
                p["pinned_r_median"] = rs[len(rs) // 2] if rs else None


def doc(res):
    pinned(res)
    tg = res["target"]
    lines = [
        "### 2. Work against precision (the same cantilever)", "",
        "Fixed dt: the runs of section 1 (dt = 0.02 to 0.0025 s). Adaptive: "
        "`Time/Adaptive = true`, first dt 0.01 s, `Output/Time interval = "
        "0.01`, `Error tolerance` = %s m, e.g." % ", ".join("%g" % t for t in TOLERANCES), "",
        "    " + res["command"], "",
        "Error: the largest |u_tip - u_ref| over the run divided by the largest "
        "|u_ref|, against the common reference of section 1 interpolated "
        "linearly to each run's times. Wall: statistics.csv `wall_seconds` of "
        "the last step (single-thread runs on a 2-core machine with another "
        "single-thread benchmark beside them: noisy by tens of percent).", "",
        "| integrator | run | steps | rejections | Newton its | wall s | relative tip error | steps at dt = 0.005 s | largest dt (s) | binary |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    for name in INTEGRATORS:
        c = res["curves"][name]
        for p in c["fixed"]:
            lines.append("| %s | dt = %g | %d | %d | %d | %.2f | %.2e | | | %s |" % (
                name, p["dt"], p["steps"], p["rejections"], p["newton"], p["wall"], p["rel"],
                p.get("binary", "?")))
        for p in c["adaptive"]:
            lines.append("| %s | adaptive, tol %g | %d | %d | %d | %.2f | %.2e | %s | %s | %s%s |" % (
                name, p["tol"], p["steps"], p["rejections"], p["newton"], p["wall"], p["rel"],
                p.get("pinned", "-"), "%.4g" % p["max_dt"] if "max_dt" in p else "-",
                p.get("binary", "?"), " (**timeout**)" if p.get("timeout") else ""))
    lines += ["", "Wall time at a relative tip error of 1e-4 (log-log interpolation "
              "along each curve; '-' where the curve does not reach or straddle it):", "",
              "| curve | wall s at 1e-4 |", "|---|---|"]
    for k, v in tg["curves"].items():
        lines.append("| %s | %s |" % (k, "%.2f" % v if v else "-"))
    be = tg["be"]
    lines.append("")
    if "best" in tg:
        how = ("extrapolated: backward Euler's best run reaches only %.1e, so its "
               "wall time at 1e-4 is read off the least-squares log-log line of "
               "wall against error of its %s runs (slope %.2f)" % (
                   be["best_error"], be["curve"].split()[-1], be["slope"])
               if be["extrapolated"] else "interpolated on its %s curve" % be["curve"].split()[-1])
        lines.append(
            "Target (the best second-order method needs at least 5x less wall "
            "time than backward Euler at 1e-4): **%s**. Best second-order: %s, "
            "%.2f s; backward Euler: %.3g s (%s); factor %.1f." % (
                "met" if tg["met"] else "not met", tg["best"]["curve"],
                tg["best"]["wall"], be["wall"], how, tg["factor"]))
        if be["extrapolated"]:
            f = res["curves"]["backward_euler"]["fixed"][-1]
            steps = f["steps"] * f["rel"] / TARGET
            lines.append(
                "")
            lines.append(
                "The fitted line's slope (-%.2f instead of -1) comes from noisy wall "
                "times; a second estimate from first order itself (section 1: "
                "fitted order 1.0): BE's error at dt = %g s is %.2e, so 1e-4 needs "
                "about %.0f x %.0f = %.0f steps, at the %.3f s per step of that "
                "run %.0f s, %.0fx the best second-order method's (not run)." % (
                    -be["slope"], f["dt"], f["rel"], f["steps"], f["rel"] / TARGET,
                    steps, f["wall"] / f["steps"], steps * f["wall"] / f["steps"],
                    steps * f["wall"] / f["steps"] / tg["best"]["wall"]))
    pin = [p for c in res["curves"].values() for p in c["adaptive"] if "pinned" in p]
    mp = next((p for p in res["curves"]["implicit_midpoint"]["adaptive"]
               if p["tol"] == 1e-5 and "pinned" in p), None)
    before = res.get("adaptive_before", {})
    if pin and before:
        bins = sorted(set(p.get("binary", "?") for p in pin))
        old = [p for v in before.values() for p in v if p.get("pinned") is not None]
        lines += ["", "Output times and the controller: a step shortened to land on "
                  "an output time (`Output/Time interval = 0.01`: two equal steps "
                  "of 0.005 s instead of a step and a sliver) used to cap the next "
                  "dt, so the controller grew from the clipped 0.005 s and was cut "
                  "again at the next output time: with the previous binary (%s) "
                  "%d of the %d adaptive steps had dt = 0.005 s exactly. The "
                  "adaptive rows above are rerun with %s, whose controller "
                  "continues from the larger of its proposal and the planned dt: "
                  "%d of %d steps at dt = 0.005 s (the split steps themselves remain; the "
                  "controller no longer continues from them). Steps per run, previous -> "
                  "now: %s." % (
                      ", ".join(sorted(set(p.get("binary", "?") for p in old))),
                      sum(p["pinned"] for p in old), sum(p["steps"] for p in old),
                      ", ".join(bins), sum(p["pinned"] for p in pin),
                      sum(p["steps"] for p in pin), "; ".join(
                          "%s tol %g: %d -> %d" % (SHORT[n], q["tol"], q["steps"], p["steps"])
                          for n in INTEGRATORS for q, p in zip(before.get(n, []),
                                                               res["curves"][n]["adaptive"])))]
    elif pin and mp and mp["pinned_r_median"] is not None:
        lines += ["", "Seen in the adaptive runs: the tolerances 1e-3 and 1e-4 "
                  "give the same steps as fixed dt = 0.01 s for Newmark and the "
                  "midpoint (the output interval caps dt at 0.01 s), and once a "
                  "step is split to land on an output time (two equal steps of "
                  "0.005 s instead of a step and a sliver) the controller grows "
                  "from the clipped 0.005 s, whose growth is again cut at the "
                  "next output time: %d of the %d adaptive steps here have dt = "
                  "0.005 s exactly (midpoint at tol 1e-5: %d of %d, with a median "
                  "estimate / tolerance r = %.2f on them, where dt = 0.01 s "
                  "would give about 8 r < 1 for an order-3 estimate). "
                  "`Output/Time interval` thus pins dt at half the interval "
                  "even where the estimate allows the full one: a vbe "
                  "controller issue worth fixing (grow from the unclipped "
                  "proposal)." % (
                      sum(p["pinned"] for p in pin), sum(p["steps"] for p in pin),
                      mp["pinned"], mp["steps"], mp["pinned_r_median"])]
    lines += [
        "", "Why: at a fixed error a first-order method needs the square of "
        "the steps a second-order one needs (error ~ dt against dt^2), while a "
        "step costs about the same (the same Newton iterations per step, one "
        "minimization each). The adaptive controller bounds the local error of "
        "x; its global error is a multiple of the tolerance, so the tolerance "
        "axis is not the error axis.",
        "", "![work-precision](integrators_work.png)", ""]
    return lines
