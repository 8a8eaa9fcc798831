#!/usr/bin/python3
"""stability_*: every step ends at a certified minimum (issue 25).

--case euler: parameters/euler_buckling.prm, a perfect Neo-Hookean column
    (1 m, 5 x 8 cm, E = 1e7 Pa, clamped foot, free top) under an axial
    dead load ramped from 0.96 to 1.02 of Euler's
    P_cr = pi^2 E I / (4 L^2) in 0.3% steps, quasi-static.
    1. Without escape (Escape budget = 0), twice: the certificate by
       inertia (MUMPS' exact count) and by LOBPCG (the smallest eigenvalue
       lambda of H v = lambda M v at each load). The column stays straight
       (lateral tip displacement below 1e-9 m: the straight state is a
       stationary point at every load and Newton converges to it); lambda
       falls with the load and changes sign once; the two methods agree
       step by step (inertia 0 where lambda > 0, 1 where lambda < 0: two
       independent decisions); above the crossing every step is flagged
       (negative_eigenvalues = 1). The FE critical load P_fe is where
       lambda crosses zero (linear interpolation between the bracketing
       loads); it lies within 1% of P_cr (the mesh, the shear flexibility
       P_cr / (kappa G A) = 1.6e-3 and the pre-buckling shortening 5e-4
       make up the difference; measured and printed).
    0. `vbe buckling` on the scene: the FE linear buckling load P_lin
       (the eigenproblem K_0 + lambda K_1 at the reference state, by
       Sturm bisection) lies within 1% of P_cr, and P_fe (below) within
       2% of P_lin (the issue's bound; measured 0.02%: the pre-buckling
       shortening is all that separates them). A dynamic scene is refused
       in one line (exit 2).
    2. With escape (the defaults): the column buckles in the first step
       whose load lies above P_fe, not before (the step before is
       straight) and every step is a certified minimum
       (negative_eigenvalues = 0) with one escape in the buckling step
       only; from the buckling step on its energy lies below that of the
       straight column at the same load (run 1); buckled means the tip
       moved sideways by more than 1e-6 of the length (the straight column
       stays within 1e-13 m).
--case cooks_slab: parameters/cooks_membrane_slab.prm as it ships (N = 16,
    Q1; the scene certifies every step) with Solver = auto (CG + AMG
    here), klu and mumps, and at Q2 on N = 8 with CG + pmg and mumps: the
    same final state for each element (probe displacements to 1e-6 mm,
    total energy to 1e-9 of it), each step certified; and with Escape
    budget = 0 and mumps, the flat state of the published tables, flagged
    as a saddle (negative_eigenvalues > 0 at the end) with a higher
    energy.
--case arch: parameters/shallow_arch.prm, a shallow clamped arch (plane
    strain, rise 6 r) under a downward dead load ramped from 4.9 to 6.0
    N/m in 0.2% steps, against the shallow-arch theory of
    tests/scenes/arch_theory.py (limit point q* = 5.43626 N/m, no
    asymmetric bifurcation before it). The FE mesh's sections are
    vertical, so its bending stiffness is smaller than the theory's by
    about cos^3 of the slope (-0.24% on average) and its load per
    horizontal length larger by the top face's arc length (+0.08%): the
    FE limit lies about 0.3% below q*; tolerance 1%.
    1. Quasi-static with the certificate by LOBPCG: every step certified;
       the crown jumps once from above the theory's limit-point
       deflection to below the chord (the inverted branch), at the first
       step whose load lies above the FE limit load q_fe; q_fe is where
       lambda_min^2 (lambda_min ~ sqrt(q_fe - q) near a limit point)
       extrapolated linearly from the last two steps before the jump
       vanishes, and lies within 1% of q*; lambda_min falls with the
       load up to the jump; the inverted branch is symmetric (quarter
       points to 1e-9 m).
    2. With inertia (dt = 0.02 s, the load ramped over 5 s, then held for
       5 s): held at 0.95 q* the arch stays on its upper branch (the crown
       never deflects as far as the limit point's deflection); held at
       1.03 q* it snaps through and stays below the chord for the last 3
       s; every step certified.
--case vertex: parameters/contact_impact.prm, the disc (a 16-gon of
    circumradius r = 0.1 m) come to rest on its bottom vertex on the
    frictionless floor, certified by LOBPCG without escape at dt = 0.1 s
    and 0.05 s. Turning the disc about its centre by theta (the vertex
    sliding on the floor) lowers E_n by m g r theta^2 / 2 (the barrier
    force m g does work as the vertex rises relative to the centre) and
    costs I theta^2 / (2 dt^2) of inertia, so the rotation's Rayleigh
    quotient bounds the smallest eigenvalue of (H, M) from above:
    lambda_min <= 1/dt^2 - m g r / I, m r^2 / I = 6 / (2 + cos(2 pi / 16))
    for the polygon. At dt = 0.1 s the bound is negative: every resting
    step is flagged (one negative eigenvalue), and the balanced disc is a
    saddle of E_n (it tips over when allowed); at dt = 0.05 s it is
    positive and every resting step is a certified minimum. The rest state
    does not depend on dt, nor does mu = lambda_min - 1/dt^2 (H = K +
    M / dt^2): the two runs' mu agree to 1e-3 (LOBPCG's tolerance is 1e-4
    of lambda), and mu lies below the bound's -m g r / I by less than 5%
    (the contact's elastic compliance lets the true mode do a little
    better than a rigid turn).
"""

import math
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402
import arch_theory  # noqa: E402

E, L, H, B = 1e7, 1.0, 0.05, 0.08
P_CR = math.pi ** 2 * E * (B * H ** 3 / 12) / (4 * L ** 2)
ESCAPE = "Nonlinear solver/Minimum certificate/Escape budget"
METHOD = "Nonlinear solver/Minimum certificate/Method"


def load_of(t):
    """The scene's load: (0.96 + 0.06 t) P_cr."""
    return (0.96 + 0.06 * t) * P_CR


def lateral(probes):
    """The tip's sideways displacement at steps 1, 2, ... (as the
    statistics rows after row 0)."""
    return [math.hypot(r["ux"], r["uy"]) for r in probes if r["step"] >= 1]


def straight_column(checker, args, work):
    runs = {}
    for method in ("inertia", "eigensolver"):
        out, _ = sc.run_scene(checker, args.vbe, args.scene, work,
                              "saddle_" + method,
                              [ESCAPE + "=0", METHOD + "=" + method])
        runs[method] = (sc.statistics(out)[1:], sc.probes(out))
    inertia, probes = runs["inertia"]
    stats = runs["eigensolver"][0]
    side = max(lateral(probes))
    print("without escape: largest lateral tip displacement %.3g m" % side)
    checker.check(side < 1e-9, "the straight column moved sideways by "
                  "%.3g m" % side)
    lam = [r["smallest_eigenvalue"] for r in stats]
    loads = [load_of(r["time"]) for r in stats]
    for p, l, a, b in zip(loads, lam, inertia, stats):
        print("  P / P_cr = %.4f: lambda_min = %+.6g (LOBPCG), negative "
              "eigenvalues %d (inertia), %d (LOBPCG)"
              % (p / P_CR, l, a["negative_eigenvalues"],
                 b["negative_eigenvalues"]))
    checker.check(all(l != 0 for l in lam),
                  "a step without an eigenvalue")
    checker.check(all(x > y for x, y in zip(lam, lam[1:])),
                  "lambda_min does not fall with the load")
    crossings = [k for k in range(1, len(lam)) if lam[k - 1] > 0 >= lam[k]]
    if not checker.check(len(crossings) == 1 and lam[0] > 0,
                         "lambda_min does not cross zero once"):
        return None, stats
    for a, b, l in zip(inertia, stats, lam):
        expected = 1 if l < 0 else 0
        checker.check(a["negative_eigenvalues"] == expected and
                      b["negative_eigenvalues"] == expected,
                      "step %d: lambda %.3g, inertia %d, LOBPCG %d"
                      % (a["step"], l, a["negative_eigenvalues"],
                         b["negative_eigenvalues"]))
    k = crossings[0]
    p_fe = loads[k - 1] + (loads[k] - loads[k - 1]) * lam[k - 1] / \
        (lam[k - 1] - lam[k])
    print("FE critical load P_fe = %.6g N = %.5f P_cr (P_cr = %.6g N)"
          % (p_fe, p_fe / P_CR, P_CR))
    checker.check(abs(p_fe / P_CR - 1) < 0.01,
                  "P_fe / P_cr = %.5f" % (p_fe / P_CR))
    return p_fe, inertia


def linear_buckling(checker, args, work):
    """P_lin from `vbe buckling` (the FE linear buckling eigenproblem at the
    reference state); and the command refuses a dynamic scene in one line."""
    result = sc.run(sc.vbe_command(args.vbe, "buckling", args.scene, []),
                    work)
    sc.require_success(checker, result, "vbe buckling")
    factor = float(re.search(r"load factor ([0-9.eE+-]+)",
                             result.stdout).group(1))
    p_lin = factor * load_of(1.0)
    print("FE linear buckling load P_lin = %.6g N = %.5f P_cr"
          % (p_lin, p_lin / P_CR))
    refused = sc.run(sc.vbe_command(args.vbe, "buckling", args.scene,
                                    ["Time/Quasi-static=false"]), work)
    lines = refused.stderr.strip().splitlines()
    checker.check(refused.returncode == 2 and len(lines) == 1 and
                  "Time/Quasi-static" in lines[0],
                  "a dynamic scene is not refused in one line: exit %d, %s"
                  % (refused.returncode, refused.stderr))
    return p_lin


def euler(checker, args, work):
    p_lin = linear_buckling(checker, args, work)
    checker.check(abs(p_lin / P_CR - 1) < 0.01,
                  "P_lin / P_cr = %.5f" % (p_lin / P_CR))
    p_fe, straight = straight_column(checker, args, work)
    if p_fe is None:
        return
    checker.check(abs(p_fe / p_lin - 1) < 0.02,
                  "P_fe / P_lin = %.5f" % (p_fe / p_lin))
    print("P_fe / P_lin = %.6f" % (p_fe / p_lin))
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, "escape")
    stats = sc.statistics(out)[1:]
    side = lateral(sc.probes(out))
    loads = [load_of(r["time"]) for r in stats]
    # straight: 1e-13 m of round-off; buckled: millimetres and more
    buckled = [k for k, s in enumerate(side) if s > 1e-6 * L]
    if not checker.check(buckled, "the column never buckled"):
        return
    first = buckled[0]
    print("buckles at step %d, P / P_cr = %.4f (P_fe / P_cr = %.4f, the "
          "step before at %.4f); tip sideways %.4g m then, %.4g m at the "
          "end" % (stats[first]["step"], loads[first] / P_CR, p_fe / P_CR,
                   loads[first - 1] / P_CR, side[first], side[-1]))
    checker.check(loads[first] >= p_fe and loads[first - 1] < p_fe,
                  "buckled at %.5f P_cr, P_fe = %.5f P_cr"
                  % (loads[first] / P_CR, p_fe / P_CR))
    checker.check(all(s < 1e-9 for s in side[:first]),
                  "sideways before the critical load")
    checker.check(all(r["negative_eigenvalues"] == 0 for r in stats),
                  "a step not certified: %s" %
                  [(r["step"], r["negative_eigenvalues"]) for r in stats
                   if r["negative_eigenvalues"] != 0])
    escapes = [int(r["saddle_escapes"]) for r in stats]
    checker.check(escapes[first] >= 1 and sum(escapes) == escapes[first],
                  "escapes per step %s" % escapes)
    for r, s in zip(stats[first:], straight[first:]):
        checker.check(r["potential_final"] < s["potential_final"],
                      "step %d: buckled E %.12g not below the straight "
                      "column's %.12g" % (r["step"], r["potential_final"],
                                           s["potential_final"]))
    print("energy at the end: buckled %.10g J, straight %.10g J"
          % (stats[-1]["potential_final"], straight[-1]["potential_final"]))


def same_end(checker, ends, reference):
    """Every run of ends ends where ends[reference] does."""
    probes_ref, last = ends[reference]
    for label, (probes, row) in ends.items():
        for a, b in zip(probes_ref, probes):
            for c in ("ux", "uy", "uz"):
                checker.check(abs(a[c] - b[c]) <= 1e-6,
                              "%s probe %d %s: %.10g, %s %.10g"
                              % (label, b["probe"], c, b[c], reference, a[c]))
        checker.check(abs(row["potential_final"] - last["potential_final"])
                      <= 1e-9 * abs(last["potential_final"]),
                      "%s: E %.12g, %s %.12g"
                      % (label, row["potential_final"], reference,
                         last["potential_final"]))


def slab_runs(checker, args, work, solvers, sets=(), tag=""):
    """The shipped slab with each (solver, preconditioner): label ->
    (the last two probe rows, the last statistics row)."""
    ends = {}
    for solver, preconditioner in solvers:
        label = solver + "_" + preconditioner + tag
        out, result = sc.run_scene(
            checker, args.vbe, args.scene, work, label,
            ["Linear solver/Solver=" + solver,
             "Linear solver/Preconditioner=" + preconditioner] + list(sets))
        stats = sc.statistics(out)[1:]
        ends[label] = (sc.probes(out)[-2:], stats[-1])
        checker.check(all(r["negative_eigenvalues"] == 0 for r in stats),
                      "%s: a step not certified" % label)
        print("%s: end %s, E = %.12g, escapes %d"
              % (label, [(p["ux"], p["uy"], p["uz"]) for p in ends[label][0]],
                 stats[-1]["potential_final"],
                 sum(int(r["saddle_escapes"]) for r in stats)))
    return ends


def cooks_slab(checker, args, work):
    ends = slab_runs(checker, args, work,
                     [("auto", "amg"), ("klu", "amg"), ("mumps", "amg")])
    same_end(checker, ends, "mumps_amg")
    last = ends["mumps_amg"][1]
    meshes = os.path.join(os.path.dirname(args.scene), "..", "meshes")
    q2 = ["Discretization/Finite element degree=2",
          "Mesh/File=" + os.path.join(meshes, "cooks_membrane_slab_8.msh")]
    same_end(checker, slab_runs(checker, args, work,
                                [("mumps", "amg"), ("cg", "pmg")], q2, "_q2"),
             "mumps_amg_q2")
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, "flat",
                          ["Linear solver/Solver=mumps", ESCAPE + "=0"])
    flat = sc.statistics(out)[-1]
    uz = sc.probes(out)[-2]["uz"]
    print("without escape: u_z at the probe %.3g mm, E = %.12g, negative "
          "eigenvalues %d" % (uz, flat["potential_final"],
                              flat["negative_eigenvalues"]))
    checker.check(flat["negative_eigenvalues"] > 0,
                  "the flat state is not flagged as a saddle")
    checker.check(flat["potential_final"] > last["potential_final"],
                  "the flat state's energy is not above the minimum's")


ARCH_RISE = 6 * 0.01 / math.sqrt(12)


def arch_load(t):
    """parameters/shallow_arch.prm's quasi-static load, N/m."""
    return 4.9 + 1.1 * t


def crowns(out):
    """Crown (probe 0) vertical displacement per step from 1 on."""
    return [r["uy"] for r in sc.probes(out) if r["probe"] == 0 and
            r["step"] >= 1]


def arch_quasi_static(checker, args, work, q_star, d_star):
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, "arch",
                          [METHOD + "=eigensolver", "Output/Interval=0"])
    stats = sc.statistics(out)[1:]
    crown = crowns(out)
    loads = [arch_load(r["time"]) for r in stats]
    lam = [r["smallest_eigenvalue"] for r in stats]
    checker.check(all(r["negative_eigenvalues"] == 0 for r in stats),
                  "a step not certified")
    upper = [k for k, u in enumerate(crown) if u > -d_star]
    inverted = [k for k, u in enumerate(crown) if u < -ARCH_RISE]
    if not checker.check(upper and inverted and
                         upper == list(range(len(upper))) and
                         inverted == list(range(len(upper), len(crown))),
                         "the crown does not jump once from the upper to "
                         "the inverted branch: %s" % crown):
        return
    k = len(upper)  # the first step on the inverted branch
    for i in range(k - 3, k):
        print("  q = %.4f N/m: lambda_min = %.6g, crown %.6g m"
              % (loads[i], lam[i], crown[i]))
    checker.check(all(a > b > 0 for a, b in zip(lam[:k], lam[1:k])),
                  "lambda_min does not fall with the load before the jump")
    a, b = lam[k - 2] ** 2, lam[k - 1] ** 2
    q_fe = loads[k - 1] + (loads[k - 1] - loads[k - 2]) * b / (a - b)
    print("jump at step %d (q = %.4f N/m, the step before at %.4f); FE "
          "limit load q_fe = %.5f N/m = %.5f q* (q* = %.5f N/m)"
          % (stats[k]["step"], loads[k], loads[k - 1], q_fe, q_fe / q_star,
             q_star))
    checker.check(loads[k - 1] < q_fe <= loads[k],
                  "the jump is not at the first step above q_fe")
    checker.check(abs(q_fe / q_star - 1) < 0.01,
                  "q_fe / q* = %.5f" % (q_fe / q_star))
    quarter = [r for r in sc.probes(out) if r["step"] == stats[-1]["step"]
               and r["probe"] in (1, 2)]
    checker.check(abs(quarter[0]["uy"] - quarter[1]["uy"]) < 1e-9 and
                  abs(quarter[0]["ux"] + quarter[1]["ux"]) < 1e-9,
                  "the inverted branch is not symmetric: %s" % quarter)


def arch_dynamic(checker, args, work, q_star, d_star):
    for fraction in (0.95, 1.03):
        q = fraction * q_star
        out, _ = sc.run_scene(
            checker, args.vbe, args.scene, work, "dynamic_%g" % fraction,
            ["Time/Quasi-static=false", "Time/Time step=0.02",
             "Time/End time=10", "Output/Interval=0",
             "Loads/Traction/Traction=0; -%.10g*min(t/5, 1)" % q])
        stats = sc.statistics(out)[1:]
        crown = crowns(out)
        checker.check(all(r["negative_eigenvalues"] == 0 for r in stats),
                      "%g q*: a step not certified" % fraction)
        last = [u for r, u in zip(stats, crown) if r["time"] >= 7 - 1e-9]
        print("held at %.2f q*: crown between %.5g and %.5g m, in the last "
              "3 s between %.5g and %.5g m (limit point at %.5g, chord at "
              "%.5g)" % (fraction, min(crown), max(crown), min(last),
                         max(last), -d_star, -ARCH_RISE))
        if fraction < 1:
            checker.check(min(crown) > -d_star, "snapped below q*")
        else:
            checker.check(max(last) < -ARCH_RISE, "no snap-through above q*")


def arch(checker, args, work):
    q_star, d_star, _, _ = arch_theory.scene_arch().limit_point()
    print("shallow-arch theory: q* = %.6f N/m, crown deflection %.6f m"
          % (q_star, d_star))
    arch_quasi_static(checker, args, work, q_star, d_star)
    arch_dynamic(checker, args, work, q_star, d_star)


def vertex(checker, args, work):
    g, r, n = 9.81, 0.1, 16
    bound = g * r * 6 / (r * r * (2 + math.cos(2 * math.pi / n)))
    mu = {}
    for dt, end in ((0.1, 1.0), (0.05, 1.0)):
        out, _ = sc.run_scene(
            checker, args.vbe, args.scene, work, "dt_%g" % dt,
            ["Time/Time step=%g" % dt, "Time/End time=%g" % end,
             "Output/Interval=0", ESCAPE + "=0",
             "Nonlinear solver/Minimum certificate/Check=final",
             METHOD + "=eigensolver"])
        stats = sc.statistics(out)[1:]
        rest = [x for x in stats if x["time"] >= 0.5 - 1e-9]
        lam = [x["smallest_eigenvalue"] for x in rest]
        expected = 1 if dt > 0.07 else 0
        checker.check(all(x["negative_eigenvalues"] == expected
                          for x in rest),
                      "dt %g: negative eigenvalues at rest %s, expected %d"
                      % (dt, [x["negative_eigenvalues"] for x in rest],
                         expected))
        mu[dt] = lam[-1] - 1 / dt ** 2
        print("dt = %g s: lambda_min at rest %s; bound 1/dt^2 - m g r / I "
              "= %.6g; mu = %.6g" % (dt, ["%.5g" % x for x in lam],
                                       1 / dt ** 2 - bound, mu[dt]))
        checker.check(all(x <= 1 / dt ** 2 - bound for x in lam),
                      "dt %g: lambda_min above the rigid turn's Rayleigh "
                      "quotient" % dt)
    checker.check(sc.close(mu[0.1], mu[0.05], 1e-3, 0),
                  "mu differs between the time steps: %.6g, %.6g"
                  % (mu[0.1], mu[0.05]))
    checker.check(-1.05 * bound <= mu[0.05] <= -bound,
                  "mu = %.6g against -m g r / I = %.6g" % (mu[0.05], -bound))


def main():
    p = sc.parser(__doc__, scene=True)
    p.add_argument("--case", required=True, choices=["euler", "cooks_slab", "arch",
                                            "vertex"])
    args = sc.parse(p)
    checker, work = sc.begin("stability_" + args.case, args)
    {"euler": euler, "cooks_slab": cooks_slab,
     "arch": arch, "vertex": vertex}[args.case](checker, args, work)
    checker.finish()


if __name__ == "__main__":
    main()
