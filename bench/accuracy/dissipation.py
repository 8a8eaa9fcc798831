"""Section 3: backward Euler's numerical dissipation of one discrete
mode against its exact value 1/(1 + omega^2 dt^2) per step."""
import math
import os
import sys

from common import label_axes, lame, plt, read_rows, run_scene, save

DISS_E, DISS_NU, DISS_RHO, DISS_V = 1e6, 0.3, 1000.0, 1.0
OMEGA_DT = [0.1, 0.3, 1.0, 3.0, 10.0]


def q1_free_vertex(lumped):
    """K and M (2x2) of the vertex (1, 1) of the Q1 square [0,1]^2, plane
    strain, 2 x 2 Gauss quadrature of the bilinear shape functions; the
    other three vertices are clamped, so these blocks are the whole
    discrete system."""
    lam, mu = lame(DISS_E, DISS_NU)
    r = 0.5 / math.sqrt(3)
    gauss = [(0.5 - r, 0.5), (0.5 + r, 0.5)]
    vertices = [(0, 0), (1, 0), (0, 1), (1, 1)]

    def shape(a, x, y):
        vx, vy = vertices[a]
        fx, dfx = (x, 1.0) if vx else (1 - x, -1.0)
        fy, dfy = (y, 1.0) if vy else (1 - y, -1.0)
        return fx * fy, (dfx * fy, fx * dfy)

    n = 8
    K = [[0.0] * n for _ in range(n)]
    M = [[0.0] * n for _ in range(n)]
    for x, wx in gauss:
        for y, wy in gauss:
            w = wx * wy
            for a in range(4):
                Na, dNa = shape(a, x, y)
                for b in range(4):
                    Nb, dNb = shape(b, x, y)
                    for i in range(2):
                        M[2 * a + i][2 * b + i] += w * DISS_RHO * Na * Nb
                        for j in range(2):
                            # C_ikjl dNa_k dNb_l, C = lam d_ik d_jl + mu (d_ij d_kl + d_il d_kj)
                            K[2 * a + i][2 * b + j] += w * (
                                lam * dNa[i] * dNb[j] + mu * dNa[j] * dNb[i] +
                                (mu * sum(dNa[k] * dNb[k] for k in range(2))
                                 if i == j else 0.0))
    if lumped:
        M = [[sum(M[i]) if i == j else 0.0 for j in range(n)] for i in range(n)]
    free = [6, 7]
    return ([[K[i][j] for j in free] for i in free],
            [[M[i][j] for j in free] for i in free])


def dissipation_scene(lumped, mode, dt, steps):
    vy = "%g*x*y" % (DISS_V * mode[1])
    return f"""# One Q1 cell, three vertices clamped (bench/accuracy/run.py): the
# vertex (1, 1) starts with the velocity of one discrete mode.
set Dimension = 2
subsection Mesh
  set Generator arguments = 1, 1 : 0, 0 : 1, 1 : true
end
subsection Discretization
  set Finite element degree = 1
  set Lumped mass = {"true" if lumped else "false"}
end
subsection Materials
  subsection Material 0
    set Model = linear
    set Young's modulus = {DISS_E:g}
    set Poisson's ratio = {DISS_NU:g}
    set Density = {DISS_RHO:g}
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
  set Prescribed boundary ids = 0, 2
  set Prescribed displacement = 0; 0
end
subsection Loads
  set Gravity = 0, 0
end
subsection Initial conditions
  set Initial velocity = {DISS_V:g}*x*y; {vy}
end
subsection Time
  set Time step = {dt:.17g}
  set End time = {steps * dt:.17g}
end
subsection Nonlinear solver
  set Tolerance = 1e-11
end
subsection Output
  set Probe points = 1, 1
end
"""


def run(work):
    lam, mu = lame(DISS_E, DISS_NU)
    cases = []
    for lumped in (False, True):
        K, M = q1_free_vertex(lumped)
        m = M[0][0]
        if abs(M[0][1]) > 1e-12 * m or abs(M[1][1] - m) > 1e-12 * m:
            sys.exit("the free vertex's mass block is not m I: %r" % M)
        closed = ((lam + 3 * mu) / 3, (lam + mu) / 4,
                  DISS_RHO / (4 if lumped else 9))
        if max(abs(K[0][0] - closed[0]), abs(K[0][1] - closed[1])) > 1e-9 * K[0][0] \
                or abs(m - closed[2]) > 1e-12 * m:
            sys.exit("quadrature K, M differ from the closed form")
        for mode in ((1, 1), (1, -1)):
            if lumped and mode == (1, -1):
                continue
            omega2 = (K[0][0] + mode[1] * K[0][1]) / m
            omega = math.sqrt(omega2)
            for wdt in OMEGA_DT:
                dt = wdt / omega
                # Stop while the energy is above ~1e-6 of its start.
                steps = max(2, min(8, int(6 / math.log10(1 + wdt ** 2))))
                label = "diss_%s_%s_%g" % ("lumped" if lumped else "consistent",
                                           "sym" if mode[1] > 0 else "anti", wdt)
                _, out = run_scene(dissipation_scene(lumped, mode, dt, steps),
                                   work, label)
                rows = read_rows(os.path.join(out, "statistics.csv"))
                probes = read_rows(os.path.join(out, "probes.csv"))
                energies = [float(r["total_energy"]) for r in rows]
                e0 = 0.5 * 2 * m * DISS_V ** 2
                deviations, measured = [], []
                for k in range(1, len(rows)):
                    if rows[k]["converged"] != "1" or rows[k]["retries"] != "0":
                        sys.exit("%s: step %d did not converge at once" % (label, k))
                    step_dt = float(rows[k]["dt"])
                    exact = 1 / (1 + omega2 * step_dt ** 2)
                    ratio = energies[k] / energies[k - 1]
                    measured.append(ratio)
                    deviations.append(abs(ratio / exact - 1))
                amplitude = max(abs(float(p["ux"])) for p in probes)
                off_mode = max(abs(float(p["ux"]) - mode[1] * float(p["uy"]))
                               for p in probes) / amplitude
                cases.append({
                    "mass": "lumped" if lumped else "consistent",
                    "mode": "(1, %d)" % mode[1], "k_xx": K[0][0], "k_xy": K[0][1],
                    "m": m, "omega": omega, "omega_dt": wdt, "dt": dt,
                    "steps": len(rows) - 1, "exact": 1 / (1 + wdt ** 2),
                    "measured_mean": sum(measured) / len(measured),
                    "max_deviation": max(deviations),
                    "initial_energy_error": abs(energies[0] / e0 - 1),
                    "final_over_initial": energies[-1] / energies[0],
                    "off_mode": off_mode,
                    "newton": sum(int(r["newton_iterations"]) for r in rows[1:])})
    return {"cases": cases, "lambda": lam, "mu": mu}


def plot(res):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    xs = [10 ** (-1.2 + 2.4 * i / 200) for i in range(201)]
    a1.loglog(xs, [1 / (1 + x * x) for x in xs], "k-", lw=1,
              label="1 / (1 + omega^2 dt^2)")
    markers = {"consistent (1, 1)": "o", "consistent (1, -1)": "s",
               "lumped (1, 1)": "^"}
    groups = {}
    for c in res["cases"]:
        groups.setdefault("%s %s" % (c["mass"], c["mode"]), []).append(c)
    for name, cs in groups.items():
        a1.loglog([c["omega_dt"] for c in cs], [c["measured_mean"] for c in cs],
                  markers[name], mfc="none", ms=8,
                  label="vbe, %s mass, mode %s" % tuple(name.split(" ", 1)))
        a2.loglog([c["omega_dt"] for c in cs],
                  [max(c["max_deviation"], 1e-17) for c in cs], markers[name] + "-",
                  mfc="none", label=name)
    a2.axhline(1e-8, color="k", ls=":", lw=1, label="1e-8")
    label_axes(a1, "omega dt", "energy ratio per step",
               "backward Euler on one discrete mode")
    label_axes(a2, "omega dt", "max over steps |measured / exact - 1|",
               "agreement with 1 / (1 + omega^2 dt^2)")
    save(fig, "accuracy_dissipation.png")


def doc(res):
    cs = res["cases"]
    c0 = next(c for c in cs if c["mass"] == "consistent" and c["mode"] == "(1, 1)")
    c1 = next(c for c in cs if c["mass"] == "consistent" and c["mode"] == "(1, -1)")
    cl = next(c for c in cs if c["mass"] == "lumped")
    worst = max(c["max_deviation"] for c in cs)
    lines = [
        "## 3. Numerical dissipation of backward Euler against its exact value", "",
        "For a linear system M q'' + K q = 0, take a mode K phi = omega^2 M phi "
        "and its coordinates y = (omega q, q') (so that the energy 1/2 q'^T M q' "
        "+ 1/2 q^T K q = 1/2 |y|^2 for a mass-normalized phi). Backward Euler "
        "(q_{n+1} = q_n + dt v_{n+1}, v_{n+1} = v_n - dt omega^2 q_{n+1}) is", "",
        "    (I - omega dt J) y_{n+1} = y_n,   J = [[0, 1], [-1, 0]] skew,",
        "    (I - omega dt J)^T (I - omega dt J) = I - omega dt (J + J^T) + omega^2 dt^2 J^T J = (1 + omega^2 dt^2) I,",
        "    so |y_{n+1}|^2 = |y_n|^2 / (1 + omega^2 dt^2):", "",
        "each step multiplies the mode's energy by exactly 1/(1 + omega^2 dt^2) "
        "(its amplitude by (1 + omega^2 dt^2)^(-1/2)), at every step, whatever "
        "the phase. Variational BE minimizes E_n, whose minimizer for a linear "
        "material is this step, so vbe should reproduce the factor to solver "
        "precision.", "",
        "Scene (written by the script, `dissipation_scene`): `Dimension = 2` "
        "(plane strain), one Q1 cell [0,1]^2 (`Generator arguments = 1, 1 : 0, 0 "
        ": 1, 1 : true`), `Prescribed boundary ids = 0, 2` with `Prescribed "
        "displacement = 0; 0` (the faces x = 0 and y = 0: three vertices fixed, "
        "only (1, 1) free), `Model = linear`, E = 1e6 Pa, nu = 0.3, rho = 1000 "
        "kg/m^3, gravity 0, `Initial velocity = x*y; x*y` (the free vertex's "
        "bilinear hat along (1, 1); `x*y; -x*y` for the other mode), Newton at "
        "relative tolerance 1e-11. The free vertex's 2 x 2 stiffness and mass "
        "are the whole discrete system; the script forms them by 2 x 2 Gauss "
        "quadrature of the Q1 shape functions and checks them against the "
        "closed form k_xx = k_yy = (lambda + 3 mu)/3, k_xy = (lambda + mu)/4, "
        "m = rho/9 (consistent; rho/4 lumped). By the x <-> y symmetry the "
        "modes are (1, 1) and (1, -1) with omega^2 = (k_xx +- k_xy)/m:", "",
        "| mass | k_xx (N/m) | k_xy (N/m) | m (kg) | omega (1, 1) (rad/s) | omega (1, -1) (rad/s) |",
        "|---|---|---|---|---|---|",
        "| consistent | %.6g | %.6g | %.6g | %.6g | %.6g |" % (
            c0["k_xx"], c0["k_xy"], c0["m"], c0["omega"], c1["omega"]),
        "| lumped | %.6g | %.6g | %.6g | %.6g | |" % (
            cl["k_xx"], cl["k_xy"], cl["m"], cl["omega"]), "",
        "dt = (omega dt) / omega; each run takes up to 8 steps (fewer for large "
        "omega dt, so that the energy stays above about 1e-6 of its start). "
        "Measured: total_energy[n+1] / total_energy[n] from statistics.csv "
        "(kinetic + elastic; no other term), every step.", "",
        "| mass | mode | omega dt | dt (s) | steps | exact 1/(1 + omega^2 dt^2) | measured (mean over steps) | max over steps of abs(measured/exact - 1) | E_end / E_0 |",
        "|---|---|---|---|---|---|---|---|---|"]
    for c in cs:
        lines.append("| %s | %s | %g | %.4g | %d | %.10f | %.10f | %.1e | %.3e |" % (
            c["mass"], c["mode"], c["omega_dt"], c["dt"], c["steps"], c["exact"],
            c["measured_mean"], c["max_deviation"], c["final_over_initial"]))
    lines += [
        "",
        "What holds: the measured energy ratio per step equals 1/(1 + omega^2 "
        "dt^2) to %.1e relative or better in every step of every run (omega dt "
        "from 0.1 to 10, consistent and lumped mass, both modes); the initial "
        "kinetic energy 1/2 (2 m) v^2 in statistics.csv matches to %.0e, and the "
        "free vertex moves along its mode (|u_x -+ u_y| <= %.0e max |u_x|). "
        "statistics.csv prints 12 significant digits, which bounds what the "
        "comparison can show (about 1e-11). At omega dt = 1 the step turns "
        "(omega q, v) by 45 degrees and scales it by 1/sqrt(2), so every fourth "
        "step lands on q = 0, where the predictor q_n + dt v_n is already the "
        "minimizer (those steps take 0 Newton iterations)." % (
            worst, max(c["initial_energy_error"] for c in cs),
            max(max(c["off_mode"] for c in cs), 1e-16)),
        "",
        "What it means for a scene: a mode with omega dt = 0.1 keeps "
        "(1 + 0.01)^(-N) of its energy after N steps, 1 - 0.0628 per period "
        "(2 pi / 0.1 = 63 steps). The first bending mode of the default "
        "cantilever (beam theory: omega_1 = 1.875^2 sqrt(E I / (rho A L^4)) = "
        "4.5 rad/s) has omega dt = 0.045 at dt = 0.01 s and loses about 25 % of "
        "its energy per period (1.4 s); modes with omega dt >> 1 are gone within "
        "a step.",
        "", "![dissipation](accuracy_dissipation.png)", ""]
    return lines


def summary(res):
    return ["| BE energy factor per step against 1/(1 + omega^2 dt^2), omega dt "
            "= 0.1 .. 10, one discrete mode | largest relative deviation %.1e | "
            "0 (round-off) |" % max(c["max_deviation"] for c in res["cases"])]
