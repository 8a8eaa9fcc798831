"""Section 4: each integrator's numerical dissipation of one discrete mode
(one free vertex of one Q1 cell, linear material; bench/accuracy/
dissipation.py) against its exact value."""
import cmath
import math
import os
import sys

from dissipation import DISS_V, dissipation_scene, q1_free_vertex
from icommon import COLORS, INTEGRATORS, SHORT, label_axes, plt, read_rows, run, save, vt

OMEGA_DT = [0.1, 0.3, 1.0, 3.0, 10.0]
MODES = ((1, 1), (1, -1))
MAX_STEPS = 8


def exact_energies(name, h, steps):
    """E_n / E_0, n = 0..steps, of the scheme on q'' = -omega^2 q from q = 0,
    q' = V, h = omega dt. In z = omega q + i q' (energy |z|^2 / 2):
    backward Euler (1 + i h) z_{n+1} = z_n; BDF2 (3/2 + i h) z_{n+1} =
    2 z_n - z_{n-1} / 2 after one backward Euler step; the midpoint rule
    (and Newmark, the same on a linear system) (1 + i h/2) z_{n+1} =
    (1 - i h/2) z_n."""
    z = [1j]
    for n in range(steps):
        if name == "backward_euler" or (name == "bdf2" and n == 0):
            z.append(z[-1] / (1 + 1j * h))
        elif name == "bdf2":
            z.append((2 * z[-1] - 0.5 * z[-2]) / (1.5 + 1j * h))
        else:
            z.append(z[-1] * (1 - 0.5j * h) / (1 + 0.5j * h))
    return [abs(v) ** 2 for v in z]


def bdf2_rho(h):
    """Spectral radius of BDF2's amplification matrix on (z_n, z_{n-1}):
    the roots of (3/2 + i h) l^2 - 2 l + 1/2 = 0."""
    a, b, c = 1.5 + 1j * h, -2.0, 0.5
    d = cmath.sqrt(b * b - 4 * a * c)
    return max(abs((-b + d) / (2 * a)), abs((-b - d) / (2 * a)))


def steps_for(name, h):
    """Up to MAX_STEPS, while the exact energy stays above 1e-6 of E_0."""
    e = exact_energies(name, h, MAX_STEPS)
    n = MAX_STEPS
    while n > 2 and e[n] < 1e-6:
        n -= 1
    return n


def run_section(work):
    K, M = q1_free_vertex(False)
    m = M[0][0]
    cases = []
    for mode in MODES:
        omega = math.sqrt((K[0][0] + mode[1] * K[0][1]) / m)
        for name in INTEGRATORS:
            for h in OMEGA_DT:
                dt = h / omega
                steps = steps_for(name, h)
                label = "mode_%s_%s_%g" % (name, "sym" if mode[1] > 0 else "anti", h)
                scene = vt.write_text(os.path.join(work, label + ".prm"),
                                      dissipation_scene(False, mode, dt, steps))
                out = os.path.join(work, label)
                run("run", scene, ["Time/Integrator=" + name], out, work)
                rows = read_rows(os.path.join(out, "statistics.csv"))
                for r in rows[1:]:
                    if r["converged"] != "1":
                        sys.exit("%s: step %s did not converge" % (label, r["step"]))
                E = [float(r["total_energy"]) for r in rows]
                ex = exact_energies(name, h, len(rows) - 1)
                meas = [e / E[0] for e in E]
                dev = max(abs(a / b - 1) for a, b in zip(meas[1:], ex[1:]))
                n = len(rows) - 1
                factor = {"backward_euler": 1 / (1 + h * h), "bdf2": bdf2_rho(h) ** 2}.get(name, 1.0)
                cases.append({
                    "integrator": name, "mode": "(1, %d)" % mode[1], "omega": omega,
                    "omega_dt": h, "dt": dt, "steps": n, "factor": factor,
                    "exact_end": ex[-1], "measured_end": meas[-1],
                    "exact_mean": ex[-1] ** (1.0 / n), "measured_mean": meas[-1] ** (1.0 / n),
                    "max_deviation": dev, "E0": E[0], "E0_expected": m * DISS_V ** 2,
                    "newton": sum(int(r["newton_iterations"]) for r in rows[1:])})
        print("  mode %r done" % (mode,), flush=True)
    return {"cases": cases}


def plot(res):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11.5, 4.4))
    xs = [10 ** (-1.2 + 2.4 * i / 200) for i in range(201)]
    a1.loglog(xs, [1 / (1 + x * x) for x in xs], "-", color=COLORS["backward_euler"],
              lw=1, label="BE exact 1/(1 + h^2)")
    a1.loglog(xs, [bdf2_rho(x) ** 2 for x in xs], "-", color=COLORS["bdf2"], lw=1,
              label="BDF2 exact rho(A)^2")
    a1.axhline(1.0, color="0.5", lw=1, label="Newmark, midpoint exact: 1")
    for name in INTEGRATORS:
        cs = [c for c in res["cases"] if c["integrator"] == name and c["mode"] == "(1, 1)"]
        a1.loglog([c["omega_dt"] for c in cs], [c["measured_mean"] for c in cs], "o",
                  color=COLORS[name], mfc="none", ms=8,
                  label="vbe %s: (E_N/E_0)^(1/N)" % SHORT[name])
        a2.loglog([c["omega_dt"] for c in cs], [max(c["max_deviation"], 1e-16) for c in cs],
                  "o-", color=COLORS[name], label=SHORT[name])
    label_axes(a1, "omega dt", "energy factor per step", "one discrete mode, mode (1, 1)")
    label_axes(a2, "omega dt", "max over n |E_n measured / E_n exact - 1|",
               "agreement with the exact recurrence")
    save(fig, "integrators_modes.png")


def doc(res):
    cs = res["cases"]
    lines = [
        "### 4. Numerical dissipation of one discrete mode, per method, against its exact value", "",
        "The scene of [accuracy.md](accuracy.md) section 3 (`dissipation_scene` "
        "of bench/accuracy/dissipation.py: one Q1 cell, only the vertex (1, 1) "
        "free, linear material, consistent mass, the initial velocity of one of "
        "its two modes, Newton at 1e-11) with `Time/Integrator` set. With h = "
        "omega dt and z = omega q + i q' (energy |z|^2/2), the schemes on q'' = "
        "-omega^2 q are exactly", "",
        "    backward Euler:     (1 + i h) z_{n+1} = z_n                        energy factor 1/(1 + h^2) every step",
        "    midpoint, Newmark:  (1 + i h/2) z_{n+1} = (1 - i h/2) z_n          factor 1 (|.| of a Cayley transform)",
        "    BDF2:               (3/2 + i h) z_{n+1} = 2 z_n - z_{n-1}/2,  z_1 = z_0/(1 + i h)  (its BE start)", "",
        "BDF2's amplification matrix on (z_n, z_{n-1}) is [[2/(3/2 + i h), "
        "-1/(2 (3/2 + i h))], [1, 0]]; its eigenvalues are the roots of (3/2 + i "
        "h) l^2 - 2 l + 1/2 = 0, and the energy factor per step tends to rho^2 "
        "(column 'factor'), but is not the same every step, so BDF2 is compared "
        "step by step with the energy E_n of this recurrence computed by the "
        "script from the same start. (Newmark with beta = 1/4, gamma = 1/2 and "
        "the midpoint rule give the same z_n on a linear system.) Measured: "
        "total_energy of statistics.csv, E_n / E_0. Runs: up to %d steps, fewer "
        "where the exact energy would fall below 1e-6 E_0." % MAX_STEPS, "",
        "| integrator | mode | omega dt | dt (s) | steps | factor per step (exact) | exact E_N/E_0 | measured E_N/E_0 | max over n abs(E_n meas / E_n exact - 1) |",
        "|---|---|---|---|---|---|---|---|---|"]
    for c in cs:
        lines.append("| %s | %s | %g | %.4g | %d | %.10f | %.6e | %.6e | %.1e |" % (
            c["integrator"], c["mode"], c["omega_dt"], c["dt"], c["steps"], c["factor"],
            c["exact_end"], c["measured_end"], c["max_deviation"]))
    worst = {n: max(c["max_deviation"] for c in cs if c["integrator"] == n) for n in INTEGRATORS}
    lines += [
        "", "What holds: the measured energies follow the exact recurrences to "
        "%s relative at worst (every step, omega dt = 0.1 to 10, both modes). "
        "statistics.csv prints 12 significant digits and Newton stops at a "
        "relative gradient of 1e-11, which bounds what the comparison can show. "
        "Why: for a linear material each step's incremental potential is "
        "quadratic and its minimizer is the scheme's linear step, so vbe "
        "reproduces the recurrence up to the solver tolerance; BE and BDF2 damp "
        "high omega dt (both are L-stable: the factor tends to 0), the midpoint "
        "rule and Newmark keep every mode's energy at any omega dt." % (
            ", ".join("%s %.1e" % (SHORT[n], worst[n]) for n in INTEGRATORS)),
        "", "![dissipation per method](integrators_modes.png)", ""]
    return lines
