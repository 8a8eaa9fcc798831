"""Sections 4 and 5: work-precision sweeps on the default scene (dt x
tolerance; dt x mesh x degree, against one and the same reference) and the
tolerance advice drawn from them."""
import os
import shutil

from common import (DOC, ROOT, g, label_axes, norm, plot_sweep, plt, pm, probe,
                    save, sub, sweep)

END = 0.2
DTS = "0.02, 0.01, 0.005"
TOLS = "1e-3, 1e-6, 1e-9"
DEGREE_TOL = "1e-6"
DIVISOR = 4
TARGETS = [1e-2, 1e-3, 1e-4]
MESH = {0: "16 x 2 x 2", 1: "32 x 4 x 4"}


def summarize(directory, rows, command):
    """The runs of one sweep with vbe sweep's own error split and Pareto
    front (scripts/plot_sweep.py) and the tip vectors for ours."""
    reference, runs = rows[0], rows[1:]
    _, _, axes, probe_cols = plot_sweep.read(directory)
    order_lines = plot_sweep.orders(runs, axes)
    fitted = {}
    for axis, _, _, _, p, _, _ in order_lines:  # (.., slope, se, key)
        fitted.setdefault(axis, p)
    parts = plot_sweep.split(runs, axes, probe_cols, fitted)
    front = {r["label"] for r in plot_sweep.pareto(runs)}
    tip_ref = probe(reference, 0)
    out = []
    for r in runs:
        t, s, v = parts.get(r["label"], (None, None, None))
        ok = r["success"] == "1"
        out.append({
            "label": r["label"], "ok": ok,
            "dt": float(r["Time/Time step"]),
            "tol": r.get("Nonlinear solver/Tolerance", DEGREE_TOL),
            "degree": int(r.get("Discretization/Finite element degree") or 2),
            "refinements": int(r.get("Mesh/Global refinements") or 0),
            "steps": int(r["planned_steps"]),
            "wall": float(r["wall_seconds"]), "iterations": int(r["iterations"]),
            "linear": int(r["linear_iterations"]),
            "l2": float(r["l2_error"]) if ok else None,
            "probe": float(r["max_probe_error"]) if ok else None,
            "tip": probe(r, 0) if ok else None,
            "tip_end": norm(sub(probe(r, 0), tip_ref)) if ok else None,
            "energy": float(r["relative_energy_error"]) if ok else None,
            "vbe_time_part": t, "vbe_space_part": s, "vbe_solver_part": v,
            "pareto": r["label"] in front, "failure": r["failure"]})
    return {"command": command, "runs": out,
            "orders": [{"axis": a.split("/")[-1], "against": x, "family": f,
                        "n": n, "p": p, "se": se}
                       for a, x, f, n, p, se in order_lines],
            "fitted_used": fitted,
            "reference": {"wall": float(reference["wall_seconds"]),
                          "steps": int(reference["planned_steps"]),
                          "tip": tip_ref}}


def theory_split(runs):
    """Time and space parts at the tip, end time, with the orders of the
    theory: 1 in dt (Richardson on the two finest dt of the same element
    and mesh), degree + 1 in h (Richardson on the two meshes at the same dt
    and element). The difference of two runs is exact; only the factor
    depends on the order."""
    by = {(r["dt"], r["refinements"], r["degree"]): r for r in runs if r["ok"]}
    dts = sorted({r["dt"] for r in runs})
    for r in runs:
        if not r["ok"]:
            continue
        fine = by.get((dts[0], r["refinements"], r["degree"]))
        coarse = by.get((dts[1], r["refinements"], r["degree"]))
        if fine and coarse:
            star = [2 * f - c for f, c in zip(fine["tip"], coarse["tip"])]
            r["time_part"] = norm(sub(r["tip"], star))
        p = r["degree"] + 1
        r0 = by.get((r["dt"], 0, r["degree"]))
        r1 = by.get((r["dt"], 1, r["degree"]))
        if r0 and r1:
            d = norm(sub(r0["tip"], r1["tip"]))
            r["space_part"] = d * (2 ** p if r["refinements"] == 0 else 1) / (2 ** p - 1)


def run(work):
    scene = os.path.join(ROOT, "parameters", "default.prm")
    common = ["Time/End time=%g" % END, "Linear solver/Solver=auto"]
    cmd_a, dir_a, rows_a = sweep(scene, common + [
        "Sweep/Axes=Time/Time step = %s; Nonlinear solver/Tolerance = %s" % (DTS, TOLS),
        "Sweep/Reference refinements=1",
        "Sweep/Reference time step divisor=%d" % DIVISOR], work, "work_tolerance")
    cmd_b, dir_b, rows_b = sweep(scene, common + [
        "Nonlinear solver/Tolerance=" + DEGREE_TOL,
        "Sweep/Axes=Time/Time step = %s; Mesh/Global refinements = 0, 1; "
        "Discretization/Finite element degree = 1, 2" % DTS,
        "Sweep/Reference refinements=0",
        "Sweep/Reference time step divisor=%d" % DIVISOR], work, "work_degree")
    for src, dst in ((dir_a, "accuracy_work_precision.png"),
                     (dir_b, "accuracy_work_precision_degree.png")):
        if os.path.isfile(os.path.join(src, "sweep.png")):
            shutil.copy(os.path.join(src, "sweep.png"), os.path.join(DOC, dst))
    a = summarize(dir_a, rows_a, cmd_a)
    b = summarize(dir_b, rows_b, cmd_b)
    theory_split(b["runs"])
    return {"tolerance": a, "degree": b,
            "dt_ref": min(float(x) for x in DTS.split(",")) / DIVISOR}


def all_runs(res):
    return [dict(r, sweep=name) for name in ("tolerance", "degree")
            for r in res[name]["runs"] if r["ok"]]


def front(runs, key="probe"):
    out, best = [], float("inf")
    for r in sorted(runs, key=lambda r: (r["wall"], r[key])):
        if r[key] < best:
            out.append(r)
            best = r[key]
    return out


def plot(res):
    runs = all_runs(res)
    fig, ax = plt.subplots(figsize=(7.4, 5))
    marker = {(2, 0): "o", (1, 0): "v", (1, 1): "^", (2, 1): "s"}
    colour = {"1e-3": "C3", "1e-6": "C0", "1e-9": "C2"}
    for r in runs:
        ax.loglog(r["wall"], r["probe"], marker[(r["degree"], r["refinements"])],
                  color=colour[r["tol"]], mfc="none", ms=8)
    for (degree, refinements), m in sorted(marker.items()):
        ax.plot([], [], m, color="k", mfc="none",
                label="Q%d, %s" % (degree, MESH[refinements]))
    for tol, col in colour.items():
        ax.plot([], [], "-", color=col, label="tolerance " + tol)
    f = front(runs)
    for r in f:
        ax.annotate("dt %g" % r["dt"], (r["wall"], r["probe"]), fontsize=7,
                    xytext=(4, 3), textcoords="offset points")
    ax.step([r["wall"] for r in f], [r["probe"] for r in f], "k--", where="post",
            lw=1, label="Pareto front")
    for t in TARGETS:
        ax.axhline(t, color="grey", lw=0.6, ls=":")
    label_axes(ax, "wall time [s] (one run each; noisy machine)",
               "largest probe error over the run [m]",
               "default cantilever, %g s, both sweeps against one reference "
               "(labels: the front's dt)" % END, loc="lower left")
    save(fig, "accuracy_advice.png")


def describe(r):
    return "dt = %g, tolerance %s, Q%d on %s" % (
        r["dt"], r["tol"], r["degree"], MESH[r["refinements"]])


def doc(res):
    a, b = res["tolerance"], res["degree"]
    dt_ref = res["dt_ref"]
    lines = [
        "## 4. Work-precision on the default scene", "",
        "`parameters/default.prm` (16 x 2 x 2 Q2, Neo-Hookean E = 2e6 Pa, "
        "gravity from t = 0, consistent mass) shortened to %g s, with `Linear "
        "solver/Solver = auto` instead of the scene's `klu` (MUMPS below 1000 "
        "dofs, i.e. Q1 on the default mesh; CG with AMG or the p-multigrid "
        "above): KLU would make the reference (15.8k dofs) an order of "
        "magnitude slower ([performance.md](performance.md): 12x per step at "
        "10k Q2 dofs). Two sweeps with one and "
        "the same reference, Newton at 1e-11, dt = %g s, Q2 on the default "
        "mesh refined once (32 x 4 x 4), so that all %d runs compare:"
        % (END, dt_ref, len(all_runs(res))), "",
        "    " + a["command"], "    " + b["command"], "",
        "L2 = mass-weighted L2 error of the displacement at the end time "
        "(sweep.csv `l2_error`, m); probe = largest |u - u_ref| over all the "
        "run's times and both probes, tip and mid-span (`max_probe_error`; the "
        "tip dominates). Wall times: one run each on this 2-core machine while "
        "other benchmarks ran, differences below ~30 %% are noise. The "
        "reference (%d steps) took %.0f s and %.0f s in the two sweeps."
        % (a["reference"]["steps"], a["reference"]["wall"], b["reference"]["wall"]),
        "", "### Time step x nonlinear tolerance (Q2, default mesh)", "",
        "Time and solver parts: vbe sweep's split at the tip, end time "
        "(sweep.md; solver = distance to the same dt at tolerance 1e-9, time = "
        "distance to the Richardson extrapolation dt -> 0 of the two finest dt).",
        "",
        "| dt (s) | tolerance | wall s | Newton its | L2 error (m) | probe error (m) | time part (m) | solver part (m) | Pareto (L2) |",
        "|---|---|---|---|---|---|---|---|---|"]
    for r in a["runs"]:
        lines.append("| %g | %s | %.2f | %d | %s | %s | %s | %s | %s |" % (
            r["dt"], r["tol"], r["wall"], r["iterations"], g(r["l2"]),
            g(r["probe"]), g(r["vbe_time_part"]), g(r["vbe_solver_part"]),
            "*" if r["pareto"] else ""))
    runs_a = {(r["dt"], r["tol"]): r for r in a["runs"] if r["ok"]}
    dts = sorted({r["dt"] for r in a["runs"]}, reverse=True)
    solver_share = max(runs_a[(d, "1e-3")]["vbe_solver_part"] /
                       runs_a[(d, "1e-3")]["vbe_time_part"] for d in dts)
    its = {t: sum(r["iterations"] for r in a["runs"] if r["tol"] == t)
           for t in ("1e-3", "1e-6", "1e-9")}
    walls = {t: sum(r["wall"] for r in a["runs"] if r["tol"] == t)
             for t in ("1e-3", "1e-6", "1e-9")}
    orders = [o for o in a["orders"] if o["axis"] == "Time step"]
    spread = max(abs(runs_a[(d, t)]["l2"] / runs_a[(d, "1e-9")]["l2"] - 1)
                 for d in dts for t in ("1e-3", "1e-6"))
    tighter = max((1 - r["l2"] / runs_a[(r["dt"], "1e-3")]["l2"] for r in a["runs"]
                   if r["ok"] and r["pareto"] and r["tol"] != "1e-3"), default=None)
    ratios = [runs_a[(dts[i], "1e-9")]["probe"] / runs_a[(dts[i + 1], "1e-9")]["probe"]
              for i in range(len(dts) - 1)]
    lines += [
        "",
        "Fitted order in dt (L2, every tolerance): %s; probe error ratios per "
        "halving %s (order 1 against this reference: %s)." % (
            pm(orders[0]["p"], orders[0]["se"]),
            ", ".join("%.2f" % x for x in ratios),
            ", ".join("%.2f" % ((dts[i] - dt_ref) / (dts[i + 1] - dt_ref))
                      for i in range(len(dts) - 1))),
        "",
        "![work-precision, dt x tolerance](accuracy_work_precision.png)", "",
        "What the split shows: the time error dominates completely. Even "
        "tolerance 1e-3 (relative gradient) leaves a solver part of at most "
        "%.0e of the time part; the L2 errors of 1e-3, 1e-6 and 1e-9 agree to "
        "%.0e relative, while 1e-3 takes %d Newton iterations against %d "
        "(1e-6) and %d (1e-9), and %.0f s against %.0f s and %.0f s over the "
        "three dt (the test is relative to the gradient at the predictor, and "
        "Newton's last, quadratically convergent iteration lands far below "
        "it). On the L2 Pareto front: %s%s; the fitted \"order\" along the "
        "tolerance axis in sweep.md is 0." % (
            solver_share, spread, its["1e-3"], its["1e-6"], its["1e-9"],
            walls["1e-3"], walls["1e-6"], walls["1e-9"],
            "; ".join("dt = %g s at %s" % (r["dt"], r["tol"]) for r in a["runs"]
                      if r["pareto"]),
            " (the tighter tolerances on it lower the L2 error of the 1e-3 run "
            "by %.0e relative at most: the front counts any decrease)" % tighter
            if tighter else ""),
        ""]
    lines += doc_degree(b, dt_ref)
    lines += doc_advice(res)
    return lines


def doc_degree(b, dt_ref):
    lines = [
        "### Time step x mesh x degree (tolerance %s)" % DEGREE_TOL, "",
        "Time and space parts at the tip, end time, two ways: vbe sweep's "
        "(sweep.md) and with the orders of the theory (order 1 in dt, p + 1 in "
        "h, applied to the same run differences; see the note below on why "
        "they differ).", "",
        "| dt (s) | mesh | element | wall s | Newton its | L2 error (m) | probe error (m) | time part (m) | space part (m) | vbe's time part | vbe's space part | Pareto (L2) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in b["runs"]:
        lines.append("| %g | %s | Q%d | %.2f | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            r["dt"], MESH[r["refinements"]], r["degree"], r["wall"], r["iterations"],
            g(r["l2"]), g(r["probe"]), g(r.get("time_part")), g(r.get("space_part")),
            g(r["vbe_time_part"]), g(r["vbe_space_part"]),
            "*" if r["pareto"] else ""))
    ok = [r for r in b["runs"] if r["ok"]]
    q1 = [r for r in ok if r["degree"] == 1]
    q2 = [r for r in ok if r["degree"] == 2]
    fine_dt = min(r["dt"] for r in ok)
    q2_time = min(r["time_part"] for r in q2 if r["dt"] == fine_dt)
    q2_space = max(r["space_part"] for r in q2 if r["refinements"] == 0)
    q1_space = [r["space_part"] for r in q1 if r["refinements"] == 0]
    q1_diff = [r["space_part"] * 3 / 4 for r in q1 if r["refinements"] == 0]
    q2_diff = [r["space_part"] * 7 / 8 for r in q2 if r["refinements"] == 0]
    q1_best = min((r for r in q1 if r["refinements"] == 0), key=lambda r: r["l2"])
    q2_same = next(r for r in q2 if r["refinements"] == 0 and r["dt"] == q1_best["dt"])
    ref_orders = [o for o in b["orders"] if o["axis"] == "Global refinements"]
    dt_orders = [o for o in b["orders"] if o["axis"] == "Time step"]
    used = b["fitted_used"]
    lines += [
        "",
        "Fitted orders in dt (L2): %s. Along the refinements (2 points, no "
        "standard error): %s." % (
            "; ".join("%s: %s" % (o["family"].replace("Global refinements", "refinements")
                                  .replace("Finite element degree", "degree"),
                                  pm(o["p"], o["se"])) for o in dt_orders),
            ", ".join("%.2f" % o["p"] for o in ref_orders)),
        "",
        "![work-precision, dt x mesh x degree](accuracy_work_precision_degree.png)",
        "",
        "What the split shows: for Q2 the time error dominates at every dt "
        "swept: the space part of the default mesh is at most %s m at the tip, "
        "against a time part of %s m at dt = %g s, so refining the Q2 mesh "
        "changes nothing visible (and costs 7x per run). For Q1 the space "
        "part (%s to %s m on the default mesh: 2 x 2 linear cells across the "
        "section bend too stiffly; the two Q1 meshes differ by %s to %s m at "
        "the tip, Q2's by %s to %s m) is as large as the time part. The L2 error at the end time makes "
        "Q1 on the default mesh look best (the L2 Pareto front is %s; "
        "L2 %s m at dt = %g s against %s m for Q2) because its errors cancel: "
        "BE's tip is below the reference at t = %g s, the stiff Q1 tip above "
        "it. Over the whole run (probe error: %s m for Q1 against %s m for "
        "Q2 at that dt) the cancellation does not hold, so section 5 ranks by "
        "the probe error." % (
            g(q2_space), g(q2_time), fine_dt, g(min(q1_space)), g(max(q1_space)),
            g(min(q1_diff)), g(max(q1_diff)), g(min(q2_diff)), g(max(q2_diff)),
            "; ".join("Q%d on %s at dt = %g s" % (r["degree"], MESH[r["refinements"]],
                                                  r["dt"]) for r in b["runs"] if r["pareto"]),
            g(q1_best["l2"]), q1_best["dt"], g(q2_same["l2"]), END,
            g(q1_best["probe"]), g(q2_same["probe"])),
        "",
        "Note on vbe sweep's split (scripts/plot_sweep.py): it extrapolates "
        "every family with one order per axis, the first family's fitted "
        "slope (here %s in dt, from Q1, and %s in h). Along the refinements "
        "that slope is negative because the reference shares the refined "
        "mesh and the time error dominates, so its Richardson factor 1/(2^p - 1) "
        "is negative and its space parts are wrong: e.g. the refined Q2 mesh "
        "gets a larger space part than the default one. The columns 'time "
        "part' and 'space part' above use the theory's orders instead." % (
            "%.2f" % used.get("Time/Time step", float("nan")),
            "%.2f" % used.get("Mesh/Global refinements", float("nan"))),
        ""]
    return lines


def doc_advice(res):
    runs = all_runs(res)
    dt_ref = res["dt_ref"]
    q2 = [r for r in runs if r["degree"] == 2 and r["refinements"] == 0
          and r["tol"] == "1e-3"]
    # BE's error constant: probe error = C (dt - dt_ref) against this reference.
    consts = [r["probe"] / (r["dt"] - dt_ref) for r in q2]
    C = sum(consts) / len(consts)
    per_step = {k: min(r["wall"] / r["steps"] for r in runs
                       if (r["degree"], r["refinements"]) == k) for k in
                ((2, 0), (2, 1))}
    space = max(r["space_part"] for r in res["degree"]["runs"]
                if r["ok"] and r["degree"] == 2 and r["refinements"] == 0)
    q1_space = min(r["space_part"] for r in res["degree"]["runs"]
                   if r["ok"] and r["degree"] == 1 and r["refinements"] == 0)
    its = {t: sum(r["iterations"] for r in res["tolerance"]["runs"]
                  if r["tol"] == t) for t in ("1e-3", "1e-9")}
    lines = [
        "## 5. Tolerance advice (default cantilever, %g s)" % END, "",
        "For each target of the probe error (largest |u - u_ref| over the run, "
        "tip and mid-span), the fastest of the %d runs of section 4 that meets "
        "it. Wall times: one run each, noisy." % len(runs), "",
        "| target probe error (m) | fastest run that meets it | wall s | probe error (m) | fastest Q2 run that meets it | wall s | probe error (m) |",
        "|---|---|---|---|---|---|---|"]
    for t in TARGETS:
        good = [r for r in runs if r["probe"] <= t]
        good_q2 = [r for r in good if r["degree"] == 2]
        cells = []
        for pool in (good, good_q2):
            if pool:
                r = min(pool, key=lambda r: r["wall"])
                cells += [describe(r), "%.2f" % r["wall"], g(r["probe"])]
            else:
                cells += ["none (best: %s m)" % g(min(r["probe"] for r in runs)), "", ""]
        lines.append("| %g | %s |" % (t, " | ".join(cells)))
    lines += [
        "",
        "The smallest dt swept, %g s, reaches %s m at best. Beyond it, from the "
        "measured constant (probe error = C (dt - dt_ref) with C = %.2f m/s "
        "for Q2 on the default mesh, the ratios above being those of order 1) "
        "and the measured cost per step (%.2f s for Q2 on the default mesh, "
        "%.2f s refined once), predicted, not run:" % (
            min(r["dt"] for r in runs), g(min(r["probe"] for r in runs)), C,
            per_step[(2, 0)], per_step[(2, 1)]), "",
        "| target probe error (m) | dt (s) | steps for %g s | mesh | predicted wall s |" % END,
        "|---|---|---|---|---|"]
    for t in TARGETS[1:]:
        dt = t / C
        steps = END / dt
        refined = space > 0.3 * t
        lines.append("| %g | %.2g | %d | Q2 on %s%s | %.0f |" % (
            t, dt, round(steps), MESH[1 if refined else 0],
            " (the default mesh's space part, %s m, is too close)" % g(space)
            if refined else "", steps * per_step[(2, 1 if refined else 0)]))
    lines += [
        "",
        "Such targets also need a better reference than this one: its own "
        "time error (dt = %g s) is about C dt_ref = %s m." % (dt_ref, g(C * dt_ref)),
        "",
        "What follows: (1) on this scene the nonlinear tolerance does not "
        "matter for the error from 1e-3 down (relative gradient test): take "
        "1e-3 (1e-4 for margin); it saves %.0f %% of the Newton iterations of "
        "1e-9. (2) The time error dominates and is first order in dt: each "
        "digit costs 10x the steps; with Q2, 1e-2 m needs dt = %s s, 1e-3 m "
        "about %.1g s. (3) Q2 on the default mesh has a space error of about "
        "%s m at the tip (estimated at order 3); Q1 on it about %s m, and no "
        "dt takes it below that."
        % (100 * (1 - its["1e-3"] / its["1e-9"]),
           g(max(r["dt"] for r in runs if r["degree"] == 2 and r["probe"] <= 1e-2))
           if any(r["degree"] == 2 and r["probe"] <= 1e-2 for r in runs) else "-",
           1e-3 / C, g(space), g(q1_space)),
        "", "![all runs, one reference](accuracy_advice.png)", ""]
    return lines


def summary(res):
    a = res["tolerance"]
    share = max(r["vbe_solver_part"] / r["vbe_time_part"] for r in a["runs"]
                if r["ok"] and r["tol"] == "1e-3")
    return ["| default scene (%g s), Q2 on its mesh: largest probe error at "
            "dt = %s s | %s m; solver part at tolerance 1e-3 at most %.0e of the "
            "time part | halves with dt |" % (END, " / ".join("%g" % x["dt"] for x in a["runs"] if x["tol"] == "1e-9"),
                      " / ".join(g(x["probe"]) for x in a["runs"] if x["tol"] == "1e-9"),
                      share)]
