#!/usr/bin/python3
"""scene_integrators_every_type: every integrator runs every kind of shipped
scene, with every nonlinear backend.

Short runs (a few steps each) of shipped scenes, one per kind: elastic
dynamics (default.prm), rigid obstacle contact (contact_impact.prm, 2D),
friction against an obstacle (contact_friction_ramp.prm), contact between
bodies (contact_two_balls.prm), self contact under prescribed motion
(contact_rod_twist.prm), simplex elements (cooks_membrane_tri.prm) and
quasi-static scenes (cooks_membrane.prm, two_material_stretch.prm: a gmsh
mesh and two materials), each with Time / Integrator = backward_euler,
bdf2, newmark, implicit_midpoint. Checks

  * every run succeeds with every step converged;
  * min_J > 0 at every step (the end state of every scheme is feasible;
    for the midpoint the extrapolated 2 z - x_n is checked by the time
    loop, doc/integrators.md), and in the contact scenes min_distance > 0
    at every step where a contact pair is within reach;
  * a quasi-static scene has no inertia: its statistics (but wall time and
    the error estimate) are the same for every integrator, bit for bit;
  * dynamic scenes: the integrators differ (their answers are not the
    default's), so the choice is applied;
  * the backends minimize the same potential: KINSOL (line search) and ROL
    (trust region) on the default scene with each second-order integrator
    end at Newton's tip displacement within 1e-6 relative. All three stop
    at |g| <= 1e-9 |g_0| (the scene's relative test); a Hessian with
    smallest eigenvalue lambda >= M / h^2 (the inertia term dominates at
    dt = 0.01 s) turns that into |x - x*| <= |g| / lambda per step, far
    below 1e-6 of the 5 cm tip deflection over 10 steps.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

INTEGRATORS = ("backward_euler", "bdf2", "newmark", "implicit_midpoint")
# (scene, extra entries, kind)
SCENES = [
    ("default.prm", ["Time/End time=0.05"], "dynamic"),
    ("contact_impact.prm", ["Time/End time=0.6"], "contact"),
    ("contact_friction_ramp.prm", ["Time/End time=0.03"], "contact"),
    ("contact_two_balls.prm", ["Time/End time=0.1"], "contact"),
    ("contact_rod_twist.prm", ["Time/End time=0.1"], "contact"),
    ("cooks_membrane_tri.prm", ["Time/End time=0.3"], "static"),
    ("cooks_membrane.prm", ["Time/End time=0.3"], "static"),
    ("two_material_stretch.prm", ["Time/End time=0.3"], "static"),
]
IGNORED = ("wall_seconds", "error_estimate")
# Measured, not hidden (doc/integrators.md, "Where a scheme struggles"):
# the friction ramp's block starts 0.5 mm above the ramp, inside d_hat, so
# the barrier's force at t = 0 is far from the weight; Newmark's a_0 carries
# it undamped and its first step needs dt halved to ~1e-6 s (minutes of
# CPU): too slow for the suite, run by bench/integrators instead.
SKIPPED = {("contact_friction_ramp.prm", "newmark")}


def run(c, args, work, scene, name, sets):
    out = os.path.join(work, name)
    result = sc.run(sc.vbe_command(args.vbe, "run",
                                   os.path.join(args.parameters, scene),
                                   sc.output_sets(out) + sets),
                    cwd=work)
    sc.require_success(c, result, "vbe run %s (%s)" % (scene, name))
    return out


def check_scene(c, args, work, scene, sets, kind):
    stats = {}
    for integrator in INTEGRATORS:
        if (scene, integrator) in SKIPPED:
            continue
        name = "%s-%s" % (scene[:-4], integrator)
        out = run(c, args, work, scene, name,
                  sets + ["Time/Integrator=" + integrator])
        rows = sc.statistics(out)
        stats[integrator] = rows
        c.check(all(r["converged"] == 1 for r in rows[1:]),
                "%s: a step did not converge" % name)
        c.check(all(r["min_J"] > 0 for r in rows),
                "%s: min_J <= 0 at steps %r" % (name, [
                    r["step"] for r in rows if not r["min_J"] > 0]))
        if kind == "contact":
            c.check(all(r["min_distance"] != 0 for r in rows) and
                    all(r["min_distance"] > 0 or r["min_distance"] == -1
                        for r in rows),
                    "%s: min_distance <= 0 at steps %r" % (name, [
                        r["step"] for r in rows
                        if not (r["min_distance"] > 0 or r["min_distance"] == -1)]))
    first = stats[INTEGRATORS[0]]
    for integrator in INTEGRATORS[1:]:
        if integrator not in stats:
            continue
        rows = stats[integrator]
        same = len(rows) == len(first) and all(
            a[k] == b[k] for a, b in zip(first, rows) for k in a
            if k not in IGNORED)
        if kind == "static":
            c.check(same, "%s: %s differs from backward_euler in a "
                    "quasi-static scene" % (scene, integrator))
        else:
            c.check(not same, "%s: %s gives backward_euler's statistics: "
                    "the integrator was not applied" % (scene, integrator))


def tip(out):
    rows = sc.probe_rows(sc.probes(out), 0)
    return [rows[-1][k] for k in ("ux", "uy", "uz")]


def check_backends(c, args, work):
    sets = ["Time/End time=0.1", "Linear solver/Solver=klu"]
    backends = {"kinsol": ["Nonlinear solver/Backend=kinsol",
                           "Nonlinear solver/KINSOL/Strategy=linesearch"],
                "rol": ["Nonlinear solver/Backend=rol"]}
    for integrator in INTEGRATORS[1:]:
        with_integrator = sets + ["Time/Integrator=" + integrator]
        newton = tip(run(c, args, work, "default.prm",
                         "backends-newton-" + integrator, with_integrator))
        for backend, entries in backends.items():
            other = tip(run(c, args, work, "default.prm",
                            "backends-%s-%s" % (backend, integrator),
                            with_integrator + entries))
            scale = max(abs(v) for v in newton)
            difference = max(abs(a - b) for a, b in zip(newton, other))
            print("%s, %s: tip differs from Newton's by %.3g (relative)"
                  % (integrator, backend, difference / scale))
            c.check(difference <= 1e-6 * scale,
                    "%s with %s: tip %r, Newton's %r (relative difference "
                    "%.3g > 1e-6)" % (integrator, backend, other, newton,
                                      difference / scale))


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--parameters", required=True,
                        help="the folder of the shipped scenes")
    args = sc.parse(parser)
    args.parameters = os.path.abspath(args.parameters)
    c, work = sc.begin("scene_integrators_every_type", args)
    for scene, sets, kind in SCENES:
        check_scene(c, args, work, scene, sets, kind)
    check_backends(c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
