"""Section 1: the order in dt of each integrator on the 3D cantilever of
parameters/default.prm (0.2 s, the weight ramped in smoothly), with vbe
sweep; against each sweep's own reference and one common reference."""
import os
import re
import sys

from icommon import (COLORS, INTEGRATORS, ROOT, SHORT, fit, history, label_axes,
                     largest_error, listing, plt, pm, ratios, read_rows, run,
                     save, shown, stats)
from time_order import run_folder

SCENE = os.path.join(ROOT, "parameters", "default.prm")
TIME_STEPS = ["0.02", "0.01", "0.005", "0.0025"]
DIVISOR = 8
END = 0.2
RAMP = "0; 0; -9810*sin(pi*t/%g)^2" % (2 * END)
LOAD = ["Time/End time=%g" % END, "Loads/Gravity=0, 0, 0", "Loads/Body force=" + RAMP]
COMMON = "implicit_midpoint"   # the common reference: its sweep's reference
EXPECTED = {"backward_euler": 1}


def sweep_order(directory):
    """vbe sweep's own fitted order in dt (sweep.md: L2 error at the end time)."""
    for line in open(os.path.join(directory, "sweep.md")):
        m = re.match(r"\| Time step \| Time step \| all \| (\d+) \| ([-0-9.]+) \| ([^|]*)\|", line)
        if m:
            se = m.group(3).strip()
            return float(m.group(2)), (float(se) if se not in ("-", "") else None)
    return None, None


def run_sweeps(work):
    out = {}
    for name in INTEGRATORS:
        sets = LOAD + ["Time/Integrator=" + name,
                       "Sweep/Axes=Time/Time step = " + ", ".join(TIME_STEPS),
                       "Sweep/Reference refinements=0",
                       "Sweep/Reference time step divisor=%d" % DIVISOR]
        folder = os.path.join(work, "order_" + name)
        directory = os.path.join(folder, "sweep")
        run("sweep", SCENE, sets + ["Sweep/Directory=" + directory], folder, work)
        rows = read_rows(os.path.join(directory, "sweep.csv"))
        print("  sweep %s: %d runs and the reference" % (name, len(rows) - 1), flush=True)
        out[name] = {"command": shown("sweep", SCENE, sets), "directory": directory,
                     "rows": rows}
    return out


def run_section(work):
    sweeps = run_sweeps(work)
    common_ref = history(run_folder(sweeps[COMMON]["directory"], "reference"))
    refs = {}
    res = {"integrators": {}, "dt_ref": float(TIME_STEPS[-1]) / DIVISOR,
           "common": COMMON,
           "common_folder": run_folder(sweeps[COMMON]["directory"], "reference")}
    for name in INTEGRATORS:
        s = sweeps[name]
        if not all(r["success"] == "1" for r in s["rows"]):
            sys.exit("order in dt, %s: a run failed: %r" % (
                name, [r["failure"] for r in s["rows"]]))
        own = history(run_folder(s["directory"], "reference"))
        refs[name] = own
        runs = []
        for r in s["rows"][1:]:
            folder = run_folder(s["directory"], r["label"])
            h = history(folder)
            e_own, t_own, _ = largest_error(h, own)
            e_com, t_com, u_max = largest_error(h, common_ref)
            st = stats(folder)
            runs.append({"dt": float(r["Time/Time step"]), "steps": st["steps"],
                         "newton": st["newton"], "wall": st["wall"],
                         "rejections": st["rejections"], "l2": float(r["l2_error"]),
                         "tip_own": e_own, "t_own": t_own, "tip_common": e_com,
                         "t_common": t_com, "rel_common": e_com / u_max,
                         "folder": folder})
        dts = [x["dt"] for x in runs]
        own_e = [x["tip_own"] for x in runs]
        com_e = [x["tip_common"] for x in runs]
        res["integrators"][name] = {
            "command": s["command"], "runs": runs,
            "reference_wall": float(s["rows"][0]["wall_seconds"]),
            "ratios_own": ratios(own_e), "ratios_common": ratios(com_e),
            "fit_own": fit(dts, own_e), "fit_common": fit(dts, com_e),
            "fit_l2": fit(dts, [x["l2"] for x in runs]),
            "sweep_fit": sweep_order(s["directory"])}
    # How far apart the four references are (each at dt_ref with its own scheme).
    res["reference_spread"] = {n: largest_error(refs[n], common_ref)[0] for n in INTEGRATORS}
    res["tip_max"] = largest_error(common_ref, common_ref)[2]
    return res


def expected(name):
    return EXPECTED.get(name, 2)


def verdict(name, v):
    p = v["fit_own"][0]
    e = expected(name)
    ok = abs(p - e) <= (0.15 if e == 2 else 0.15)
    return ok


def plot(res):
    fig, axes = plt.subplots(1, 2, figsize=(11.5, 4.4), sharey=True)
    for ax, key, title in ((axes[0], "tip_own", "against each sweep's own reference"),
                           (axes[1], "tip_common", "against the common reference "
                            "(midpoint, dt = %g s)" % res["dt_ref"])):
        for name in INTEGRATORS:
            v = res["integrators"][name]
            dts = [x["dt"] for x in v["runs"]]
            ax.loglog(dts, [x[key] for x in v["runs"]], "o-", color=COLORS[name],
                      label="%s (p = %s)" % (SHORT[name], pm(*v["fit_own" if key ==
                                                                 "tip_own" else "fit_common"])))
        dts = [float(d) for d in TIME_STEPS]
        be = res["integrators"]["backward_euler"]["runs"][-1][key]
        mp = res["integrators"]["implicit_midpoint"]["runs"][-1][key]
        ax.loglog(dts, [be * d / dts[-1] for d in dts], "k:", lw=1, label="slope 1")
        ax.loglog(dts, [mp * (d / dts[-1]) ** 2 for d in dts], "k--", lw=1, label="slope 2")
        label_axes(ax, "time step dt [s]", title=title)
    axes[0].set_ylabel("largest tip error over the run [m]")
    fig.suptitle("order in dt, parameters/default.prm (Q2 16 x 2 x 2, Neo-Hookean), "
                 "0.2 s, ramped weight", fontsize=10)
    save(fig, "integrators_orders.png")


def doc(res):
    lines = [
        "### 1. Order in dt (3D cantilever, ramped weight)", "",
        "`parameters/default.prm` (1 x 0.1 x 0.1 m, Q2 16 x 2 x 2, Neo-Hookean "
        "E = 2e6 Pa, consistent mass, Newton at relative gradient 1e-9, KLU), "
        "shortened to %g s, with the weight ramped in smoothly exactly as in "
        "[accuracy.md](accuracy.md) section 1 (`Loads/Gravity = 0, 0, 0`, "
        "`Loads/Body force = %s`). One vbe sweep per integrator, e.g.:" % (END, RAMP), "",
        "    " + res["integrators"]["bdf2"]["command"], "",
        "(`Time/Integrator` = each of the four.) Each sweep's reference uses the "
        "same integrator at dt = %g s (the smallest dt / %d) and Newton at 1e-11, "
        "on the same mesh. The common reference is the implicit midpoint's "
        "(its sweep's reference). The BDF2 and Newmark references differ from "
        "it by at most %s m at the tip (largest |u_tip| = %.4f m): that bounds "
        "the common reference's own error; backward Euler's reference differs "
        "by %.1e m, its own first-order error at dt_ref (its error at 0.0025 s "
        "/ 8 would be %.1e m), which is why BE's errors against its own "
        "reference are smaller than against the common one. Error: the largest |u_tip - u_ref| over "
        "the run, tip = probe (1, 0.05, 0.05), the reference interpolated "
        "linearly in time (here the times coincide); ratio: error(dt) / "
        "error(dt/2); fitted p: least squares of log error on log dt; vbe sweep: "
        "the order sweep.md fits (L2 error at the end time, with the "
        "reference's own error in the model)." % (
            res["dt_ref"], DIVISOR, "%.1e" % max(res["reference_spread"][n] for n in ("bdf2", "newmark")),
            res["tip_max"], res["reference_spread"]["backward_euler"],
            res["integrators"]["backward_euler"]["runs"][-1]["tip_common"] / DIVISOR), "",
        "| integrator | dt (s) | steps | Newton its | wall s | largest tip error, own ref (m) | ratio | against the common ref (m) | ratio |",
        "|---|---|---|---|---|---|---|---|---|"]
    for name in INTEGRATORS:
        v = res["integrators"][name]
        for i, x in enumerate(v["runs"]):
            ro = v["ratios_own"][i] if i < len(v["ratios_own"]) else None
            rc = v["ratios_common"][i] if i < len(v["ratios_common"]) else None
            lines.append("| %s | %g | %d | %d | %.2f | %.3e | %s | %.3e | %s |" % (
                name if i == 0 else "", x["dt"], x["steps"], x["newton"], x["wall"],
                x["tip_own"], "%.2f" % ro if ro else "", x["tip_common"],
                "%.2f" % rc if rc else ""))
    lines += ["", "| integrator | fitted p, own ref | fitted p, common ref | vbe sweep's p (L2, end time) | expected | within 0.15 |",
              "|---|---|---|---|---|---|"]
    for name in INTEGRATORS:
        v = res["integrators"][name]
        lines.append("| %s | %s | %s | %s | %d | %s |" % (
            name, pm(*v["fit_own"]), pm(*v["fit_common"]), pm(*v["sweep_fit"]),
            expected(name), "yes" if verdict(name, v) else "**no**"))
    be = res["integrators"]["backward_euler"]
    best = min(INTEGRATORS[1:], key=lambda n: res["integrators"][n]["runs"][-1]["tip_own"])
    lines += [
        "",
        "What holds: %s. Why: backward Euler's local error is dt^2/2 x'' per "
        "step; BDF2, Newmark (average acceleration) and the midpoint rule are "
        "consistent to second order, and with the ramped load the solution is "
        "smooth in time so the asymptotic range starts at dt = 0.02 s. At dt = "
        "%g s the best second-order method (%s) is %.0fx more accurate than "
        "backward Euler (ratios of BE per halving: %s)." % (
            "; ".join("%s %s" % (SHORT[n], "matches its order" if verdict(n, res["integrators"][n])
                                 else "does not match its order within 0.15")
                      for n in INTEGRATORS),
            be["runs"][-1]["dt"], SHORT[best],
            be["runs"][-1]["tip_own"] / res["integrators"][best]["runs"][-1]["tip_own"],
            listing(be["ratios_own"])),
        "", "![orders](integrators_orders.png)", ""]
    return lines


def summary(res):
    return ["| %s | %s | %s | %d |" % (
        n, pm(*res["integrators"][n]["fit_own"]), pm(*res["integrators"][n]["fit_common"]),
        expected(n)) for n in INTEGRATORS]
