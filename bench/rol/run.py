#!/usr/bin/python3
"""ROL's trust region and line search against Newton (doc/solvers.md, ROL).

    /usr/bin/python3 bench/rol/run.py                     # every scene (~5 min)
    /usr/bin/python3 bench/rol/run.py --scenes stretch,incompressible_q1
    /usr/bin/python3 bench/rol/run.py --doc-only          # tables and plot from the csv

Scenes (all with KLU, single rank, one run at a time):
  default          parameters/default.prm to t = 0.3 s (30 steps, Q2)
  large_dt         the same cantilever at dt = 0.1 s to 1 s (compare_large_dt's scene)
  incompressible_q1, incompressible_q2
                   parameters/hard/near_incompressible.prm (nu = 0.499), degree 1 / 2
  huge_dt          parameters/hard/huge_dt.prm with Time step = 1
  inversion        parameters/hard/inversion_flat.prm
  twist            parameters/hard/extreme_twist.prm
  stretch          parameters/hard/extreme_stretch.prm (20 load steps to 4x)
  stretch_neo      the same stretch in one step with neo_hookean (undefined at
                   J <= 0: trial points with J <= 0 are met and refused)
  contact          parameters/contact_impact.prm (the disc thrown at the floor)
Every hard scene runs with its own Hessian projection (quadrature_point) and,
where it matters, with 'none' (the exact Hessian, indefinite where the
material is unstable). Methods: Newton; ROL trust region with truncated CG
(KLU as preconditioner: its exact inverse) and with dogleg, both with the
default 'Initial radius = 0' (unbounded: the first trial of every step is
the subproblem's full step, as a line search first tries alpha = 1); ROL
line search (Newton-Krylov, round-off backtracking); some with ROL's own
Armijo backtracking, L-BFGS, a bounded first trial 'Initial radius = 1'
(rol-tr-r1, in truncated CG's norm: the preconditioner's, dimensionless)
or 'Solver matrix = projected' (the PSD-projected tangent as the
preconditioner of the exact Hessian; rol-tr-projected-r1 with the bounded
first trial too); KINSOL linesearch on the
near-incompressible bar. Where the exact Hessian is indefinite (large_dt,
the 'none' rows) the 'projected fallbacks' column counts the steps where
ROL's inverse was not positive and the projected Hessian took over;
'worst |g|/|g0|' (from the iteration log) shows that no step stopped
early.

Output in doc/results/rol/: runs.csv (one row per run), meta.json (total
time, machine), steps.csv (one row per step of every run), history.csv
(per iteration E and |grad E| of the plotted steps), rol.png (E - E_min
and |grad E| against iteration in those steps) and rol.md (the tables,
also printed). The vbe binary is $VBE or
--vbe (default build/vbe); the runs go into a temporary folder (--work DIR
keeps them). A run is stopped after --timeout seconds (default 240).
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402
from vbe_bench import vt  # noqa: E402

ROOT = vb.ROOT
OUT = os.path.join(ROOT, "doc", "results", "rol")
COMMAND = "/usr/bin/python3 bench/rol/run.py"

NL = "Nonlinear solver/"
ROL = [NL + "Backend=rol"]
LS = ROL + [NL + "ROL/Step=line_search"]
METHODS = {
    "newton": [NL + "Backend=newton"],
    "kinsol-ls": [NL + "Backend=kinsol", NL + "KINSOL/Strategy=linesearch"],
    # 'Initial radius = 0' (unbounded first trial) pinned, so that these
    # rows do not move with the default
    "rol-tr": ROL + [NL + "ROL/Trust-region subproblem=truncated_cg",
                     NL + "ROL/Initial radius=0"],
    # a bounded first trial, in truncated CG's (dimensionless) norm
    "rol-tr-r1": ROL + [NL + "ROL/Trust-region subproblem=truncated_cg",
                        NL + "ROL/Initial radius=1"],
    "rol-tr-projected": ROL + [NL + "ROL/Trust-region subproblem=truncated_cg",
                               NL + "ROL/Solver matrix=projected",
                               NL + "ROL/Initial radius=0"],
    # the same with a bounded first trial (see rol-tr-r1)
    "rol-tr-projected-r1": ROL + [NL + "ROL/Trust-region subproblem=truncated_cg",
                                  NL + "ROL/Solver matrix=projected",
                                  NL + "ROL/Initial radius=1"],
    "rol-dogleg": ROL + [NL + "ROL/Trust-region subproblem=dogleg",
                         NL + "ROL/Initial radius=0"],
    "rol-ls": LS + [NL + "ROL/Line-search direction=newton_krylov"],
    "rol-ls-armijo": LS + [NL + "ROL/Line-search direction=newton_krylov",
                           NL + "ROL/Line search=backtracking"],
    "rol-lbfgs": LS + [NL + "ROL/Line-search direction=lbfgs",
                       NL + "Maximum iterations=5000"],
}
QP, NONE = "quadrature_point", "none"
BASIC = ["newton", "rol-tr", "rol-dogleg", "rol-ls"]
# scene -> (file, overrides, planned steps, [(projection, methods)])
SCENES = {
    "default": ("parameters/default.prm", ["Time/End time=0.3"], 30,
                [(None, BASIC + ["rol-tr-r1", "rol-ls-armijo", "rol-lbfgs"])]),
    "large_dt": ("parameters/default.prm", ["Time/Time step=0.1", "Time/End time=1"], 10,
                 [(None, BASIC + ["rol-tr-projected", "rol-tr-r1", "rol-tr-projected-r1",
                                  "rol-ls-armijo"])]),
    "incompressible_q1": ("parameters/hard/near_incompressible.prm",
                          ["Discretization/Finite element degree=1"], 1,
                          [(None, BASIC + ["rol-tr-r1", "kinsol-ls", "rol-lbfgs"])]),
    "incompressible_q2": ("parameters/hard/near_incompressible.prm", [], 1,
                          [(None, BASIC + ["rol-tr-r1", "kinsol-ls", "rol-lbfgs"])]),
    "huge_dt": ("parameters/hard/huge_dt.prm", ["Time/Time step=1"], 2,
                [(QP, BASIC + ["rol-tr-r1", "rol-lbfgs"]),
                 (NONE, BASIC + ["rol-tr-projected"])]),
    "inversion": ("parameters/hard/inversion_flat.prm", [], 60,
                  [(QP, BASIC + ["rol-lbfgs"]), (NONE, BASIC + ["rol-tr-projected"])]),
    "twist": ("parameters/hard/extreme_twist.prm", [], 32,
              [(QP, BASIC),
               (NONE, BASIC + ["rol-tr-r1", "rol-tr-projected"])]),
    "stretch": ("parameters/hard/extreme_stretch.prm", [], 20,
                [(QP, BASIC + ["rol-lbfgs"]),
                 (NONE, BASIC + ["rol-tr-projected", "rol-tr-r1", "rol-tr-projected-r1"])]),
    "stretch_neo": ("parameters/hard/extreme_stretch.prm",
                    ["Materials/Material 0/Model=neo_hookean", "Time/Time step=1"], 1,
                    [(QP, ["newton", "rol-tr", "rol-dogleg", "rol-ls", "rol-lbfgs"])]),
    "contact": ("parameters/contact_impact.prm", [], 10,
                [(None, BASIC + ["rol-tr-r1", "rol-lbfgs"])]),
}
# The steps whose iterations are plotted: (scene, projection, step, methods, title)
PLOTS = [
    ("stretch", NONE, 10, ["newton", "rol-ls", "rol-tr", "rol-tr-projected",
                           "rol-tr-projected-r1"],
     "extreme_stretch, step 10 (3.0x -> 3.3x), Hessian projection none"),
    ("incompressible_q1", None, 1, ["newton", "rol-ls", "rol-tr",
                                    "rol-dogleg", "rol-tr-r1"],
     "near_incompressible Q1, nu = 0.499, the one load step"),
]
STEP_KEYS = ("step", "time", "dt", "newton_iterations", "linear_iterations", "retries",
             "gradient_norm", "potential_final", "min_J", "converged",
             "energy_evaluations", "hessian_evaluations", "projected_fallbacks",
             "regularized_fallbacks", "gradient_fallbacks", "feasibility_cuts",
             "wall_seconds")
RUN_FIELDS = ("scene", "projection", "method", "exit", "converged_steps", "planned_steps",
              "retries", "iterations", "energy_evaluations", "hessian_evaluations",
              "linear_iterations", "feasibility_cuts", "projected_fallbacks",
              "fallbacks", "worst_relative_gradient", "wall_seconds",
              "final_energy", "max_energy_difference", "max_gradient_norm", "command",
              "error")


# ---------------------------------------------------------------- running

def label(scene, projection, method):
    return "%s%s_%s" % (scene, "" if projection is None else "_" + projection, method)


def overrides(scene, projection, method):
    sets = list(SCENES[scene][1])
    if projection is not None:
        sets.append(NL + "Hessian projection=" + projection)
    return sets + METHODS[method]


def run(vbe, scene, projection, method, work, timeout):
    """One `vbe run` with the iteration log; a dict for runs.csv, the step rows
    and the iteration-log rows."""
    name = label(scene, projection, method)
    out = os.path.join(work, name)
    shutil.rmtree(out, ignore_errors=True)
    sets = overrides(scene, projection, method)
    cmd = vt.vbe_command(vbe, "run", SCENES[scene][0], sets + vt.output_sets(out) +
                         [NL + "Iteration log=it.csv"])
    start = time.time()
    try:
        done = vt.run(cmd, ROOT, timeout)
        rc, text = done.returncode, done.stdout + done.stderr
    except subprocess.TimeoutExpired:
        rc, text = "timeout", ""
    elapsed = time.time() - start
    errors = vt.vbe_errors(text)
    steps = [{k: r[k] for k in STEP_KEYS} for r in
             vt.read_rows(os.path.join(out, "statistics.csv"), missing_ok=True)[1:]]
    log = vt.read_rows(os.path.join(out, "it.csv"), missing_ok=True)
    total = lambda k: sum(int(float(r[k])) for r in steps)
    result = {
        "scene": scene, "projection": projection or "scene", "method": method,
        "exit": rc, "converged_steps": total("converged"),
        "planned_steps": SCENES[scene][2], "retries": total("retries"),
        "iterations": total("newton_iterations"),
        "energy_evaluations": total("energy_evaluations"),
        "hessian_evaluations": total("hessian_evaluations"),
        "linear_iterations": total("linear_iterations"),
        "feasibility_cuts": total("feasibility_cuts"),
        "projected_fallbacks": total("projected_fallbacks"),
        "fallbacks": total("regularized_fallbacks") + total("gradient_fallbacks"),
        "worst_relative_gradient": worst_relative_gradient(log),
        # the run's own clock (statistics.csv) without the ~1.5 s start-up;
        # a run that wrote no step: the process time
        "wall_seconds": float(steps[-1]["wall_seconds"]) if steps else elapsed,
        "final_energy": float(steps[-1]["potential_final"]) if steps else float("nan"),
        "max_gradient_norm": max(float(r["gradient_norm"]) for r in steps)
        if steps else float("nan"),
        "max_energy_difference": float("nan"),
        "command": vt.shown_command("run", SCENES[scene][0], sets),
        "error": errors[-1].replace(out, "<out>").replace(
            "vbe: error: %s: " % SCENES[scene][0], "")[:300] if errors else
        ("stopped after %d s" % timeout if rc == "timeout" else ""),
    }
    return result, steps, log


def worst_relative_gradient(log):
    """max over the steps of |g_end| / |g_0| in the last attempt of each step
    (the iteration log): a step that stopped early shows here."""
    worst = float("nan")
    for rows in vt.last_attempts(log).values():
        g0 = [float(r["gradient_norm"]) for r in rows if int(r["iteration"]) == 0]
        if not g0 or g0[0] <= 0:
            continue
        ratio = float(rows[-1]["gradient_norm"]) / g0[0]
        if math.isfinite(ratio) and not ratio <= worst:
            worst = ratio
    return worst


def energy_difference(steps, reference):
    """max over the steps at the same time of |E - E_newton| / max(1, |E_newton|)."""
    ref = {round(float(r["time"]), 12): float(r["potential_final"]) for r in reference}
    d = [abs(float(r["potential_final"]) - ref[t]) / max(1.0, abs(ref[t]))
         for r in steps for t in [round(float(r["time"]), 12)] if t in ref]
    return max(d) if d else float("nan")


def measure(vbe, scenes, work, timeout):
    runs, steps, history = [], [], []
    plotted = {(s, p, m): k for s, p, k, ms, _ in PLOTS for m in ms}
    for scene in scenes:
        for projection, methods in SCENES[scene][3]:
            reference = None
            for method in methods:
                r, rows, log = run(vbe, scene, projection, method, work, timeout)
                if method == "newton":
                    reference = rows
                elif reference:
                    r["max_energy_difference"] = energy_difference(rows, reference)
                print("%-40s exit %-7s %3d/%d steps %5d it. %6.2f s %s" % (
                    label(scene, projection, method), r["exit"], r["converged_steps"],
                    r["planned_steps"], r["iterations"], r["wall_seconds"], r["error"]),
                    flush=True)
                runs.append(r)
                for row in rows:
                    steps.append(dict(scene=scene, projection=r["projection"],
                                      method=method, **row))
                key = plotted.get((scene, projection, method))
                if key is not None:
                    at = [x["time"] for x in rows if int(x["step"]) == key]
                    for row in log:
                        if int(row["step"]) == key:
                            history.append(dict(
                                scene=scene, projection=r["projection"], method=method,
                                step=key, time=at[0] if at else "", attempt=row["attempt"],
                                iteration=row["iteration"], energy=row["energy"],
                                gradient_norm=row["gradient_norm"],
                                step_length=row.get("step_length", ""),
                                max_step=row.get("max_step", ""),
                                linear_iterations=row.get("linear_iterations", ""),
                                direction=row.get("direction", "")))
    return runs, steps, history


def write_csv(path, rows, fields=None):
    fields = fields or (list(rows[0].keys()) if rows else [])
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in fields})


# ---------------------------------------------------------------- reporting

def g3(x):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    if math.isnan(x):
        return "-"
    return "%.3g" % x


def same_time(history, scene, projection, step):
    """The history rows of a plotted step, without the methods whose step of
    that number is at another time than Newton's (dt was halved in or before it:
    another state); and the methods left out."""
    h = [r for r in history if r["scene"] == scene and r["projection"] == projection and
         int(r["step"]) == step]
    ref = {r.get("time", "") for r in h if r["method"] == "newton"}
    if not ref or "" in ref:
        return h, []
    out = sorted({r["method"] for r in h if r.get("time", "") not in ref})
    return [r for r in h if r["method"] not in out], out


def plot(history, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    styles = {"newton": ("k", "o"), "kinsol-ls": ("tab:gray", "x"),
              "rol-ls": ("tab:blue", "s"), "rol-tr": ("tab:red", "^"),
              "rol-tr-projected": ("tab:purple", "v"),
              "rol-tr-projected-r1": ("tab:brown", "P"), "rol-dogleg": ("tab:orange", "d"),
              "rol-tr-r1": ("tab:green", ">")}
    fig, axes = plt.subplots(len(PLOTS), 2, figsize=(11, 4.2 * len(PLOTS)))
    for row, (scene, projection, step, methods, title) in enumerate(PLOTS):
        proj = projection or "scene"
        series = {}
        kept, _ = same_time(history, scene, proj, step)
        for m in methods:
            h = [r for r in kept if r["method"] == m]
            if h:  # the last attempt (a failed one, if the step was retried, is left out)
                last = max(int(r["attempt"]) for r in h)
                series[m] = [(int(r["iteration"]), float(r["energy"]),
                              float(r["gradient_norm"])) for r in h
                             if int(r["attempt"]) == last]
        finite = [e for s in series.values() for _, e, _ in s if math.isfinite(e)]
        if not finite:
            continue
        e_min = min(finite)
        scale = max(1.0, abs(e_min))
        for m, s in series.items():
            colour, marker = styles.get(m, ("k", "."))
            it = [x[0] for x in s]
            axes[row][0].semilogy(it, [max(x[1] - e_min, 1e-16 * scale) for x in s],
                                  color=colour, marker=marker, ms=3, lw=1, label=m)
            axes[row][1].semilogy(it, [x[2] for x in s], color=colour, marker=marker,
                                  ms=3, lw=1, label=m)
        axes[row][0].set_title(title, fontsize=9)
        axes[row][0].set_ylabel("E - E_min [J]  (E_min = %.10g)" % e_min, fontsize=8)
        axes[row][1].set_ylabel("|grad E| [N]", fontsize=8)
        for ax in axes[row]:
            ax.set_xlabel("iteration (accepted steps)", fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
        axes[row][1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def reached(history, scene, projection, step, method, e_min, g_target):
    """Iterations until E - E_min <= 1e-9 max(1, |E_min|) and until |g| <= g_target."""
    h = [r for r in history if r["scene"] == scene and r["projection"] == projection and
         r["method"] == method and int(r["step"]) == step]
    if not h:
        return "-", "-", "-"
    last = max(int(r["attempt"]) for r in h)
    h = [r for r in h if int(r["attempt"]) == last]
    tol = 1e-9 * max(1.0, abs(e_min))
    e_it = next((r["iteration"] for r in h if float(r["energy"]) - e_min <= tol), "never")
    g_it = next((r["iteration"] for r in h if float(r["gradient_norm"]) <= g_target),
                "never")
    return e_it, g_it, g3(float(h[-1]["energy"]) - e_min)


def report(runs, history, seconds, machine):
    L = ["# ROL against Newton (written by `%s`)" % COMMAND, "",
         "%s, single rank, one run at a time; %s. KLU everywhere. Projection: the "
         "scene's Hessian projection (`scene`: the file's own) or the one given. "
         "Iterations, evaluations and linear iterations are summed over the accepted "
         "steps (statistics.csv); ROL's iterations include its rejected "
         "trust-region trials, its H evals every Hessian assembly (the projected "
         "one included). Linear iterations: ROL's Hessian-vector products (its CG) "
         "plus the linear-solver iterations of its Newton steps (dogleg, "
         "`newton`; KLU: one per solve); Newton's: one per KLU solve. Cuts: "
         "Newton's steps capped to keep J > 0 or a node off an obstacle; ROL's "
         "trial points refused for that (+inf). proj. fb: projected fallbacks "
         "(ROL: steps where the inverse of the exact Hessian was not positive "
         "and the projected Hessian took over; Newton: its projected "
         "direction); other fb: Newton's regularized / gradient directions. "
         "worst g/g0: max over the steps of |grad E| at the end over |grad E| "
         "at the step's start (iteration log, last attempt). dE: max over the "
         "steps of |E - E_newton| / max(1, |E_newton|), against Newton with the "
         "same projection (at the steps both have). wall: the run's own clock "
         "(statistics.csv, without the start-up of about 1.5 s; `*`: no step "
         "converged, the process time), measured while another session ran a "
         "vbe on the machine's other core: loaded, compare within a scene only "
         "roughly. steps ok: converged steps / planned steps (more than planned: "
         "dt was halved)." % (
             machine, "total %.0f s" % seconds if seconds else "time not recorded"), "",
         "| scene | projection | method | exit | steps ok | retries | iterations | "
         "E evals | H evals | linear its | cuts | proj. fb | other fb | worst g/g0 | "
         "wall s | E end | dE | note |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        e_end = float(r["final_energy"])
        wall = "%.2f" % float(r["wall_seconds"])
        if int(r["converged_steps"]) == 0:
            wall += "*"
        L.append("| %s | %s | %s | %s | %s/%s | %s | %s | %s | %s | %s | %s | %s | %s | "
                 "%s | %s | %s | %s | %s |" % (
                     r["scene"], r["projection"], r["method"], r["exit"],
                     r["converged_steps"], r["planned_steps"], r["retries"],
                     r["iterations"], r["energy_evaluations"], r["hessian_evaluations"],
                     r["linear_iterations"], r["feasibility_cuts"],
                     r.get("projected_fallbacks", ""), r["fallbacks"],
                     g3(r.get("worst_relative_gradient", "")), wall, "-" if math.isnan(e_end) else "%.10g" % e_end,
                     g3(r["max_energy_difference"]),
                     r["error"].replace("|", "\\|")[:260]))
    L += ["", "## The plotted steps", "",
          "![E - E_min and |grad E| per iteration](rol.png)", "",
          "Iterations (accepted steps; ROL's rejected trust-region trials are not "
          "rows of the iteration log) until E is within 1e-9 max(1, |E_min|) of "
          "the lowest energy any method reached in the step, and until |grad E| "
          "<= 1e-6 |grad E_0| (the hard scenes' test; default.prm's is 1e-9); the "
          "last column: where E ended "
          "above E_min.", "",
          "| step | method | iterations to E_min | iterations to the tolerance | "
          "E_end - E_min [J] |", "|---|---|---|---|---|"]
    for scene, projection, step, methods, title in PLOTS:
        proj = projection or "scene"
        h, left_out = same_time(history, scene, proj, step)
        finite = [float(r["energy"]) for r in h if math.isfinite(float(r["energy"]))]
        if not finite:
            continue
        e_min = min(finite)
        g0 = [float(r["gradient_norm"]) for r in h if int(r["iteration"]) == 0]
        g_target = 1e-6 * max(g0) if g0 else 0.0
        for m in methods:
            if m in left_out:
                L.append("| %s | %s | (its step %d is at another time: dt was halved; "
                         "left out) | | |" % (title, m, step))
                continue
            e_it, g_it, end = reached(h, scene, proj, step, m, e_min, g_target)
            L.append("| %s | %s | %s | %s | %s |" % (title, m, e_it, g_it, end))
    L += ["", "Commands, e.g.: " + "; ".join(
        "`%s`" % r["command"] for r in runs
        if r["scene"] == "stretch" and r["projection"] == NONE and
        r["method"] in ("newton", "rol-tr-projected-r1")) + ".", ""]
    return "\n".join(L)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenes", default=",".join(SCENES))
    parser.add_argument("--vbe", default=vb.VBE)
    parser.add_argument("--work", help="keep the runs in this folder")
    parser.add_argument("--timeout", type=float, default=240)
    parser.add_argument("--doc-only", action="store_true")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    meta_path = os.path.join(OUT, "meta.json")
    if args.doc_only:
        runs = vt.read_rows(os.path.join(OUT, "runs.csv"), missing_ok=True)
        history = vt.read_rows(os.path.join(OUT, "history.csv"), missing_ok=True)
        with open(meta_path) as f:
            meta = json.load(f)
    else:
        vbe = os.path.abspath(args.vbe)
        if not os.access(vbe, os.X_OK):
            sys.exit("no vbe binary at %s (--vbe or VBE)" % vbe)
        scenes = args.scenes.split(",")
        unknown = [s for s in scenes if s not in SCENES]
        if unknown:
            sys.exit("unknown scenes: %s (choose from %s)" % (unknown, ", ".join(SCENES)))
        work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(
            prefix="vbe_rol_")
        os.makedirs(work, exist_ok=True)
        start = time.time()
        try:
            runs, steps, history = measure(vbe, scenes, work, args.timeout)
        finally:
            if not args.work:
                shutil.rmtree(work, ignore_errors=True)
        meta = {"seconds": time.time() - start, "machine": vb.machine_note()}
        with open(meta_path, "w") as f:
            json.dump(meta, f, indent=1)
        write_csv(os.path.join(OUT, "runs.csv"), runs, RUN_FIELDS)
        write_csv(os.path.join(OUT, "steps.csv"), steps,
                  ["scene", "projection", "method"] + list(STEP_KEYS))
        write_csv(os.path.join(OUT, "history.csv"), history,
                  ["scene", "projection", "method", "step", "time", "attempt", "iteration",
                   "energy", "gradient_norm", "step_length", "max_step",
                   "linear_iterations", "direction"])
    plot(history, os.path.join(OUT, "rol.png"))
    text = report(runs, history, meta["seconds"], meta["machine"])
    with open(os.path.join(OUT, "rol.md"), "w") as f:
        f.write(text)
    print(text)
    print("wrote doc/results/rol/{runs,steps,history}.csv, meta.json, rol.png, rol.md")


if __name__ == "__main__":
    main()
