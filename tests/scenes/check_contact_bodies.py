#!/usr/bin/python3
"""contact_bodies_*: contact between bodies on whole scenes (issue 24).

--case two_balls: parameters/contact_two_balls.prm (the left ball flies
    at 2 m/s into the right one at rest, no gravity). Nothing acts from
    outside, so at every step the total momentum M v stays the initial
    m v in x to 1e-6 of it and 0 in y and z (contact forces are internal;
    the solver's tolerance 1e-8 is far below); the total energy (barrier
    included) never rises by more than 1e-6 of its scale (backward Euler
    only takes energy out); the balls touch (a step with a pair within
    d_hat) and part (no pair within d_hat at the end, the right ball
    faster than the left); every step's surface distance is positive, and
    CGAL (tests/tools/check_surface_intersections, independent of vbe's
    distance code) finds no intersection in any written surface. The
    oracle itself must see one: the last surface with the left ball moved
    0.05 m into the right one is reported intersecting.
--case two_balls_np2: the same scene on 2 ranks (pairs across ranks):
    the same probe displacements along the collision and momentum at the
    end as on one rank (the sideways drift, 4e-4 m, is a symmetry that
    round-off breaks differently on 2 ranks: not compared),
    to 1e-5 of the motion (Newton stops at a relative gradient of 1e-8;
    the iterates on 2 ranks differ by round-off, measured 5e-6).
"""

import glob
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402


def surfaces_clean(checker, tool, out, work):
    files = sorted(glob.glob(os.path.join(out, "contact_surface-*.vtp")))
    checker.check(len(files) > 1, "no contact surfaces written in " + out)
    result = sc.run([tool] + files, work, echo=False)
    checker.check(result.returncode == 0,
                  "CGAL finds intersections:\n" + result.stdout[-2000:])
    return files


def moved_into_each_other(path, target, shift):
    """A copy of the surface file with the left body (body 0) moved by
    shift in x: the input the oracle must call intersecting."""
    text = open(path).read()
    body = re.search(r'Name="body"[^>]*>(.*?)</DataArray>', text, re.S)
    points = re.search(r'<Points>\s*<DataArray[^>]*>(.*?)</DataArray>', text,
                       re.S)
    ids = [int(b) for b in body.group(1).split()]
    xyz = [float(v) for v in points.group(1).split()]
    lines = []
    for k, b in enumerate(ids):
        x, y, z = xyz[3 * k:3 * k + 3]
        lines.append("%.17g %.17g %.17g" % (x + (shift if b == 0 else 0), y,
                                            z))
    moved = text[:points.start(1)] + "\n" + "\n".join(lines) + "\n" + \
        text[points.end(1):]
    with open(target, "w") as f:
        f.write(moved)
    return target


def two_balls(checker, args, work):
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, "np1")
    rows = sc.statistics(out)
    p0 = rows[0]["momentum_x"]
    checker.check(p0 > 1, "initial momentum %g, expected m v ~ 3" % p0)
    for r in rows:
        checker.check(abs(r["momentum_x"] - p0) <= 1e-6 * p0,
                      "step %d: momentum_x %.12g, initial %.12g"
                      % (r["step"], r["momentum_x"], p0))
        checker.check(abs(r["momentum_y"]) + abs(r["momentum_z"]) <= 1e-6 * p0,
                      "step %d: sideways momentum" % r["step"])
    scale = sc.energy_scale(rows)
    rises = sc.energy_rises(rows, 1e-6 * scale)
    checker.check(not rises, "total energy rises: %s" % rises)
    touching = [r for r in rows if r["min_distance"] >= 0]
    checker.check(touching, "the balls never came within d_hat")
    checker.check(all(r["min_distance"] > 0 for r in touching),
                  "a step with zero distance between the balls")
    checker.check(rows[-1]["min_distance"] < 0,
                  "the balls are still in contact at the end")
    probes = sc.probes(out)
    left, right = sc.probe_rows(probes, 0), sc.probe_rows(probes, 1)
    dt = rows[-1]["time"] - rows[-2]["time"]
    v_left = (left[-1]["ux"] - left[-2]["ux"]) / dt
    v_right = (right[-1]["ux"] - right[-2]["ux"]) / dt
    checker.check(v_right > v_left > -0.5,
                  "after the collision v_left = %g, v_right = %g m/s"
                  % (v_left, v_right))
    files = surfaces_clean(checker, args.surface_check, out, work)
    # Centres 0.08 m apart: the 24-faced balls (0.058 m from centre to
    # face) overlap by 0.036 m.
    centres = 0.26 + right[-1]["ux"] - left[-1]["ux"]
    moved = moved_into_each_other(files[-1], os.path.join(work, "moved.vtp"),
                                  centres - 0.08)
    result = sc.run([args.surface_check, moved], work, echo=False)
    checker.check(result.returncode == 1,
                  "the oracle does not see balls moved into each other:\n"
                  + result.stdout)
    return out


def two_balls_np2(checker, args, work):
    one, _ = sc.run_scene(checker, args.vbe, args.scene, work, "np1")
    two, _ = sc.run_scene(checker, args.vbe, args.scene, work, "np2",
                          ranks=2, mpiexec=args.mpiexec)
    a, b = sc.probes(one), sc.probes(two)
    checker.check(len(a) == len(b), "different numbers of probe rows")
    motion = max(abs(r["ux"]) for r in a)
    for ra, rb in zip(a[-2:], b[-2:]):
        for c in ("ux",):  # sideways: a symmetry broken by round-off
            checker.check(abs(ra[c] - rb[c]) <= 1e-5 * motion,
                          "probe %d %s: %g on 1 rank, %g on 2" %
                          (ra["probe"], c, ra[c], rb[c]))
    sa, sb = sc.statistics(one), sc.statistics(two)
    checker.check(abs(sa[-1]["momentum_x"] - sb[-1]["momentum_x"])
                  <= 1e-6 * abs(sa[0]["momentum_x"]), "momentum differs")
    surfaces_clean(checker, args.surface_check, two, work)


def main():
    p = sc.parser(__doc__, scene=True)
    p.add_argument("--case", required=True,
                   choices=["two_balls", "two_balls_np2"])
    p.add_argument("--surface-check", required=True)
    p.add_argument("--mpiexec", default="mpirun")
    args = sc.parse(p)
    args.surface_check = os.path.abspath(args.surface_check)
    checker, work = sc.begin("contact_bodies_" + args.case, args)
    {"two_balls": two_balls, "two_balls_np2": two_balls_np2}[args.case](
        checker, args, work)
    checker.finish()


if __name__ == "__main__":
    main()
