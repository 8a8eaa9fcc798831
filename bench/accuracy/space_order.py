"""Section 2: order in space with a manufactured solution of linear
elasticity (Q1, Q2 on hexahedra, P1, P2 on tetrahedra)."""
import math
import os
import re
import sys

from common import fit, label_axes, lame, plt, pm, read_rows, run_scene, save

MMS_E, MMS_NU, MMS_A = 1e6, 0.3, 1e-3
MMS_MESHES = {  # element: (cell type, degree, repetitions per direction)
    "Q1": ("hypercube", 1, [4, 8, 16, 32]),
    "Q2": ("hypercube", 2, [2, 4, 8, 16]),
    "P1": ("simplex", 1, [2, 4, 8, 16]),
    "P2": ("simplex", 2, [1, 2, 4, 8]),
}
W = ["sin(pi*y)*sin(pi*z)", "sin(pi*z)*sin(pi*x)", "sin(pi*x)*sin(pi*y)"]
G = ["cos(pi*x)*sin(pi*y)*sin(pi*z)", "sin(pi*x)*cos(pi*y)*sin(pi*z)",
     "sin(pi*x)*sin(pi*y)*cos(pi*z)"]


def mms_u(p):
    x, y, z = (math.pi * c for c in p)
    s, c = [math.sin(x), math.sin(y), math.sin(z)], [math.cos(x), math.cos(y), math.cos(z)]
    w = [s[1] * s[2], s[2] * s[0], s[0] * s[1]]
    gg = [c[0] * s[1] * s[2], s[0] * c[1] * s[2], s[0] * s[1] * c[2]]
    return [MMS_A * (a + b) for a, b in zip(w, gg)], w, gg


def mms_b(p):
    lam, mu = lame(MMS_E, MMS_NU)
    _, w, gg = mms_u(p)
    return [MMS_A * math.pi ** 2 * (2 * mu * a + 3 * (lam + 2 * mu) * b)
            for a, b in zip(w, gg)]


def mms_check():
    """-div sigma(u) by nested central differences (grad u from u, sigma
    from grad u, div sigma from sigma) against the hand-derived b."""
    lam, mu = lame(MMS_E, MMS_NU)
    h1, h2 = 1e-4, 1e-4

    def grad_u(p):
        out = [[0.0] * 3 for _ in range(3)]
        for j in range(3):
            a, b = list(p), list(p)
            a[j] += h1
            b[j] -= h1
            ua, ub = mms_u(a)[0], mms_u(b)[0]
            for i in range(3):
                out[i][j] = (ua[i] - ub[i]) / (2 * h1)
        return out

    def sigma(p):
        du = grad_u(p)
        eps = [[0.5 * (du[i][j] + du[j][i]) for j in range(3)] for i in range(3)]
        tr = eps[0][0] + eps[1][1] + eps[2][2]
        return [[lam * tr * (i == j) + 2 * mu * eps[i][j] for j in range(3)]
                for i in range(3)]

    worst = 0.0
    points = [(0.13, 0.37, 0.71), (0.5, 0.5, 0.5), (0.91, 0.08, 0.44),
              (0.27, 0.83, 0.19), (0.02, 0.6, 0.97)]
    # Relative to the largest |b| over the cube (b vanishes on some edges).
    scale = MMS_A * math.pi ** 2 * 3 * (lame(MMS_E, MMS_NU)[0] +
                                                 2 * lame(MMS_E, MMS_NU)[1])
    for p in points:
        div = [0.0] * 3
        for j in range(3):
            a, b = list(p), list(p)
            a[j] += h2
            b[j] -= h2
            sa, sb = sigma(a), sigma(b)
            for i in range(3):
                div[i] += (sa[i][j] - sb[i][j]) / (2 * h2)
        b = mms_b(p)
        worst = max(worst, max(abs(-d - v) for d, v in zip(div, b)) / scale)
    return worst, len(points)


def mms_scene(cells, cell_type, degree):
    lam, mu = lame(MMS_E, MMS_NU)
    u = "; ".join("%g*(%s + %s)" % (MMS_A, a, b) for a, b in zip(W, G))
    c1 = MMS_A * math.pi ** 2 * 2 * mu
    c2 = MMS_A * math.pi ** 2 * 3 * (lam + 2 * mu)
    b = "; ".join("%.17g*%s + %.17g*%s" % (c1, a, c2, bb) for a, bb in zip(W, G))
    return f"""# Manufactured solution (bench/accuracy/run.py): linear elasticity on
# the unit cube, u prescribed on every face, the body force -div sigma(u).
subsection Mesh
  set Generator arguments = {cells}, {cells}, {cells} : 0, 0, 0 : 1, 1, 1 : true
  set Cell type = {cell_type}
end
subsection Discretization
  set Finite element degree = {degree}
end
subsection Materials
  subsection Material 0
    set Model = linear
    set Young's modulus = {MMS_E:g}
    set Poisson's ratio = {MMS_NU:g}
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
  set Prescribed boundary ids = 0, 1, 2, 3, 4, 5
  set Prescribed displacement = {u}
end
subsection Loads
  set Gravity = 0, 0, 0
  set Body force = {b}
end
subsection Time
  set Quasi-static = true
  set Time step = 1
  set End time = 1
end
subsection Nonlinear solver
  set Tolerance = 1e-12
end
subsection Output
  set Exact displacement = {u}
end
"""


def run(work):
    fd_error, fd_points = mms_check()
    print("  manufactured body force: finite-difference check %.2e" % fd_error)
    if fd_error > 1e-6:
        sys.exit("the hand-derived body force disagrees with -div sigma(u) "
                 "by %.2e" % fd_error)
    # ||u||_L2 over the unit cube, for scale (midpoint rule, 40^3 cells).
    n = 40
    unorm = math.sqrt(sum(sum(c * c for c in mms_u(((i + .5) / n, (j + .5) / n, (k + .5) / n))[0])
                          for i in range(n) for j in range(n) for k in range(n)) / n ** 3)
    results = {"fd_error": fd_error, "fd_points": fd_points, "u_norm": unorm,
               "elements": {}}
    for element, (cell_type, degree, sizes) in MMS_MESHES.items():
        rows = []
        for cells in sizes:
            label = "%s_%d" % (element, cells)
            done, out = run_scene(mms_scene(cells, cell_type, degree), work,
                                  label, quiet=False)
            wall = done.seconds
            stats = read_rows(os.path.join(out, "statistics.csv"))[-1]
            dofs = int(re.search(r"(\d+) dofs", done.stdout).group(1))
            if stats["converged"] != "1":
                sys.exit("%s did not converge" % label)
            rows.append({"cells": cells, "h": 1.0 / cells, "dofs": dofs,
                         "error": float(stats["exact_l2_error"]),
                         "newton": int(stats["newton_iterations"]),
                         "wall": wall})
            print("  %s: %d dofs, error %.3e, %.1f s" % (
                label, dofs, rows[-1]["error"], wall), flush=True)
        hs = [r["h"] for r in rows]
        es = [r["error"] for r in rows]
        results["elements"][element] = {
            "cell_type": cell_type, "degree": degree, "rows": rows,
            "fit": fit(hs, es), "fit_fine": fit(hs[1:], es[1:]),
            "local": [math.log2(es[i] / es[i + 1]) for i in range(len(es) - 1)]}
    return results


def plot(res):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for element, data in res["elements"].items():
        hs = [r["h"] for r in data["rows"]]
        es = [r["error"] for r in data["rows"]]
        ax.loglog(hs, es, "o-" if data["cell_type"] == "hypercube" else "s--",
                  label="%s: p = %s" % (element, pm(*data["fit"])))
        p = data["degree"] + 1
        ax.loglog(hs, [es[-1] * (h / hs[-1]) ** p for h in hs], "k:", lw=0.8)
    label_axes(ax, "h (hexahedron edge; a tetrahedron of the 24-split is smaller)",
               "||u_h - u||_L2 [m^2.5]",
               "manufactured solution, linear elasticity (dotted: h^(p+1))",
               fontsize=8)
    save(fig, "accuracy_space.png")


def doc(res):
    lam, mu = lame(MMS_E, MMS_NU)
    lines = [
        "## 2. Order in space (manufactured solution)", "",
        "Linear elasticity (`Model = linear`, E = 1e6 Pa, nu = 0.3: mu = %.6g Pa, "
        "lambda = %.6g Pa), quasi-static, on the unit cube, with the smooth "
        "non-polynomial solution (A = %g m, s_x = sin(pi x), c_x = cos(pi x), ...)"
        % (mu, lam, MMS_A), "",
        "    u = A (w + g),   w = (s_y s_z, s_z s_x, s_x s_y),   g = (c_x s_y s_z, s_x c_y s_z, s_x s_y c_z) = grad(s_x s_y s_z) / pi",
        "",
        "w is divergence free with Laplacian -2 pi^2 w; g is a gradient, div g = "
        "-3 pi s_x s_y s_z and Laplacian -3 pi^2 g. With div sigma = mu Lap u + "
        "(lambda + mu) grad div u:", "",
        "    b = -div sigma(u) = A pi^2 (2 mu w + 3 (lambda + 2 mu) g)", "",
        "(both Lame constants enter, u is non-zero on the boundary). The script "
        "checks b against -div sigma(u) formed by nested central differences "
        "(h = 1e-4) at %d points: largest difference %.1e relative to 3 A pi^2 "
        "(lambda + 2 mu), the scale of b (the differencing error). u is prescribed on all six faces "
        "(`Prescribed boundary ids = 0, 1, 2, 3, 4, 5`), b is `Loads/Body force`, "
        "u is `Output/Exact displacement`, and the error is statistics.csv "
        "`exact_l2_error` (vbe integrates it with p + 3 Gauss points per "
        "direction, QGaussSimplex(4) on tetrahedra). Meshes: n x n x n hexahedra "
        "(`Generator arguments = n, n, n : 0, 0, 0 : 1, 1, 1 : true`), h = 1/n; "
        "P1/P2 on the same hexahedra split into 24 tetrahedra each (`Cell type "
        "= simplex`). Nonlinear tolerance 1e-12 (relative gradient), linear "
        "solver `auto`. ||u||_L2 = %.3e m^2.5. The scene files are written by "
        "the script (`mms_scene`); each is one `build/vbe run`."
        % (res["fd_points"], res["fd_error"], res["u_norm"]), "",
        "| element | n | dofs | Newton its | wall s | L2 error | error ratio | local order |",
        "|---|---|---|---|---|---|---|---|"]
    for element, data in res["elements"].items():
        for i, r in enumerate(data["rows"]):
            ratio = data["rows"][i - 1]["error"] / r["error"] if i else None
            lines.append("| %s | %d | %d | %d | %.1f | %.3e | %s | %s |" % (
                element, r["cells"], r["dofs"], r["newton"], r["wall"], r["error"],
                "%.2f" % ratio if ratio else "",
                "%.2f" % data["local"][i - 1] if i else ""))
    lines += ["", "| element | expected | fitted order (all sizes) | fitted order (without the coarsest) |",
              "|---|---|---|---|"]
    for element, data in res["elements"].items():
        lines.append("| %s | %d | %s | %s |" % (element, data["degree"] + 1,
                                                pm(*data["fit"]), pm(*data["fit_fine"])))
    worst = max(abs(d["local"][-1] - d["degree"] - 1) for d in res["elements"].values())
    lines += [
        "",
        "What holds: the L2 error falls as h^(p+1) for all four elements (order 2 "
        "for Q1 and P1, 3 for Q2 and P2); the local order between the two finest "
        "meshes is within %.2f of p + 1 for every element. The standard errors "
        "are small because the points lie on a line; the coarsest meshes are "
        "slightly pre-asymptotic." % worst,
        "", "![order in space](accuracy_space.png)", ""]
    return lines


def summary(res):
    return ["| order in h, %s, manufactured solution (L2, fitted) | %s | %d |" % (
        e, pm(*d["fit"]), d["degree"] + 1) for e, d in res["elements"].items()]
