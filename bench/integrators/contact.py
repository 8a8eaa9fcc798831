"""Section 3: the contact impact of parameters/contact_impact.prm (a soft
disc hits the floor at 10 m/s) with fixed and adaptive steps, against a
fine BDF2 reference."""
import os
import subprocess
import time

from icommon import (COLORS, INTEGRATORS, ROOT, SHORT, THREADS, at, vb, vt, fit, history, label_axes,
                     listing, norm, plt, ratios, read_rows, run, save, shown, stats, sub)

SCENE = os.path.join(ROOT, "parameters", "contact_impact.prm")
DT = 0.1
FIXED = [DT, DT / 2, DT / 4, DT / 8]
TOLERANCES = [1e-2, 1e-3, 1e-4, 1e-5]
REF_INTEGRATOR, REF_DIVISOR, CHECK_DIVISOR = "bdf2", 512, 256
PROBES = 2


def histories(folder):
    return [history(folder, k) for k in range(PROBES)]


def error(folder, refs):
    """Largest |u - u_ref| over the probes and the run's times, over the
    largest |u_ref|."""
    e, scale = 0.0, 0.0
    for k, ref in enumerate(refs):
        h = history(folder, k)
        e = max([e] + [norm(sub(u, at(ref, t))) for t, u in zip(*h) if t > 0])
        scale = max([scale] + [norm(u) for u in ref[1]])
    return e / scale


FAILED = []
TIMEOUT = 300        # s per vbe run; a run that takes longer is recorded as a timeout
TIMEOUTS = []


def one(work, label, sets):
    """Runs the scene; a failed simulation (exit 1) or a timeout is kept as
    a result (the steps it wrote)."""
    folder = os.path.join(work, label)
    cmd = vt.vbe_command(vb.VBE, "run", SCENE, [THREADS] + list(sets) + vt.output_sets(folder))
    try:
        done = vt.run(cmd, work, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        TIMEOUTS.append(label)
        return folder
    if done.returncode == 1:
        FAILED.append(label)
    elif done.returncode != 0:
        raise SystemExit("contact %s: vbe exit %d\n%s" % (label, done.returncode, done.stderr))
    return folder


def stamp(x, label):
    """The binary and date of a run, whether it failed or timed out, and
    its steps that fell back to the fallback scheme (integrator_fallback)."""
    x["binary"] = vb.VBE
    x["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    x["timeout"] = label in TIMEOUTS
    rows = read_rows(os.path.join(x["folder"], "statistics.csv"))[1:]
    if rows and "integrator_fallback" in rows[0]:
        x["fallbacks"] = sum(int(float(r["integrator_fallback"] or 0)) for r in rows)
    return x


def run_section(work, only=None, runs=("fixed", "adaptive"), old=None):
    """All integrators, or (only, runs) merged into the old result: the
    reference runs are then not repeated (fixed-dt BDF2, which the
    binaries' changes do not touch)."""
    if only is None:
        refs = {}
        for div in (REF_DIVISOR, CHECK_DIVISOR):
            refs[div] = one(work, "contact_ref_%d" % div,
                            ["Time/Integrator=" + REF_INTEGRATOR, "Time/Time step=%.17g" % (DT / div)])
        ref = histories(refs[REF_DIVISOR])
        rows = read_rows(os.path.join(refs[REF_DIVISOR], "statistics.csv"))
        touching = [float(r["time"]) for r in rows if float(r["contact_force"]) > 0]
        res = {"reference": "%s at dt = %g s (dt / %d)" % (REF_INTEGRATOR, DT / REF_DIVISOR, REF_DIVISOR),
               "reference_check": error(refs[CHECK_DIVISOR], ref),
               "reference_wall": stats(refs[REF_DIVISOR])["wall"],
               "contact": [min(touching), max(touching)] if touching else None,
               "command": shown("run", SCENE, ["Time/Integrator=bdf2", "Time/Adaptive=true",
                                               "Time/Error tolerance=0.001"]),
               "integrators": {}, "failed": FAILED, "timeouts": TIMEOUTS}
    else:
        res = dict(old)
        res["integrators"] = dict(old["integrators"])
        ref = histories(os.path.join(work, "contact_ref_%d" % REF_DIVISOR))
        rerun = ["contact_%s_%s" % (n, ("%g" % d) if k == "fixed" else "tol%g" % d)
                 for n in only for k in runs for d in (FIXED if k == "fixed" else TOLERANCES)]
        FAILED.extend(l for l in old.get("failed", []) if l not in rerun)
        TIMEOUTS.extend(l for l in old.get("timeouts", []) if l not in rerun)
        res["failed"], res["timeouts"] = FAILED, TIMEOUTS
    for name in INTEGRATORS:
        if only is not None and name not in only:
            continue
        prev = (old or {}).get("integrators", {}).get(name, {})
        fixed, adaptive = prev.get("fixed", []), prev.get("adaptive", [])
        if only is None or "fixed" in runs:
            fixed = []
            for dt in FIXED:
                label = "contact_%s_%g" % (name, dt)
                f = one(work, label, ["Time/Integrator=" + name, "Time/Time step=%.17g" % dt])
                fixed.append(stamp(dict(stats(f), dt=dt, rel=error(f, ref), folder=f), label))
                print("  contact %s dt %g: %d steps, end %.4g, rel %.2e, fallbacks %s" % (
                    name, dt, fixed[-1]["steps"], fixed[-1]["end"], fixed[-1]["rel"],
                    fixed[-1].get("fallbacks")), flush=True)
        if only is None or "adaptive" in runs:
            adaptive = []
            for tol in TOLERANCES:
                label = "contact_%s_tol%g" % (name, tol)
                f = one(work, label, ["Time/Integrator=" + name, "Time/Adaptive=true",
                                      "Time/Error tolerance=%g" % tol])
                st = stats(f)
                sr = read_rows(os.path.join(f, "statistics.csv"))
                adaptive.append(stamp(dict(st, tol=tol, rel=error(f, ref), folder=f,
                                           dts=[(float(r["time"]), float(r["dt"])) for r in sr[1:]]),
                                      label))
                print("  contact %s tol %g: %d steps, %d rejections, end %.4g, rel %.2e, "
                      "fallbacks %s%s" % (name, tol, st["steps"], st["rejections"], st["end"],
                                          adaptive[-1]["rel"], adaptive[-1].get("fallbacks"),
                                          ", TIMEOUT" if adaptive[-1]["timeout"] else ""),
                      flush=True)
        finest = fixed[-1]
        good = [a for a in adaptive if a["rel"] <= finest["rel"]]
        best = min(good, key=lambda a: a["steps"]) if good else None
        res["integrators"][name] = {
            "fixed": fixed, "adaptive": adaptive,
            "ratios": ratios([x["rel"] for x in fixed]),
            "fit": fit([x["dt"] for x in fixed], [x["rel"] for x in fixed]),
            "target": {"finest_rel": finest["rel"], "finest_steps": finest["steps"],
                       "best": None if best is None else best["tol"],
                       "steps": None if best is None else best["steps"],
                       "attempts": None if best is None else best["steps"] + best["rejections"],
                       "factor": None if best is None else finest["steps"] / best["steps"]}}
    return res


def plot(res):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.6))
    for name in INTEGRATORS:
        v = res["integrators"][name]
        fx = [x for x in v["fixed"] if done(x)]    # failed runs are left out
        a1.loglog([x["steps"] for x in fx], [x["rel"] for x in fx],
                  "o-", color=COLORS[name], label="%s, fixed dt" % SHORT[name])
        ad = sorted([x for x in v["adaptive"] if done(x)], key=lambda x: x["steps"])
        a1.loglog([x["steps"] for x in ad], [x["rel"] for x in ad], "s--",
                  color=COLORS[name], mfc="none", label="%s, adaptive" % SHORT[name])
    label_axes(a1, "accepted steps", "largest probe error / largest |u_ref|",
               "contact_impact.prm, 1 s, against %s\n(runs that reached 1 s)" % res["reference"])
    for name in INTEGRATORS:
        a = res["integrators"][name]["adaptive"][1]
        a2.semilogy([t for t, _ in a["dts"]], [d for _, d in a["dts"]], ".-",
                    color=COLORS[name], lw=0.8, ms=3,
                    label="%s, tol %g" % (SHORT[name], a["tol"]))
    if res["contact"]:
        a2.axvspan(res["contact"][0], res["contact"][1], color="0.8",
                   label="contact (reference)")
    label_axes(a2, "time [s]", "dt [s]", "adaptive dt over time")
    save(fig, "integrators_contact.png")


def done(x):
    return x["end"] > 1 - 1e-9


def reached(x):
    return "1" if done(x) else "**%.5g (failed)**" % x["end"]


def err(x):
    return "%.2e" % x["rel"] if done(x) else "(%.2e over the steps made)" % x["rel"]


def target(v):
    """The 3x target over the runs that reached the end time."""
    fixed = [x for x in v["fixed"] if done(x)]
    if not fixed:
        return None
    finest = fixed[-1]
    good = [a for a in v["adaptive"] if done(a) and a["rel"] <= finest["rel"]]
    best = min(good, key=lambda a: a["steps"]) if good else None
    return {"finest_rel": finest["rel"], "finest_steps": finest["steps"],
            "fit": fit([x["dt"] for x in fixed], [x["rel"] for x in fixed])[0] or 0.0,
            "ratios": ratios([x["rel"] for x in fixed]),
            "best": None if best is None else best["tol"],
            "steps": None if best is None else best["steps"],
            "attempts": None if best is None else best["steps"] + best["rejections"],
            "factor": None if best is None else finest["steps"] / best["steps"]}


def energy_peak(x):
    """Largest total_energy / its start over a run (read once from the run
    folder, then kept in the results)."""
    if "energy_peak" not in x and os.path.isfile(os.path.join(x["folder"], "statistics.csv")):
        E = [float(r["total_energy"]) for r in read_rows(os.path.join(x["folder"], "statistics.csv"))]
        x["energy_peak"] = max(E) / E[0]
    return x.get("energy_peak")


def energy_end(x):
    """total_energy at the end / its start (read once from the run folder)."""
    if "energy_end" not in x and os.path.isfile(os.path.join(x["folder"], "statistics.csv")):
        E = [float(r["total_energy"]) for r in read_rows(os.path.join(x["folder"], "statistics.csv"))]
        x["energy_end"] = E[-1] / E[0]
    return x.get("energy_end")


def problems(res):
    out = []
    if "reference_energy_end" not in res:
        f = os.path.join(os.path.dirname(res["integrators"]["bdf2"]["fixed"][0]["folder"]),
                         "contact_ref_%d" % REF_DIVISOR, "statistics.csv")
        if os.path.isfile(f):
            E = [float(r["total_energy"]) for r in read_rows(f)]
            res["reference_energy_end"] = E[-1] / E[0]
    mp = res["integrators"]["implicit_midpoint"]
    runs = mp["fixed"] + mp["adaptive"]
    ends = sorted(set("%.5g" % x["end"] for x in runs if not done(x)))
    if any("fallbacks" in x for x in runs):
        out.append(
            "the implicit midpoint (binary %s) falls back to a backward Euler step "
            "of the same dt when its extrapolated end state x_{n+1} = 2 z - x_n "
            "is infeasible (z touching the floor, the extrapolation crossing it): "
            "%s steps fell back (dt or tolerance: fallback steps / steps: %s), "
            "all %s; without the fallback (previous binary) every midpoint run "
            "stopped at t = 0.00995 s, the instant of impact, with dt halved down "
            "to the minimum time step. A backward Euler step across the impact "
            "is strongly dissipative at a large dt: the fixed-dt midpoint runs end with a "
            "total energy (elastic + kinetic + gravitational, so it can be "
            "negative) of %s E_0, where the reference keeps %.3g E_0: the "
            "bounce is taken out and their error stays near 1 (the text's "
            "reading; the energies and errors are measured). The adaptive runs, "
            "whose fallback steps are short, end with %s E_0: above E_0 at the "
            "two tightest tolerances, so the midpoint gains energy across the "
            "impact too (the same cause as Newmark's, below)" % (
                ", ".join(sorted(set(x.get("binary", "?") for x in runs))),
                sum(x.get("fallbacks", 0) for x in runs),
                ", ".join("%g: %d / %d" % (x.get("dt", x.get("tol")), x.get("fallbacks", 0),
                                          x["steps"]) for x in runs),
                "reaching 1 s" if not ends else "but runs stop at t = %s s" % ", ".join(ends),
                ", ".join("%.3g" % energy_end(x) for x in mp["fixed"]),
                res.get("reference_energy_end", float("nan")),
                ", ".join("%.3g" % energy_end(x) for x in mp["adaptive"])))
    elif ends:
        out.append("the implicit midpoint fails at every fixed dt and every tolerance, "
                   "stuck at t = %s s, the instant of impact: its step is accepted "
                   "only if the segment from z to x_{n+1} = 2 z - x_n is feasible, "
                   "and with z touching the floor the extrapolation crosses it, so "
                   "dt is halved down to the minimum time step" % ", ".join(ends))
    nm = res["integrators"]["newmark"]
    peaks = [(x.get("dt", x.get("tol")), energy_peak(x)) for x in nm["fixed"] + nm["adaptive"]]
    if any(p for _, p in peaks):
        out.append("Newmark (binary %s) gains energy at the impact: the largest total energy over "
                   "the run / its start is %s (dt or tolerance: factor), so the "
                   "disc flies off (relative errors above 1) or the run fails. The "
                   "trapezoidal rule (average acceleration) conserves energy only for "
                   "a linear system (a quadratic potential), where its step is a "
                   "Cayley transform; for a non-quadratic potential the work of its "
                   "averaged force over a step differs from the change of the "
                   "potential by a term that grows with dt and with the potential's "
                   "curvature, of either sign, and the contact barrier's curvature "
                   "is huge near the floor, so its energy is not bounded, and "
                   "nothing in the scheme (no numerical damping, not L-stable) "
                   "removes what a step adds" % (
                       ", ".join(sorted(set(x.get("binary", "?") for x in nm["fixed"] + nm["adaptive"]))),
                       ", ".join("%g: %.3g" % (k, p) for k, p in peaks if p)))
    out.append("the reference itself: BDF2 at dt / %d differs from it by %.1e "
               "relative, so errors below a few percent are not resolved here" % (
                   CHECK_DIVISOR, res["reference_check"]))
    return "; ".join(out) + "."


def dt_summary(res, name):
    a = res["integrators"][name]["adaptive"][1]
    c = res["contact"] or [0, 0]
    if not done(a):
        return "%s failed at t = %.5g s" % (SHORT[name], a["end"])
    during = [d for t, d in a["dts"] if c[0] <= t <= c[1] + 1e-12]
    after = sorted(d for t, d in a["dts"] if t > c[1] + 1e-12)
    return "%s smallest dt %.2g s in contact, median %.2g s after it" % (
        SHORT[name], min(during) if during else float("nan"),
        after[len(after) // 2] if after else float("nan"))


def growth(res, name):
    st = [a["steps"] for a in res["integrators"][name]["adaptive"]]
    return [st[i + 1] / st[i] for i in range(len(st) - 1)]


def doc(res):
    lines = [
        "### 3. Contact impact (parameters/contact_impact.prm)", "",
        "A plane-strain Neo-Hookean disc (radius 0.1 m, E = 1e5 Pa) hits the "
        "floor at 10 m/s; scene dt = 0.1 s, 1 s. Fixed dt = %s s and adaptive "
        "(first dt 0.1 s, `Error tolerance` = %s m), e.g." % (
            ", ".join("%g" % d for d in FIXED), ", ".join("%g" % t for t in TOLERANCES)), "",
        "    " + res["command"], "",
        "Reference: %s (%.0f s of wall time; the scene is small, so a finer "
        "reference than dt/32 is affordable, and needed: the first-order "
        "start and the impact make even BDF2 converge slowly). Its own error, "
        "estimated by BDF2 at dt / %d against it: %.1e relative. The disc is in "
        "contact (reference: contact_force > 0) from t = %s s. Error: the "
        "largest |u - u_ref| of the two probes (bottom and top of the disc) "
        "over the run, the reference interpolated linearly in time, over the "
        "largest |u_ref|." % (
            res["reference"], res["reference_wall"], CHECK_DIVISOR,
            res["reference_check"],
            "%.4f to %.4f" % tuple(res["contact"]) if res["contact"] else "-"), "",
        "| integrator | run | steps | rejections | retries | Newton its | reached t (s) | relative error | fallback steps | binary |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    for name in INTEGRATORS:
        v = res["integrators"][name]
        for x in v["fixed"]:
            lines.append("| %s | dt = %g | %d | 0 | %d | %d | %s | %s | %s | %s |" % (
                name, x["dt"], x["steps"], x["retries"], x["newton"], reached(x), err(x),
                x.get("fallbacks", "-"), x.get("binary", "?")))
        for x in v["adaptive"]:
            lines.append("| %s | adaptive, tol %g | %d | %d | %d | %d | %s | %s | %s | %s |" % (
                name, x["tol"], x["steps"], x["rejections"], x["retries"], x["newton"],
                reached(x), err(x), x.get("fallbacks", "-"), x.get("binary", "?")))
    lines += ["", "| integrator | observed order, fixed dt (fit) | ratios per halving | finest fixed: steps, error | cheapest adaptive run at or below that error | steps (+ rejections) | fewer steps by | target 3x |",
              "|---|---|---|---|---|---|---|---|"]
    met = []
    for name in INTEGRATORS:
        v = res["integrators"][name]
        t = target(v)
        ok = t is not None and t["factor"] is not None and t["factor"] >= 3
        met.append(ok)
        if t is None:
            lines.append("| %s | - | - | every fixed run failed | - | - | - | **not met** (no run reaches 1 s) |" % name)
            continue
        lines.append("| %s | %.2f | %s | %d, %.2e | %s | %s | %s | %s |" % (
            name, t["fit"], listing(t["ratios"]), t["finest_steps"], t["finest_rel"],
            "tol %g" % t["best"] if t["best"] else "none",
            "%d (%d)" % (t["steps"], t["attempts"] - t["steps"]) if t["steps"] else "-",
            "%.1fx" % t["factor"] if t["factor"] else "-", "met" if ok else "**not met**"))
    lines += [
        "", "Failed runs (exit 1; their error is over the steps they made, "
        "not comparable): %s." % (", ".join(res["failed"]) or "none"),
        "", "What went wrong: %s" % problems(res),
        "", "Target (adaptive steps reach the error of the finest fixed step with "
        "at least 3x fewer steps): met for %d of 4 integrators (%s)." % (
            sum(met), ", ".join("%s %s" % (SHORT[n], "yes" if m else "no")
                                for n, m in zip(INTEGRATORS, met))),
        "", "Why the target is missed: (i) the finest fixed step is no accurate "
        "run to match: %s, against a reference whose own error is %.1e (BDF2 at "
        "dt / %d against dt / %d), so below a few percent the comparison does "
        "not resolve anything; where the finest fixed error is near 1 "
        "(backward Euler's damping, the midpoint's backward Euler fallback "
        "steps taking the bounce out, Newmark's energy gain) the target only "
        "asks the adaptive run to be as wrong, and even the loosest tolerance "
        "then needs about as many or more steps than the fixed ones, because "
        "(ii) the local error estimate of the disc ringing after the impact "
        "keeps dt small long after it (below)." % (
            ", ".join("%s %.2g" % (SHORT[n], target(res["integrators"][n])["finest_rel"])
                      for n in INTEGRATORS if target(res["integrators"][n])),
            res["reference_check"], REF_DIVISOR // 2, REF_DIVISOR),
        "", "Why: the impact is a kink in the velocity, so no method keeps its "
        "order across it at fixed dt (observed orders above). dt over time "
        "(right panel, tolerance %g; the contact interval of the reference "
        "shaded): %s. The steps after the contact set the count: the disc "
        "leaves the floor ringing (its elastic energy in statistics.csv "
        "oscillates by hundreds of J after the bounce), and the local error estimate of that "
        "elastic vibration, not of the flight's parabola, keeps dt small "
        "(steps grow by %s per decade of tolerance for %s, where an order-k "
        "estimate alone would give 10^(1/k))." % (
            TOLERANCES[1], "; ".join(dt_summary(res, n) for n in INTEGRATORS),
            ", ".join("%.1fx" % g for g in growth(res, "bdf2")), "BDF2"),
        "", "![contact](integrators_contact.png)", ""]
    return lines
