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
--case two_balls_np2, two_balls_np3 (block_stack_np2, stiff_ball_np2,
    mat_twist_np2, mat_twist_np3, rod_twist_np2 likewise, with those
    scenes; the twisted ones buckle from their scenes' seed velocity, so
    round-off does not pick the branch): the same scene on 2 (3,
    oversubscribed) ranks, with pairs across ranks: the same Newton iterations in every
    step (one more or less where the last iterate lands at the tolerance), and the same probe displacements (all components, every step)
    and momentum as on one rank, to 1e-6 of the motion (Newton stops at a
    relative gradient of 1e-8; the iterates on several ranks differ by
    round-off only, measured 1e-14 m); CGAL clean on the surfaces.
--case two_balls_backends: the same scene with KINSOL and with ROL, which
    never ask for a feasible step (their evaluations are feasible only on
    free paths): each keeps momentum to 1e-6, positive distances, CGAL
    clean surfaces, and ends at Newton's probes to 1e-6 of the motion
    (all three stop at a relative gradient of 1e-8; measured 1e-12 m).
--case mat_twist, rod_twist: parameters/contact_mat_twist.prm and
    contact_rod_twist.prm (ends turned by prescribed displacements, self
    contact; the ctests shorten them with --set). The body touches itself:
    a step with a pair within d_hat (1e-3 of the reference diagonal, from
    contact_surface-00000.vtp), and the last step still in contact (the
    twist only grows), with barrier energy wherever a pair is within d_hat;
    every step's distance is positive; in the last frame the closest
    vertex-triangle pair lies farther apart in the reference than the body
    is thick (a fold, not the two sides of the mat); CGAL finds no
    intersection in any
    written surface (within the body: does_self_intersect on its one
    surface), and does find one in the reference surface folded through
    itself at its middle (170 degrees about the y axis: the crease lies
    inside the body). Energy: the turning ends do work that statistics.csv
    does not measure, so the total energy may rise; what is asserted is the
    minimizer's own guarantee, which needs no convexity: each step ends
    with E_n no higher than at its initial guess (iteration 0 of the
    iteration log, which must be the predictor or, where the predictor's
    path is not free, x_n with the new boundary values), to 1e-10 of the
    energies per iteration (the round-off bound of check_default_short.py);
    the energy history (largest rise and fall) is printed.
--case block_stack: parameters/contact_block_stack.prm (three blocks
    falling 1 mm onto each other and onto the floor). For a free body b
    backward Euler is, summed over b's dofs in direction k (the elastic
    forces of a body sum to zero),
        (p_b(n) - p_b(n-1)) / dt = F_b + F_obstacle,b - m_b g e_z + r_b,
    p_b its momentum and F_b the contact resultant from body_forces.csv,
    r_b the sum of Newton's final gradient over the body's dofs, bounded
    by Cauchy-Schwarz: |r_b| <= sqrt(N) |grad E_n| (statistics.csv's
    gradient_norm, N = n_dofs / dim nodes, at least the body's). Checked
    at every step for every body (with 1e-10 of the weights for
    round-off), with m_b = density x volume from the scene's corners.
    At the end each interface carries the weight above it: the surface
    resultant on the top block is +m3 g, on the bottom one -(m2 + m3) g,
    the floor's on the bottom one (m1 + m2 + m3) g, each to the tolerance
    sum over the bodies above of |p_z(N) - p_z(N-1)| / dt + sqrt(N)
    |grad| (their remaining vertical accelerations and the solver's
    residual: the identity above with Newton's third law between the
    bodies), which must itself be below 1e-5 of the weight (at rest).
    The barrier's error is in position, not force: it carries the weight
    at a gap below d_hat (min_distance, printed). Also: the surface forces sum to zero over
    the bodies (the barrier is invariant under translation; 1e-9 of the
    largest), no obstacle force on the upper blocks, min_distance > 0 at
    every step, CGAL finds no intersection in any step's surface (and
    finds the top block moved 1 cm into the middle one), and the total
    energy never rises by more than 1e-6 of its scale.
--case stiff_ball: parameters/contact_stiff_ball.prm (a ball of E = 1e8
    Pa dropped on a plate of 1e5 Pa clamped below). The same identity for
    the free ball (the plate's balance has the clamp's reaction), its mass
    density x the volume of the flat-refined hyper_ball, a cube of side
    2 r / sqrt(3); at the end the contact resultant on the ball is +m g
    to the same kind of tolerance, and the plate gets the opposite (1e-9
    of the weight); contact made, never a zero distance; CGAL clean on
    every step's surface; the total energy never rising by more than 1e-6
    of its scale.
--case friction_ramp: parameters/contact_friction_ramp.prm (Q2: a
    soft block sliding down a clamped deformable ramp at 25 degrees with
    friction mu = 0.3 between the bodies). The block's momentum balance of
    block_stack with the friction column (body_forces.csv friction_f*) at
    every step; positive distances; friction on the ramp minus the
    block's (1e-9 of the weight: Newton's third law, pair by pair); after
    it has bounced off the barrier and settled (SETTLE_STEPS), the
    friction's magnitude is mu times the lagged normal force (the
    barrier's resultant of the step before, whose x_n the friction takes
    its normals from) to 1e-3 (sliding far faster than eps_v, f0' = 1;
    what is left is the tilt of the pairs' normals on the sagging ramp,
    second order), and its mean acceleration along the slope is Coulomb's
    g (sin 25 - mu cos 25) to ACCELERATION_TOLERANCE (the barrier's own
    force along the slope, the block's front ploughing the ramp's sag, is
    1e-3 of m a: printed); CGAL clean. friction_ramp_np2: on 2 ranks, as
    two_balls_np2.
"""

import glob
import math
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


def same_on_ranks(checker, args, work, ranks):
    one, _ = sc.run_scene(checker, args.vbe, args.scene, work, "np1",
                          sets=args.set)
    many, _ = sc.run_scene(checker, args.vbe, args.scene, work,
                           "np%d" % ranks, sets=args.set, ranks=ranks,
                           mpiexec=args.mpiexec)
    sa, sb = sc.statistics(one), sc.statistics(many)
    # A step whose last iterate lands at the tolerance may stop one
    # iteration later on other ranks (round-off in |g|).
    checker.check(len(sa) == len(sb) and
                  all(abs(x["newton_iterations"] - y["newton_iterations"]) <= 1
                      for x, y in zip(sa, sb)),
                  "Newton iterations per step differ by more than one on %d "
                  "ranks" % ranks)
    a, b = sc.probes(one), sc.probes(many)
    checker.check(len(a) == len(b), "different numbers of probe rows")
    motion = max(abs(r["ux"]) for r in a)
    for ra, rb in zip(a, b):
        for c in ("ux", "uy", "uz"):
            checker.check(abs(ra[c] - rb[c]) <= 1e-6 * motion,
                          "step %d probe %d %s: %.12g on 1 rank, %.12g on %d"
                          % (ra["step"], ra["probe"], c, ra[c], rb[c], ranks))
    p0 = max(max(abs(r[c]) for r in sa)
             for c in ("momentum_x", "momentum_y", "momentum_z"))
    for c in ("momentum_x", "momentum_y", "momentum_z"):
        checker.check(abs(sa[-1][c] - sb[-1][c]) <= 1e-6 * p0,
                      "%s differs on %d ranks" % (c, ranks))
    surfaces_clean(checker, args.surface_check, many, work)


def reference_diagonal(path):
    """The diagonal of the bounding box of a surface file's points (at
    step 0: the reference body): d_hat = 1e-3 of it (Contact/Barrier
    distance = 0, as in IPC)."""
    xyz = surface_points(open(path).read())[1]
    lo = [min(xyz[d::3]) for d in range(3)]
    hi = [max(xyz[d::3]) for d in range(3)]
    return sum((h - l) ** 2 for l, h in zip(lo, hi)) ** 0.5


def surface_points(text):
    points = re.search(r'<Points>\s*<DataArray[^>]*>(.*?)</DataArray>', text,
                       re.S)
    return points, [float(v) for v in points.group(1).split()]


def folded_through(path, target):
    """A copy of the reference surface file @p path (step 0) whose vertices
    with x beyond the middle are turned by 170 degrees about the line along
    y through the body's centre: the mat or rod folded through itself (the
    crease lies inside the body, so the folded half cuts the other half
    near it), one body: what the oracle must call self-intersecting."""
    text = open(path).read()
    points, xyz = surface_points(text)
    ref = list(xyz)
    mids = [(min(ref[d::3]) + max(ref[d::3])) / 2 for d in range(3)]
    a, b = 0, 2  # turned in the (x, z) plane
    c, s = math.cos(math.radians(170)), math.sin(math.radians(170))
    lines = []
    for k in range(len(xyz) // 3):
        p = xyz[3 * k:3 * k + 3]
        if ref[3 * k + a] > mids[a]:
            u, w = p[a] - mids[a], p[b] - mids[b]
            p[a], p[b] = mids[a] + c * u - s * w, mids[b] + s * u + c * w
        lines.append("%.17g %.17g %.17g" % tuple(p))
    with open(target, "w") as f:
        f.write(text[:points.start(1)] + "\n" + "\n".join(lines) + "\n" +
                text[points.end(1):])
    return target


def closest_on_triangle(p, a, b, c):
    """The point of triangle abc closest to p (Ericson, Real-Time Collision
    Detection, 5.1.5)."""
    def sub(u, v):
        return [u[0] - v[0], u[1] - v[1], u[2] - v[2]]

    def dot(u, v):
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    def at(o, u, s, v=None, t=0.0):
        return [o[k] + s * u[k] + (t * v[k] if v else 0.0) for k in range(3)]
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return a
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return b
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        return at(a, ab, d1 / (d1 - d3))
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return c
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        return at(a, ac, d2 / (d2 - d6))
    va = d3 * d6 - d5 * d4
    if va <= 0 and d4 - d3 >= 0 and d5 - d6 >= 0:
        return at(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))
    denom = 1.0 / (va + vb + vc)
    return at(a, ab, vb * denom, ac, vc * denom)


def closest_vertex_triangle(points, triangles, reach):
    """(distance, vertex, triangle) of the closest pair of a vertex and a
    triangle without it, among those within reach (a box test first)."""
    n = len(points) // 3
    x = [points[3 * k:3 * k + 3] for k in range(n)]
    boxes = [[min(x[v][d] for v in t) - reach for d in range(3)] +
             [max(x[v][d] for v in t) + reach for d in range(3)]
             for t in triangles]
    best = (float("inf"), -1, -1)
    for v in range(n):
        p = x[v]
        for j, t in enumerate(triangles):
            bx = boxes[j]
            if v in t or not all(bx[d] <= p[d] <= bx[d + 3] for d in range(3)):
                continue
            q = closest_on_triangle(p, x[t[0]], x[t[1]], x[t[2]])
            d = sum((p[k] - q[k]) ** 2 for k in range(3)) ** 0.5
            if d < best[0]:
                best = (d, v, j)
    return best


def twisted_self_contact(checker, args, work):
    """A body twisted by its prescribed ends until it touches itself (the
    mat and the rod): see the module's description."""
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, "run",
                          sets=args.set + [
                              "Nonlinear solver/Iteration log=iter.csv"],
                          timeout=args.timeout)
    rows = sc.statistics(out)
    files = sorted(glob.glob(os.path.join(out, "contact_surface-*.vtp")))
    checker.check(files and files[0].endswith("-00000.vtp"),
                  "no reference surface contact_surface-00000.vtp")
    d_hat = 1e-3 * reference_diagonal(files[0])
    touching = [r for r in rows if 0 <= r["min_distance"] < d_hat]
    checker.check(touching, "no step with a pair within d_hat = %.4g m"
                  % d_hat)
    checker.check(0 <= rows[-1]["min_distance"] < d_hat,
                  "no longer in contact at the end: min distance %g, d_hat "
                  "%.4g m" % (rows[-1]["min_distance"], d_hat))
    checker.check(all(r["barrier_energy"] > 0 for r in touching),
                  "a step within d_hat without barrier energy")
    bad = [(r["step"], r["min_distance"]) for r in rows
           if r["min_distance"] >= 0 and not r["min_distance"] > 0]
    checker.check(not bad, "steps with zero distance: %s" % bad)
    # The minimizer's guarantee, convex or not: each step ends no higher
    # than its initial guess (iteration 0 of the step's last attempt in the
    # iteration log), which is the predictor or, where the straight path
    # to the predictor crosses the surface (CCD), x_n with the new
    # boundary values; to the round-off of E (see check_default_short.py:
    # 1e-10 of the energies' scale per iteration). The predictor's energy
    # itself is no bound: a state behind a fold is not reachable.
    starts = {step: rs[0] for step, rs in sc.last_attempts(
        sc.read_csv(os.path.join(out, "iter.csv"))).items()}
    refused = 0
    for r in rows[1:]:
        scale = max(abs(r[k]) for k in sc.vt.ENERGY_TERMS + (
            "potential_start", "potential_final"))
        tol = (r["newton_iterations"] + 1) * 1e-10 * scale
        start = starts.get(int(r["step"]))
        checker.check(start is not None and start["iteration"] == 0,
                      "step %d: no iteration 0 in iter.csv" % r["step"])
        if start is None:
            continue
        e0 = start["energy"]
        guesses = [k for k in ("potential_predictor", "potential_start")
                   if abs(e0 - r[k]) <= 1e-10 * scale]
        checker.check(guesses, "step %d: the initial energy %.12g is neither "
                      "the predictor's %.12g nor x_n's %.12g" % (
                          r["step"], e0, r["potential_predictor"],
                          r["potential_start"]))
        refused += guesses == ["potential_start"]
        checker.check(r["potential_final"] <= e0 + tol,
                      "step %d: potential_final %.12g > the initial guess's "
                      "%.12g" % (r["step"], r["potential_final"], e0))
    # The energy history, reported (the turning ends do work on the body,
    # which statistics.csv does not measure): the total energy's largest
    # rise and fall between steps.
    changes = [(b["total_energy"] - a["total_energy"], int(b["step"]))
               for a, b in zip(rows, rows[1:])]
    print("energy: total %.6g J at the end (elastic %.6g, kinetic %.6g, "
          "barrier %.3g); largest rise %.4g J (step %d), largest fall %.4g J "
          "(step %d)" % (rows[-1]["total_energy"], rows[-1]["elastic_energy"],
                         rows[-1]["kinetic_energy"],
                         rows[-1]["barrier_energy"], max(changes)[0],
                         max(changes)[1], min(changes)[0], min(changes)[1]))
    print("initial guess: x_n instead of the predictor in %d steps" % refused)
    print("contact: %d of %d steps within d_hat = %.4g m, first at t = %g s, "
          "min distance %.4g m" % (
              len(touching), len(rows), d_hat,
              touching[0]["time"] if touching else -1,
              min(r["min_distance"] for r in touching) if touching else -1))
    # Touching across a fold, not across the body's own thickness: in the
    # last frame the closest vertex and triangle (sharing no vertex) were
    # farther apart in the reference than the body is thick (its smallest
    # extent), i.e. the surface came back onto itself.
    texts = [open(f).read() for f in (files[0], files[-1])]
    ref, now = (surface_points(t)[1] for t in texts)
    polys = [int(v) for v in re.search(
        r'Name="connectivity"[^>]*>(.*?)</DataArray>', texts[0],
        re.S).group(1).split()]
    triangles = [polys[3 * k:3 * k + 3] for k in range(len(polys) // 3)]
    d, v, t = closest_vertex_triangle(now, triangles, 10 * d_hat)
    checker.check(v >= 0, "last frame: no vertex within 10 d_hat of a "
                  "triangle")
    if v >= 0:
        q = closest_on_triangle(ref[3 * v:3 * v + 3],
                                *[ref[3 * i:3 * i + 3] for i in triangles[t]])
        apart = sum((ref[3 * v + k] - q[k]) ** 2 for k in range(3)) ** 0.5
        thickness = min(max(ref[k::3]) - min(ref[k::3]) for k in range(3))
        print("last frame: closest vertex-triangle pair %.4g m apart, %.4g m "
              "in the reference (thickness %.4g m)" % (d, apart, thickness))
        checker.check(apart > thickness,
                      "the closest pair is %.4g m apart in the reference, not "
                      "more than the thickness %.4g m: no fold" %
                      (apart, thickness))
    surfaces_clean(checker, args.surface_check, out, work)
    folded = folded_through(files[0], os.path.join(work, "folded.vtp"))
    result = sc.run([args.surface_check, folded], work, echo=False)
    checker.check(result.returncode == 1,
                  "the oracle does not see the body folded through itself:\n"
                  + result.stdout)
    return out


GRAVITY = 9.81
DENSITY = 1000.0
# friction_ramp: steps for the block to bounce off the barrier, land and
# settle (measured: 10), and the tolerance of its mean acceleration after
# (of Coulomb's; see the module's doc)
SETTLE_STEPS = 15
ACCELERATION_TOLERANCE = 3e-3


def body_rows(out):
    """body_forces.csv as {body: [its rows, by step]}."""
    rows = {}
    for r in sc.read_csv(os.path.join(out, "body_forces.csv")):
        rows.setdefault(int(r["body"]), []).append(r)
    return rows


def n_nodes(result):
    """Nodes of the mesh (at least any body's), from vbe's header line
    '..., 243 dofs, ...'."""
    return int(re.search(r"(\d+) dofs", result.stdout).group(1)) / 3.0


def momentum_balance(checker, stats, bodies, masses, nodes):
    """The backward Euler identity of every free body at every step (the
    module's doc); returns the largest residual over its bound."""
    weight = GRAVITY * sum(masses.values())
    worst = 0.0
    for b, m in masses.items():
        rows = bodies[b]
        checker.check(len(rows) == len(stats), "body %d: %d rows, %d steps"
                      % (b, len(rows), len(stats)))
        for prev, row, st in zip(rows, rows[1:], stats[1:]):
            dt = row["time"] - prev["time"]
            bound = math.sqrt(nodes) * st["gradient_norm"] + 1e-10 * weight
            for k in "xyz":
                force = row["f" + k] + row.get("obstacle_f" + k, 0.0) + \
                    row.get("friction_f" + k, 0.0) - \
                    (m * GRAVITY if k == "z" else 0.0)
                residual = (row["p" + k] - prev["p" + k]) / dt - force
                worst = max(worst, abs(residual) / bound)
                checker.check(abs(residual) <= bound,
                              "step %d body %d %s: dp/dt - F = %.3e N, "
                              "bound %.3e" % (row["step"], b, k, residual,
                                              bound))
    print("momentum balance: largest residual / bound %.3f" % worst)


def weight_at_rest(checker, name, bodies, stats, measured, expected, nodes):
    """measured (a force at the last step) against expected, the weight of
    the bodies whose rows are in bodies (those above an interface): the
    tolerance is their last vertical accelerations m |a_z| and their
    solver residuals (the identity of momentum_balance, with Newton's
    third law between the bodies), itself below 1e-5 of the weight (at
    rest: accelerations below 1e-5 g)."""
    accel = 0.0
    for rows in bodies:
        dt = rows[-1]["time"] - rows[-2]["time"]
        accel += abs(rows[-1]["pz"] - rows[-2]["pz"]) / dt
    tolerance = accel + len(bodies) * math.sqrt(nodes) * \
        stats[-1]["gradient_norm"] + 1e-10 * abs(expected)
    print("%s: %.10g N, expected %.10g N, difference %.2e, tolerance %.2e"
          % (name, measured, expected, measured - expected, tolerance))
    checker.check(tolerance <= 1e-5 * abs(expected),
                  "%s: not at rest, sum m |a_z| = %.3e N" % (name, accel))
    checker.check(abs(measured - expected) <= tolerance,
                  "%s: %.10g N, expected %.10g N (tolerance %.2e)"
                  % (name, measured, expected, tolerance))


def energy_never_rises(checker, rows):
    scale = sc.energy_scale(rows)
    largest = max(r["total_energy"] - p["total_energy"]
                  for p, r in zip(rows, rows[1:]))
    print("energy: largest rise %.3e J, scale %.3e J (%.2e of it)"
          % (largest, scale, largest / scale))
    rises = sc.energy_rises(rows, 1e-6 * scale)
    checker.check(not rises, "total energy rises: %s" % rises)


def moved_down(path, target, body, shift):
    """A copy of the surface file with body moved down by shift."""
    text = open(path).read()
    ids = [int(b) for b in re.search(
        r'Name="body"[^>]*>(.*?)</DataArray>', text, re.S).group(1).split()]
    points = re.search(r'<Points>\s*<DataArray[^>]*>(.*?)</DataArray>', text,
                       re.S)
    xyz = [float(v) for v in points.group(1).split()]
    lines = ["%.17g %.17g %.17g" % (xyz[3 * k], xyz[3 * k + 1],
                                    xyz[3 * k + 2] - (shift if i == body
                                                      else 0.0))
             for k, i in enumerate(ids)]
    with open(target, "w") as f:
        f.write(text[:points.start(1)] + "\n" + "\n".join(lines) + "\n" +
                text[points.end(1):])
    return target


def report_run(stats):
    steps = stats[1:]
    print("steps %d, Newton iterations %d (at most %d in a step), retries "
          "%d, min distance %.4g m, wall %.1f s"
          % (len(steps), sum(int(r["newton_iterations"]) for r in steps),
             max(int(r["newton_iterations"]) for r in steps),
             sum(int(r["retries"]) for r in steps),
             min([r["min_distance"] for r in stats if r["min_distance"] >= 0]
                 + [float("inf")]), stats[-1]["wall_seconds"]))


def block_stack(checker, args, work):
    out, result = sc.run_scene(checker, args.vbe, args.scene, work, "np1",
                               sets=["Output/Interval=1"])
    stats = sc.statistics(out)
    bodies = body_rows(out)
    nodes = n_nodes(result)
    report_run(stats)
    # bottom, middle, top: 12, 10, 8 cm cubes
    masses = {0: DENSITY * 0.12 ** 3, 1: DENSITY * 0.1 ** 3,
              2: DENSITY * 0.08 ** 3}
    if not checker.check(sorted(bodies) == [0, 1, 2],
                         "bodies %s" % sorted(bodies)):
        return
    momentum_balance(checker, stats, bodies, masses, nodes)
    checker.check(all(r["min_distance"] > 0 for r in stats),
                  "a step with zero distance")
    for r in zip(*(bodies[b] for b in range(3))):
        total = [sum(x["f" + k] for x in r) for k in "xyz"]
        largest = max(abs(x["f" + k]) for x in r for k in "xyz")
        checker.check(max(abs(t) for t in total) <= 1e-9 * max(largest, 1),
                      "step %d: the surface forces sum to %s"
                      % (r[0]["step"], total))
        for x in r[1:]:
            checker.check(x["obstacle_fz"] == 0.0,
                          "step %d: the floor pushes body %d"
                          % (x["step"], x["body"]))
    m1, m2, m3 = masses[0], masses[1], masses[2]
    top, middle, bottom = bodies[2][-1], bodies[1][-1], bodies[0][-1]
    weight_at_rest(checker, "top block, from the middle one", [bodies[2]],
                   stats, top["fz"], m3 * GRAVITY, nodes)
    weight_at_rest(checker, "middle block, from both", [bodies[1]], stats,
                   middle["fz"], m2 * GRAVITY, nodes)
    weight_at_rest(checker, "bottom block, from the middle one",
                   [bodies[1], bodies[2]], stats, bottom["fz"],
                   -(m2 + m3) * GRAVITY, nodes)
    weight_at_rest(checker, "bottom block, from the floor",
                   [bodies[0], bodies[1], bodies[2]], stats,
                   bottom["obstacle_fz"], (m1 + m2 + m3) * GRAVITY, nodes)
    print("gap at the end %.4g m" % stats[-1]["min_distance"])
    energy_never_rises(checker, stats)
    files = surfaces_clean(checker, args.surface_check, out, work)
    moved = moved_down(files[-1], os.path.join(work, "moved.vtp"), 2, 0.01)
    result = sc.run([args.surface_check, moved], work, echo=False)
    checker.check(result.returncode == 1,
                  "the oracle does not see a block moved into another:\n"
                  + result.stdout)


def stiff_ball(checker, args, work):
    out, result = sc.run_scene(checker, args.vbe, args.scene, work, "np1",
                               sets=["Output/Interval=1"])
    stats = sc.statistics(out)
    bodies = body_rows(out)
    nodes = n_nodes(result)
    report_run(stats)
    # hyper_ball(r = 0.1) refined flat keeps its coarse outer faces: a cube
    m = DENSITY * (2 * 0.1 / math.sqrt(3)) ** 3
    if not checker.check(sorted(bodies) == [0, 1],
                         "bodies %s" % sorted(bodies)):
        return
    momentum_balance(checker, stats, bodies, {1: m}, nodes)
    touching = [r for r in stats if r["min_distance"] >= 0]
    checker.check(touching, "the ball never came within d_hat")
    checker.check(all(r["min_distance"] > 0 for r in touching),
                  "a step with zero distance")
    checker.check(stats[-1]["min_distance"] > 0, "not in contact at the end")
    plate, ball = bodies[0][-1], bodies[1][-1]
    weight_at_rest(checker, "ball, from the plate", [bodies[1]], stats,
                   ball["fz"], m * GRAVITY, nodes)
    for k in "xyz":
        checker.check(abs(plate["f" + k] + ball["f" + k]) <=
                      1e-9 * m * GRAVITY,
                      "plate and ball forces differ in %s" % k)
    energy_never_rises(checker, stats)
    surfaces_clean(checker, args.surface_check, out, work)


def friction_ramp(checker, args, work):
    """parameters/contact_friction_ramp.prm: the block (body 1) on the
    ramp (body 0) turned by THETA about y; slope s = (cos, 0, -sin), normal
    n = (sin, 0, cos). See the module's doc."""
    theta = math.radians(25)
    mu, mass = 0.3, DENSITY * 0.1 * 0.1 * 0.05
    s = (math.cos(theta), 0.0, -math.sin(theta))
    n = (math.sin(theta), 0.0, math.cos(theta))
    a_coulomb = GRAVITY * (math.sin(theta) - mu * math.cos(theta))
    out, result = sc.run_scene(checker, args.vbe, args.scene, work, "np1",
                               sets=["Output/Interval=5"] + args.set)
    stats = sc.statistics(out)
    bodies = body_rows(out)
    nodes = n_nodes(result)
    report_run(stats)
    if not checker.check(sorted(bodies) == [0, 1],
                         "bodies %s" % sorted(bodies)):
        return
    momentum_balance(checker, stats, bodies, {1: mass}, nodes)
    checker.check(all(r["min_distance"] > 0 for r in stats[1:]),
                  "a step without a pair within d_hat or at distance <= 0")
    dot = (lambda row, key, v:
           sum(row[key + k] * c for k, c in zip("xyz", v)))
    block, ramp = bodies[1], bodies[0]
    settled = block[SETTLE_STEPS:]
    time = settled[-1]["time"] - settled[0]["time"]
    a_mean = (dot(settled[-1], "p", s) - dot(settled[0], "p", s)) / \
        (mass * time)
    ploughing = sum(dot(r, "f", s) for r in settled[1:]) / \
        (len(settled) - 1)
    # The lagged friction of step k has the normal forces of x_n, the
    # barrier's resultant of step k - 1; sliding far faster than eps_v, its
    # magnitude is mu times their sum.
    worst_mu = max(abs(math.sqrt(sum(row["friction_f" + k] ** 2
                                     for k in "xyz")) /
                       dot(prev, "f", n) - mu)
                   for prev, row in zip(settled, settled[1:]))
    worst_third = max(abs(b["friction_f" + k] + r["friction_f" + k])
                      for b, r in zip(block, ramp) for k in "xyz")
    print("from step %d on: mean acceleration along the slope %.6g m/s^2, "
          "Coulomb's g (sin - mu cos) %.6g (%+.2e of it); the barrier's "
          "mean force along the slope %.3g N (%+.2e of m a); |friction| / "
          "lagged normal force off mu by %.3g; friction on ramp and block "
          "sums to %.3g N at most"
          % (SETTLE_STEPS, a_mean, a_coulomb, a_mean / a_coulomb - 1,
             ploughing, ploughing / (mass * a_coulomb), worst_mu,
             worst_third))
    checker.check(abs(a_mean - a_coulomb) <=
                  ACCELERATION_TOLERANCE * a_coulomb,
                  "the block slides at %.6g m/s^2, Coulomb's %.6g"
                  % (a_mean, a_coulomb))
    checker.check(worst_mu <= 1e-3, "the friction force is %.3g off mu "
                  "times the lagged normal force" % worst_mu)
    checker.check(worst_third <= 1e-9 * mass * GRAVITY,
                  "friction on the ramp is not minus the block's")
    scale = sc.energy_scale(stats)
    print("energy: largest rise %.3e of its scale"
          % (max(r["total_energy"] - p["total_energy"]
                 for p, r in zip(stats, stats[1:])) / scale))
    surfaces_clean(checker, args.surface_check, out, work)


def two_balls_backends(checker, args, work):
    newton, _ = sc.run_scene(checker, args.vbe, args.scene, work, "newton")
    reference = sc.probes(newton)
    motion = max(abs(r["ux"]) for r in reference)
    for backend in ("kinsol", "rol"):
        out, _ = sc.run_scene(checker, args.vbe, args.scene, work, backend,
                              ["Nonlinear solver/Backend=" + backend])
        rows = sc.statistics(out)
        p0 = rows[0]["momentum_x"]
        for r in rows:
            checker.check(abs(r["momentum_x"] - p0) <= 1e-6 * p0,
                          "%s step %d: momentum_x %.12g, initial %.12g"
                          % (backend, r["step"], r["momentum_x"], p0))
            checker.check(r["min_distance"] != 0,
                          "%s step %d: zero distance" % (backend, r["step"]))
        checker.check(any(r["min_distance"] > 0 for r in rows),
                      backend + ": the balls never came within d_hat")
        ends = sc.probes(out)
        checker.check(len(ends) == len(reference),
                      backend + ": different numbers of probe rows")
        for ra, rb in zip(reference[-2:], ends[-2:]):
            for c in ("ux", "uy", "uz"):
                checker.check(abs(ra[c] - rb[c]) <= 1e-6 * motion,
                              "%s probe %d %s: %.12g, Newton %.12g"
                              % (backend, rb["probe"], c, rb[c], ra[c]))
        surfaces_clean(checker, args.surface_check, out, work)


def main():
    p = sc.parser(__doc__, scene=True)
    p.add_argument("--case", required=True,
                   choices=["two_balls", "two_balls_np2", "two_balls_np3",
                            "mat_twist", "rod_twist", "block_stack",
                            "stiff_ball", "two_balls_backends",
                            "block_stack_np2", "stiff_ball_np2",
                            "friction_ramp", "friction_ramp_np2",
                            "mat_twist_np2", "mat_twist_np3",
                            "rod_twist_np2"])
    p.add_argument("--surface-check", required=True)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--set", action="append", default=[],
                   help="an entry of the scene changed, as vbe run's --set")
    p.add_argument("--timeout", type=int, default=300)
    args = sc.parse(p)
    args.surface_check = os.path.abspath(args.surface_check)
    checker, work = sc.begin("contact_bodies_" + args.case, args)
    {"two_balls": two_balls,
     "two_balls_np2": lambda *a: same_on_ranks(*a, ranks=2),
     "two_balls_np3": lambda *a: same_on_ranks(*a, ranks=3),
     "two_balls_backends": two_balls_backends,
     "block_stack_np2": lambda *a: same_on_ranks(*a, ranks=2),
     "stiff_ball_np2": lambda *a: same_on_ranks(*a, ranks=2),
     "mat_twist": twisted_self_contact,
     "rod_twist": twisted_self_contact,
     "block_stack": block_stack,
     "stiff_ball": stiff_ball,
     "friction_ramp": friction_ramp,
     "friction_ramp_np2": lambda *a: same_on_ranks(*a, ranks=2),
     "mat_twist_np2": lambda *a: same_on_ranks(*a, ranks=2),
     "mat_twist_np3": lambda *a: same_on_ranks(*a, ranks=3),
     "rod_twist_np2": lambda *a: same_on_ranks(*a, ranks=2),
     }[args.case](checker, args, work)
    checker.finish()


if __name__ == "__main__":
    main()
