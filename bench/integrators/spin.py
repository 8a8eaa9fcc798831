"""Section 5: a free Neo-Hookean bar spinning at omega dt = 1.5, every
integrator, a few hundred steps: its total energy over time."""
import math
import os
import subprocess
import time

from icommon import (COLORS, INTEGRATORS, ROOT, SHORT, THREADS, label_axes, plt,
                     read_rows, save, shown, vb, vt)

SCENE = os.path.join(ROOT, "parameters", "default.prm")
OMEGA, OMEGA_DT, STEPS = 10.0, 1.5, 200
DT = OMEGA_DT / OMEGA
TIMEOUT = 300        # s per run; a run that takes longer is recorded as a timeout
RISE = 1e-8          # a rise of total_energy above RISE * E_0 is flagged
SETS = ["Boundary conditions/Clamped boundary ids=", "Loads/Gravity=0, 0, 0",
        "Initial conditions/Initial velocity=%g*(0.05-y); %g*(x-0.5); 0" % (OMEGA, OMEGA),
        "Time/Time step=%g" % DT, "Time/End time=%g" % (STEPS * DT)]


def run_section(work, only=None, runs=None, old=None):
    res = {"command": shown("run", SCENE, SETS + ["Time/Integrator=newmark"]),
           "omega": OMEGA, "dt": DT, "steps": STEPS, "integrators": {}}
    if old is not None:
        res["integrators"] = dict(old["integrators"])
    for name in INTEGRATORS:
        if only is not None and name not in only:
            continue
        out = os.path.join(work, "spin_" + name)
        cmd = vt.vbe_command(vb.VBE, "run", SCENE, [THREADS] + SETS + [
            "Time/Integrator=" + name] + vt.output_sets(out))
        try:
            done = vt.run(cmd, work, timeout=TIMEOUT)
        except subprocess.TimeoutExpired as ex:
            done = subprocess.CompletedProcess(cmd, "timeout", ex.stdout or "", ex.stderr or "")
            if isinstance(done.stdout, bytes):
                done.stdout, done.stderr = done.stdout.decode(errors="replace"), \
                    done.stderr.decode(errors="replace")
        if done.returncode not in (0, 1, "timeout"):
            raise SystemExit("spin %s: vbe exit %d\n%s" % (name, done.returncode, done.stderr))
        rows = read_rows(os.path.join(out, "statistics.csv"))
        t = [float(r["time"]) for r in rows]
        E = [float(r["total_energy"]) for r in rows]
        E0 = E[0]
        rises = [(int(rows[n]["step"]), (E[n] - E[n - 1]) / E0)
                 for n in range(1, len(E)) if E[n] - E[n - 1] > RISE * E0]
        top = max(rises, key=lambda r: r[1]) if rises else None
        n40 = min(40, len(E) - 1)
        failure = [l for l in (done.stdout + done.stderr).splitlines() if "error" in l.lower()]
        res["integrators"][name] = {
            "rc": done.returncode, "failure": failure[-3:], "folder": out,
            "t": t, "E_rel": [e / E0 for e in E], "E0": E0,
            "end": E[-1] / E0, "steps_done": len(rows) - 1,
            "after_40": E[n40] / E0, "rises": len(rises),
            "largest_rise": top, "max_rel": max(E) / E0, "min_rel": min(E) / E0,
            "newton": sum(int(r["newton_iterations"]) for r in rows[1:]),
            "retries": sum(int(r["retries"]) for r in rows[1:]),
            "wall": float(rows[-1]["wall_seconds"]), "binary": vb.VBE,
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
        v = res["integrators"][name]
        print("  spin %s: rc %s, %d steps, E_end/E_0 %.3g, %d rises" % (
            name, done.returncode, v["steps_done"], v["end"], v["rises"]), flush=True)
    return res


def plot(res):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.4))
    for name in INTEGRATORS:
        v = res["integrators"][name]
        a1.plot(v["t"], v["E_rel"], "-", color=COLORS[name], lw=1, label=SHORT[name])
        a2.semilogy(v["t"], [max(e, 1e-16) for e in v["E_rel"]], "-", color=COLORS[name],
                    lw=1, label=SHORT[name])
    label_axes(a1, "time [s]", "total energy / E_0",
               "free Neo-Hookean bar spinning, omega dt = %g" % OMEGA_DT)
    a1.grid(True, lw=0.3)
    label_axes(a2, "time [s]", "total energy / E_0 (log)", "the same, log scale")
    save(fig, "integrators_spin.png")


def fallbacks(v):
    """Steps with integrator_fallback = 1 (read once from the run folder)."""
    f = os.path.join(v["folder"], "statistics.csv")
    if "fallbacks" not in v and os.path.isfile(f):
        rows = read_rows(f)[1:]
        if rows and "integrator_fallback" in rows[0]:
            v["fallbacks"] = sum(int(float(r["integrator_fallback"] or 0)) for r in rows)
    return v.get("fallbacks")


def verdict(name, v):
    how = ("**timed out** after %d s, %d of %d steps written" % (TIMEOUT, v["steps_done"], STEPS)
           if v["rc"] == "timeout" else "exit %s, %d steps" % (v["rc"], v["steps_done"]))
    if fallbacks(v):
        how += ", %d backward Euler fallback steps" % fallbacks(v)
    if v["max_rel"] > 1 + 1e-6:
        gain = "gains energy: up to %.3g E_0, %d rising steps" % (v["max_rel"], v["rises"])
    elif v["rises"]:
        gain = "%d rising steps, never above E_0" % v["rises"]
    else:
        gain = "energy never rises"
    return "%s (%s): E_40 / E_0 = %.3g, E_end / E_0 = %.3g, %s" % (
        SHORT[name], how, v["after_40"], v["end"], gain)


def doc(res):
    lines = [
        "### 5. A free Neo-Hookean bar spinning (omega dt = %g)" % OMEGA_DT, "",
        "`parameters/default.prm` (1 x 0.1 x 0.1 m, Q2 16 x 2 x 2, Neo-Hookean "
        "E = 2e6 Pa) without clamps or gravity, starting as a rigid rotation "
        "about the z axis through its centre, omega = %g rad/s (v = omega (0.05 "
        "- y, x - 0.5, 0)), dt = %g s (omega dt = %g: 1.5 rad of rotation per "
        "step), %d steps:" % (res["omega"], res["dt"], OMEGA_DT, res["steps"]), "",
        "    " + res["command"], "",
        "Energy: statistics.csv total_energy (elastic + kinetic) over its value "
        "E_0 at t = 0. A rise: a step whose total energy exceeds the previous "
        "one's by more than %g E_0 (well above what Newton's relative gradient "
        "tolerance 1e-9 leaves in the energy). Angular momentum is not in "
        "statistics.csv and is not measured." % RISE, "",
        "| integrator | exit | steps | Newton its | retries | wall s | E after 40 steps / E_0 | E_end / E_0 | min, max E / E_0 | steps with a rise | largest rise / E_0 (step) |",
        "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name in INTEGRATORS:
        v = res["integrators"][name]
        lr = v["largest_rise"]
        lines.append("| %s | %s | %d | %d | %d | %.1f | %.3e | %.3e | %.3g, %.3g | %d | %s |" % (
            name, v["rc"], v["steps_done"], v["newton"], v["retries"], v["wall"],
            v["after_40"], v["end"], v["min_rel"], v["max_rel"], v["rises"],
            "**%.2e** (%d)" % (lr[1], lr[0]) if lr else "none"))
    be = res["integrators"]["backward_euler"]
    lines += [
        "", "The claim \"a free Neo-Hookean bar spinning at omega dt = 1.5 loses "
        "99%% of its energy in 40 steps\" for backward Euler: measured E_40 / "
        "E_0 = %.3g, so it %s here." % (
            be["after_40"], "holds" if be["after_40"] <= 0.01 else "does not hold"),
        "", "Per integrator: %s." % "; ".join(verdict(n, res["integrators"][n]) for n in INTEGRATORS),
        "", "Why: backward Euler and BDF2 are L-stable and damp every mode "
        "that dt does not resolve, and at omega dt = 1.5 the rotation itself "
        "is such a motion: their numerical damping takes its kinetic energy. Newmark (the "
        "trapezoidal rule) and the midpoint conserve the energy of a linear "
        "system exactly; a large rotation makes the elastic force strongly "
        "nonlinear in x (a rigid rotation of 1.5 rad per step is far from "
        "the linearization), and for a nonlinear system neither scheme has "
        "a bounded energy: the trapezoidal rule's averaged force does not "
        "do the work the potential loses over the step, and the error has "
        "either sign. Rises are steps where total_energy grows; any rise "
        "is numerical (the bar is free, nothing does work on it). The "
        "energy swings make Newton slow (tens of iterations per step), so "
        "the conserving schemes are also the expensive ones here; a run cut "
        "by the %d s limit is a timeout, not a failure of vbe." % TIMEOUT,
        "", "![spinning bar](integrators_spin.png)", ""]
    return lines
