#!/usr/bin/python3
"""scene_default_short: the default scene (parameters/default.prm), shortened.

Runs the default 3D Neo-Hookean cantilever for End time = 0.3 s (30 steps of
dt = 0.01) with an iteration log and checks

  * exit 0, every step converged without retries in a few Newton iterations;
  * the energies that statistics.csv reports are consistent with each other
    and with the variational structure of backward Euler:
      - potential_final <= potential_start + tol and
        potential_final <= potential_predictor + tol (the minimizer started
        at the predictor and never went up by more than round-off),
      - potential_start[n] = total_energy[n-1] (E_n(x_n) is kinetic + elastic
        + gravitational energy of state n: the inertia term at x_n is
        1/(2 dt^2) |dt v_n|_M^2 = 1/2 v_n^T M v_n),
      - potential_final - elastic - gravitational (the inertia term at
        x_{n+1}) >= -tol,
      - the first step, where gravity acts on the bar at rest, decreases E_1
        by far more than tol;
  * the iteration log agrees with statistics.csv, the energy never rises
    within a step by more than round-off, and Newton converges
    quadratically;
  * the tip sags: u_z < 0 and |u_z| grows every step (0.3 s is well within
    the first half swing, whose period is ~1.4 s);
  * solution.pvd names the VTU of every 5th step (Output/Interval = 5), each
    exists, and the parameters.prm copy validates.

Tolerances. vbe writes numbers with 12 significant digits, so a value read
back carries a relative error <= 5e-13. In exact arithmetic every accepted
Newton/line-search step lowers E; in floating point E carries the round-off
of its sum, whose terms (and, inside psi, mu/2 (tr C - 3) and mu ln J)
cancel: relative ~eps/strain^2. The line search of newton.cc accepts a
full Newton step that halves |g| if E changed by less than an estimate of
its round-off (a band derived from the size of E's pieces); that band is
what the code permits, not what E may actually do. In this scene
the strains are 1e-2..1e-1, so the round-off of E is ~1e-13 S (measured:
the largest rise of E within a step is 9e-13 S, at the CSV resolution);
an allowance of 1e-10 S per iteration is three orders above it, and a
larger rise is a real increase of E, not round-off:

    tol_n = (newton_iterations_n + 1) * 1e-10 * S_n,

with S_n the largest magnitude among the energies reported for step n
(the +1 covers the CSV rounding). The identity potential_start[n] =
total_energy[n-1] is exact in exact arithmetic; it holds to the round-off
of the sums, 1e-10 * S_n.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

END_TIME = 0.3
TIME_STEP = 0.01          # of default.prm; checked against the output
INTERVAL = 5              # of default.prm
MAX_NEWTON = 8            # measured: 3-4 iterations per step
LINE_SEARCH_NOISE = 1e-10  # allowed round-off of E per iteration, x S
# Quadratic convergence, measured in units of g_0 so that it is independent
# of the load: q_k = (g_{k+1}/g_0) / (g_k/g_0)^2, over every pair of
# iterates above the noise floor FLOOR * g_0 (the last iterate sits at the
# round-off floor of the gradient, ~1e-11 N ~ 1e-12 g_0, where no rate can
# be seen; the convergence test stops at 1e-9 g_0). Measured: q <= ~2 (from
# 1 -> 3e-2 -> 1e-7 -> 1e-12 g_0 in a typical step). A method converging
# linearly at rate c has q_k = c g_0 / g_k, which exceeds QUADRATIC_BOUND =
# 100 once g_k < c g_0 / 100, well above the floor for any c >~ 1e-5: the
# bound tells the two apart with a margin of ~50 over the measured q.
FLOOR = 1e-9
QUADRATIC_BOUND = 100.0
# The last step into convergence: measured <= 2.3e-4.
LAST_RATIO = 1e-2


def main():
    args = sc.parse(sc.parser(__doc__, scene=True))  # parameters/default.prm
    c, work = sc.begin("scene_default_short", args)
    out = os.path.join(work, "output")
    result = sc.run(sc.vbe_command(args.vbe, "run", args.scene, [
        "Time/End time=%g" % END_TIME] + sc.output_sets(out, interval=None) + [
        "Nonlinear solver/Iteration log=iterations.csv"]), cwd=work)
    sc.require_success(c, result, "vbe run (default scene, 0.3 s)")
    # Quiet: the one line saying where the output went, nothing else.
    expected = "vbe: output in %s/ (open solution.pvd in ParaView)" % out
    c.check(result.stdout.strip() == expected,
            "Quiet = true: expected only %r on stdout, got:\n%s"
            % (expected, result.stdout[-2000:]))

    for name in ("statistics.csv", "probes.csv", "iterations.csv",
                 "parameters.prm", "timings.txt", "solution.pvd"):
        path = os.path.join(out, name)
        if not os.path.isfile(path):
            c.fatal("output file %s does not exist" % path)

    stats = sc.statistics(out)
    n_steps = int(round(END_TIME / TIME_STEP))
    steps = [int(r["step"]) for r in stats]
    if steps != list(range(n_steps + 1)):
        c.fatal("statistics.csv has steps %s, expected 0..%d" % (steps, n_steps))

    # --- time stepping ---------------------------------------------------
    for r in stats[1:]:
        n = int(r["step"])
        c.check(sc.close(r["time"], n * TIME_STEP, 1e-11, 1e-12),
                "step %d: time = %r, expected %r" % (n, r["time"], n * TIME_STEP))
        c.check(sc.close(r["dt"], TIME_STEP, 1e-11, 0),
                "step %d: dt = %r, expected %r" % (n, r["dt"], TIME_STEP))
        c.check(r["converged"] == 1, "step %d: converged = %r" % (n, r["converged"]))
        c.check(r["retries"] == 0, "step %d: retries = %r, expected 0 at dt = %g"
                % (n, r["retries"], TIME_STEP))
        c.check(1 <= r["newton_iterations"] <= MAX_NEWTON,
                "step %d: newton_iterations = %r, expected 1..%d"
                % (n, r["newton_iterations"], MAX_NEWTON))
        c.check(r["min_J"] > 0, "step %d: min_J = %r <= 0" % (n, r["min_J"]))
    row0 = stats[0]
    for key in ("elastic_energy", "kinetic_energy", "gravitational_energy",
                "total_energy"):
        c.check(row0[key] == 0.0,
                "step 0: %s = %r, expected 0 (the bar starts at rest, "
                "undeformed)" % (key, row0[key]))

    # --- energies of each step ---------------------------------------------
    energy_keys = ("elastic_energy", "kinetic_energy", "gravitational_energy",
                   "total_energy", "potential_start", "potential_predictor",
                   "potential_final")
    scales = {}
    for prev, r in zip(stats, stats[1:]):
        n = int(r["step"])
        for key in energy_keys:
            c.check(sc.is_number(r[key]), "step %d: %s = %r is not a finite "
                    "number" % (n, key, r[key]))
        inertia = (r["potential_final"] - r["elastic_energy"]
                   - r["gravitational_energy"])
        scale = max([abs(r[k]) for k in energy_keys] +
                    [abs(prev["total_energy"]), abs(inertia), 1e-300])
        scales[n] = scale
        tol = (r["newton_iterations"] + 1) * LINE_SEARCH_NOISE * scale
        ps, pp, pf = (r["potential_start"], r["potential_predictor"],
                      r["potential_final"])
        c.check(pf <= ps + tol,
                "step %d: potential_final %.12g > potential_start %.12g + tol "
                "%.3g" % (n, pf, ps, tol))
        c.check(pf <= pp + tol,
                "step %d: potential_final %.12g > potential_predictor %.12g + "
                "tol %.3g" % (n, pf, pp, tol))
        c.check(abs(ps - prev["total_energy"]) <= LINE_SEARCH_NOISE * scale,
                "step %d: potential_start %.12g != total_energy of step %d "
                "%.12g (|diff| %.3g > %.3g)" % (n, ps, n - 1,
                                                prev["total_energy"],
                                                abs(ps - prev["total_energy"]),
                                                LINE_SEARCH_NOISE * scale))
        c.check(inertia >= -tol,
                "step %d: inertia term at x_{n+1} = potential_final - elastic "
                "- gravitational = %.6g < 0" % (n, inertia))
        total = (r["elastic_energy"] + r["kinetic_energy"]
                 + r["gravitational_energy"])
        c.check(abs(total - r["total_energy"]) <= LINE_SEARCH_NOISE * scale,
                "step %d: total_energy %.12g != elastic + kinetic + "
                "gravitational = %.12g" % (n, r["total_energy"], total))
    first = stats[1]
    decrease = first["potential_start"] - first["potential_final"]
    tol1 = (first["newton_iterations"] + 1) * LINE_SEARCH_NOISE * scales[1]
    c.check(decrease > 1e3 * tol1,
            "step 1: the minimization did not lower E_1 noticeably: "
            "potential_start %.12g, potential_final %.12g (decrease %.3g, "
            "expected > %.3g)" % (first["potential_start"],
                                 first["potential_final"], decrease, 1e3 * tol1))

    # --- iteration log -----------------------------------------------------
    log = sc.read_csv(os.path.join(out, "iterations.csv"))
    by_step = {}
    for row in log:
        by_step.setdefault(int(row["step"]), []).append(row)
    c.check(sorted(by_step) == list(range(1, n_steps + 1)),
            "iterations.csv has steps %s, expected 1..%d"
            % (sorted(by_step), n_steps))
    worst_q, worst_q_where = 0.0, None
    worst_last, worst_last_where = 0.0, None
    for n in sorted(by_step):
        if n > n_steps:
            continue
        r = stats[n]
        rows = [x for x in by_step[n] if x["attempt"] == r["retries"]]
        its = [int(x["iteration"]) for x in rows]
        if not c.check(its == list(range(int(r["newton_iterations"]) + 1)),
                       "step %d: iteration log has iterations %s, expected "
                       "0..%d" % (n, its, int(r["newton_iterations"]))):
            continue
        g = [x["gradient_norm"] for x in rows]
        e = [x["energy"] for x in rows]
        c.check(sc.close(e[0], r["potential_predictor"], 1e-11, 0),
                "step %d: energy of iteration 0 %.12g != potential_predictor "
                "%.12g (the initial guess is the predictor)"
                % (n, e[0], r["potential_predictor"]))
        c.check(sc.close(e[-1], r["potential_final"], 1e-11, 0),
                "step %d: energy of the last iteration %.12g != "
                "potential_final %.12g" % (n, e[-1], r["potential_final"]))
        c.check(sc.close(g[-1], r["gradient_norm"], 1e-11, 0),
                "step %d: gradient norm of the last iteration %.12g != "
                "gradient_norm %.12g" % (n, g[-1], r["gradient_norm"]))
        c.check(g[-1] <= 1e-9 * g[0] * (1 + 1e-11),
                "step %d: last gradient norm %.3g > 1e-9 * g_0 = %.3g "
                "(relative_gradient test, Tolerance = 1e-9)"
                % (n, g[-1], 1e-9 * g[0]))
        noise = LINE_SEARCH_NOISE * scales[n]
        for k in range(len(e) - 1):
            c.check(e[k + 1] <= e[k] + noise,
                    "step %d, iteration %d: energy rose from %.12g to %.12g "
                    "(more than the line-search noise %.3g)"
                    % (n, k + 1, e[k], e[k + 1], noise))
        for k in range(len(g) - 1):
            if g[k + 1] > FLOOR * g[0]:
                q = (g[k + 1] / g[0]) / (g[k] / g[0]) ** 2
                if q > worst_q:
                    worst_q, worst_q_where = q, (n, k)
                c.check(q <= QUADRATIC_BOUND,
                        "step %d, iterations %d -> %d: not quadratic: "
                        "g_k/g_0 = %.3g, g_k+1/g_0 = %.3g, (g_k+1/g_0) / "
                        "(g_k/g_0)^2 = %.3g > %g" % (n, k, k + 1, g[k] / g[0],
                                                    g[k + 1] / g[0], q,
                                                    QUADRATIC_BOUND))
        if len(g) >= 2:
            last = g[-1] / g[-2]
            if last > worst_last:
                worst_last, worst_last_where = last, n
            c.check(last < LAST_RATIO,
                    "step %d: last gradient ratio g_k+1/g_k = %.3g >= %g "
                    "(Newton did not accelerate: g = %s)"
                    % (n, last, LAST_RATIO, ", ".join("%.3g" % x for x in g)))
    print("measured: max (g_k+1/g_0)/(g_k/g_0)^2 = %.3g at (step, k) = %s; "
          "max last ratio g_k+1/g_k = %.3g at step %s"
          % (worst_q, worst_q_where, worst_last, worst_last_where))

    # --- probes ----------------------------------------------------------
    probes = sc.probes(out)
    tip, mid = sc.probe_rows(probes, 0), sc.probe_rows(probes, 1)
    c.check([int(p["step"]) for p in tip] == list(range(n_steps + 1)) and
            [int(p["step"]) for p in mid] == list(range(n_steps + 1)),
            "probes.csv does not have one row per step and probe")
    c.check(all(tip[0][k] == 0 and mid[0][k] == 0 for k in ("ux", "uy", "uz")),
            "probes at step 0 are not at rest: %s, %s" % (tip[0], mid[0]))
    for a, b in zip(tip, tip[1:]):
        c.check(b["uz"] < 0 and b["uz"] < a["uz"],
                "step %d: tip u_z = %.6g, step %d: %.6g; expected negative and "
                "growing in magnitude" % (a["step"], a["uz"], b["step"], b["uz"]))
    for m in mid[1:]:
        c.check(m["uz"] < 0, "step %d: mid-span u_z = %.6g, expected < 0"
                % (m["step"], m["uz"]))
    print("tip u_z at t = %g: %.6g m" % (END_TIME, tip[-1]["uz"]))

    # --- files -----------------------------------------------------------
    frames = list(range(0, n_steps + 1, INTERVAL))
    if frames[-1] != n_steps:
        frames.append(n_steps)
    sc.check_pvd(c, out, frames)
    copy = os.path.join(out, "parameters.prm")
    validate = sc.run([args.vbe, "validate", copy], cwd=work)
    c.check(validate.returncode == 0,
            "vbe validate on the parameters.prm copy exited %d: %s"
            % (validate.returncode, validate.stderr.strip()))
    with open(copy) as f:
        text = f.read()
    c.check("0.3" in text and "iterations.csv" in text,
            "parameters.prm does not record the --set overrides:\n" + text[:2000])
    c.finish()


if __name__ == "__main__":
    main()
