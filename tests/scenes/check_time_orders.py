#!/usr/bin/python3
"""scene_time_orders / scene_adaptive_steps: each integrator's order in dt,
and error-controlled adaptive steps (time_order.prm).

Scene: a 2D Neo-Hookean cantilever (tip deflection ~ 0.12 m, geometrically
nonlinear) under a body force ramped in smoothly, so that the motion is
smooth in time and the asymptotic orders show from dt = 0.02 s on.

--mode orders: every integrator at dt = 0.02, 0.01, 0.005 s against one
reference (implicit midpoint at dt = 0.0003125 s, 16x below the finest; its
own error is ~1e-7 m, below 1% of every measured error). Error: the largest
tip displacement error over the run (the times all runs share). The
fitted slope of log error against log dt must be the method's order: 1 for
backward Euler, 2 for bdf2, newmark and implicit_midpoint, within 0.15
(measured: 1.03; 1.90, 2.04, 2.00: BDF2 is the least asymptotic at dt =
0.02 s, its started-by-BE first step and larger error constant, 2/9 against
1/12).

--mode adaptive: every integrator with Time / Adaptive at error tolerances
1e-4 and 1e-6 m, first dt 0.1 s, frames every 0.05 s. Checks
  * a step is rejected and redone: the log names at least one attempt whose
    estimate was above the tolerance, and the step then accepted is shorter
    and its estimate within the tolerance;
  * every accepted step's estimate is within the tolerance;
  * steps end exactly on the output times and the end time (frames at
    0, 0.05, ..., 0.4 to 1e-12);
  * the tolerance controls the measured error: 100x tighter tolerance
    lowers the largest tip error at least 5x. With the local error ~ dt^k
    held at tol, dt ~ tol^(1/k) and the global error ~ dt^p falls as
    tol^(p/k): 100^(1/2) = 10 for backward Euler, 100^(2/3) = 21.5 for the
    others (measured: 7.0, 7.2, 24, 16; BDF2's coarse run is its most
    pre-asymptotic). The estimate bounds the local error of x only, not the
    velocity's, which the motion carries into x later: it sets the error's
    scale, not a bound on the global error (measured global / (N tol): 0.7
    to 1.3 at 1e-6).
"""

import math
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

INTEGRATORS = {"backward_euler": 1, "bdf2": 2, "newmark": 2,
               "implicit_midpoint": 2}
TIME_STEPS = [0.02, 0.01, 0.005]
REFERENCE_STEP = 0.0003125
END_TIME = 0.4
FRAME_INTERVAL = 0.05
TOLERANCES = [1e-4, 1e-6]


def run(c, args, work, name, sets, quiet=True):
    out = os.path.join(work, name)
    result = sc.run(sc.vbe_command(args.vbe, "run", args.scene,
                                   ["Output/Directory=" + out,
                                    "Output/Quiet=%s" % str(quiet).lower()]
                                   + sets), cwd=work)
    sc.require_success(c, result, "vbe run " + name)
    return out, result.stdout


def tip_history(out):
    """[(time, (ux, uy))] of the tip probe, in step order."""
    return [(r["time"], (r["ux"], r["uy"]))
            for r in sc.probe_rows(sc.probes(out), 0)]


def interpolate(history, t):
    """The reference at t, linear between its steps (its interpolation
    error, dt_ref^2 |a| / 8 ~ 1e-8 m, is far below every error measured)."""
    times = [s for s, _ in history]
    lo, hi = 0, len(times) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if times[mid] <= t else (lo, mid)
    (t0, u0), (t1, u1) = history[lo], history[hi]
    w = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
    return tuple(a + w * (b - a) for a, b in zip(u0, u1))


def largest_error(history, reference):
    return max(math.dist(u, interpolate(reference, t)) for t, u in history)


def fitted_slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return (sum((a - mx) * (b - my) for a, b in zip(lx, ly))
            / sum((a - mx) ** 2 for a in lx))


def reference(c, args, work):
    out, _ = run(c, args, work, "reference",
                 ["Time/Integrator=implicit_midpoint",
                  "Time/Time step=%g" % REFERENCE_STEP])
    return tip_history(out)


def check_orders(c, args, work):
    ref = reference(c, args, work)
    for integrator, order in INTEGRATORS.items():
        errors = []
        for dt in TIME_STEPS:
            out, _ = run(c, args, work, "%s-%g" % (integrator, dt),
                         ["Time/Integrator=" + integrator,
                          "Time/Time step=%g" % dt])
            errors.append(largest_error(tip_history(out), ref))
        slope = fitted_slope(TIME_STEPS, errors)
        print("%s: errors %s, fitted order %.3f"
              % (integrator, ", ".join("%.3e" % e for e in errors), slope))
        c.check(abs(slope - order) <= 0.15,
                "%s: fitted order in dt %.3f, expected %d within 0.15 "
                "(errors %r at dt %r)" % (integrator, slope, order, errors,
                                          TIME_STEPS))


REJECTED = re.compile(r"retry: dt = ([0-9.e+-]+): local error estimate "
                      r"([0-9.e+-]+) m above the tolerance")


def check_adaptive_run(c, integrator, tol, out, log, ref):
    stats = sc.statistics(out)
    steps = stats[1:]
    name = "%s, tol %g" % (integrator, tol)
    c.check(all(r["error_estimate"] <= tol for r in steps),
            "%s: accepted estimates above the tolerance at steps %r" %
            (name, [int(r["step"]) for r in steps if r["error_estimate"] > tol]))
    rejected = REJECTED.findall(log)
    c.check(len(rejected) == sum(int(r["rejections"]) for r in steps) and
            rejected, "%s: %d rejections logged, statistics count %d (at "
            "least one expected with a first dt of 0.1 s)"
            % (name, len(rejected), sum(int(r["rejections"]) for r in steps)))
    for r in steps:
        if r["rejections"] > 0:
            tried = float(rejected.pop(0)[0])
            for _ in range(int(r["rejections"]) - 1):
                tried = float(rejected.pop(0)[0])
            c.check(r["dt"] < tried, "%s: step %d accepted with dt %g after "
                    "a rejection at dt %g" % (name, r["step"], r["dt"], tried))
    frames = [float(t) for t in re.findall(
        r'timestep="([^"]+)"', open(os.path.join(out, "solution.pvd")).read())]
    wanted = [k * FRAME_INTERVAL for k in range(int(END_TIME / FRAME_INTERVAL) + 1)]
    c.check(len(frames) == len(wanted) and
            all(abs(a - b) <= 1e-12 for a, b in zip(frames, wanted)),
            "%s: frames at %r, expected the multiples of %g" %
            (name, frames, FRAME_INTERVAL))
    c.check(abs(stats[-1]["time"] - END_TIME) <= 1e-12,
            "%s: ended at t = %r" % (name, stats[-1]["time"]))
    error = largest_error(tip_history(out), ref)
    print("%s: %d steps, %d rejected, tip error %.3e"
          % (name, len(steps), sum(int(r["rejections"]) for r in steps), error))
    return error


def check_adaptive(c, args, work):
    ref = reference(c, args, work)
    for integrator in INTEGRATORS:
        errors = []
        for tol in TOLERANCES:
            out, log = run(c, args, work, "adaptive-%s-%g" % (integrator, tol),
                           ["Time/Integrator=" + integrator,
                            "Time/Time step=0.1", "Time/Adaptive=true",
                            "Time/Error tolerance=%g" % tol,
                            "Output/Time interval=%g" % FRAME_INTERVAL],
                           quiet=False)
            errors.append(check_adaptive_run(c, integrator, tol, out, log, ref))
        c.check(errors[1] < errors[0] / 5, "%s: tolerance %g gives error %.3e, "
                "%g gives %.3e: less than 5x smaller" %
                (integrator, TOLERANCES[0], errors[0], TOLERANCES[1], errors[1]))


def main():
    parser = sc.parser(__doc__, scene=True)
    parser.add_argument("--mode", choices=["orders", "adaptive"], required=True)
    args = sc.parse(parser)
    c, work = sc.begin("scene_time_" + args.mode, args)
    (check_orders if args.mode == "orders" else check_adaptive)(c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
