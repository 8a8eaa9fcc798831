#!/usr/bin/python3
"""contact_bodies_friction_*: friction between bodies (issue 24) on a block
sliding on a clamped deformable slab, against Coulomb's closed forms.

The scene (plane strain, Q1, rho = 1000 kg/m^3): a 0.1 x 0.05 m block
(4 x 2 cells, neo_hookean E = 1e7 Pa) on a 0.8 x 0.05 m slab of one cell
(E = 1e9 Pa: rigid at this load), clamped at its bottom; `Between bodies`
contact with d_hat = 1e-3 m and a fixed kappa = 1e7 Pa/m, so that the only
pairs are the block's five bottom vertices against the slab's top segment
(the slab's vertices are 0.15 m away), all with the vertical normal. The
block starts at the gap where the barrier carries its weight (kappa sum_i
w_i |b'(d)| = W, with the barrier's vertex weights w_i), so the lagged
normal force is the weight from the first step on, up to the block's
settling under its own weight (its elastic compression) in the first
SETTLE steps. Velocities are the block's centre of mass (momentum over
mass); the slip is the bottom's middle vertex's velocity.

--case slide: gravity (0, -g), the block at v0 = 1 m/s along x, mu = 0.5.
    Coulomb: it decelerates at a = mu g and stops after v0^2 / (2 a). For
    a rigid block under constant forces backward Euler gives v_k = v0 - k a
    dt exactly while it slides (the slip per step is far above eps = eps_v
    dt, where f0 is |slip| itself), then one step to rest (slip < eps_v);
    so the distance is D_BE = dt sum_k max(v0 - k a dt, 0). Checked: every
    step's velocity v_k = v0 - k a dt to TOLERANCE v0 (measured 1.0e-4,
    the settling), after SETTLE steps to 1e-5 v0 (measured 7.8e-7); the
    distance to D_BE within the sum of those per-step bounds plus the last
    step's creep eps_v dt; D_BE against the continuous v0^2 / (2 a) within
    backward Euler's first-order error v0 dt / 2 + a dt^2; after the stop
    the bottom slips slower than eps_v and the block is at rest at the end
    (its elastic shear oscillation damped); no pair at distance <= 0.
--case incline: gravity tilted by 30 degrees (the slab is the incline),
    the block at rest. mu = 0.3 < tan 30: it slides with a = g (sin 30 -
    mu cos 30), backward Euler's v_k = a k dt to TOLERANCE of the final
    speed; mu = 0.8 > tan 30: it sticks, its bottom slipping slower than
    eps_v.
--case resume: the slide with checkpoints, resumed mid-slide from the
    older one: the same statistics (all 12 printed digits).
--case ranks: the slide on 1, 2 and 3 ranks: the same answer to 1e-9.
--case slide_3d: the slide in 3D (point-triangle pairs): once settled,
    the deceleration is mu g to 1e-5 v0 per step, and the block comes to
    rest.
"""

import math
import os
import shutil
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

G = 9.81
D_HAT = 1e-3
KAPPA = 1e7
RHO = 1000.0
WIDTH, HEIGHT = 0.1, 0.05
EPS_V = 1e-3
TOLERANCE = 1e-3  # of the velocity scale, per step
SETTLE = 10  # steps for the block to settle on the barrier

SCENE = """set Dimension = 2
subsection Mesh
  set Source = generator
  set Bodies = subdivided_hyper_rectangle(1, 1 : -0.4, -0.05 : 0.4, 0 : true) material(1); subdivided_hyper_rectangle(4, 2 : -0.25, %(gap).17g : -0.15, %(top).17g : false)
end
subsection Discretization
  set Finite element degree = 1
end
subsection Materials
  set Material ids = 0, 1
  subsection Material 0
    set Model           = neo_hookean
    set Young's modulus = 1e7
    set Poisson's ratio = 0.3
    set Density         = 1000
  end
  subsection Material 1
    set Model           = neo_hookean
    set Young's modulus = 1e9
    set Poisson's ratio = 0.3
    set Density         = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 2
end
subsection Initial conditions
  set Initial velocity = y > 0 ? %(v0).17g : 0; 0
end
subsection Loads
  set Gravity = %(gx).17g, %(gy).17g
end
subsection Contact
  set Between bodies       = true
  set Barrier distance     = 0.001
  set Barrier stiffness    = 1e7
  set Adaptive stiffness   = false
  set Friction coefficient = %(mu)s
  set Friction velocity    = 0.001
end
subsection Time
  set Time step = %(dt).17g
  set End time  = %(end).17g
end
subsection Nonlinear solver
  set Tolerance = 1e-10
end
subsection Linear solver
  set Solver = klu
end
subsection Output
  set Interval     = 0
  set Quiet        = true
  set Probe points = -0.2, %(centre).17g; -0.2, %(gap).17g
end
"""


def barrier_slope(d):
    """-b'(d) of the log barrier b = -(d - d_hat)^2 ln(d / d_hat)."""
    return 2 * (d - D_HAT) * math.log(d / D_HAT) + (d - D_HAT) ** 2 / d


def resting_gap(g_normal):
    """The gap at which kappa sum w |b'(d)| carries the block's weight: the
    bottom vertices' barrier weights sum to the bottom's length plus half a
    side segment at each corner (a vertex's weight is half the length of
    its segments)."""
    weights = WIDTH + 2 * 0.5 * (HEIGHT / 2)
    weight = RHO * g_normal * WIDTH * HEIGHT
    lo, hi = 1e-9, D_HAT * (1 - 1e-12)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if KAPPA * weights * barrier_slope(mid) > weight:
            lo = mid  # too much force: further away
        else:
            hi = mid
    return 0.5 * (lo + hi)


def balance_of_momentum(checker, out, label, mass, gx, dt):
    """body_forces.csv of the block (body 1): backward Euler's balance
    (p_x(n) - p_x(n-1)) / dt = f_x + friction_f_x + m g_x at every step,
    the friction column carrying the tangential force (the barrier's f_x
    is only the pairs' tilt). The residual is Newton's final gradient
    summed over the block's dofs: 1e-6 of the friction force bounds it
    (measured below 1e-9 of it)."""
    rows = [r for r in sc.read_csv(os.path.join(out, "body_forces.csv"))
            if r["body"] == 1]
    worst = largest_friction = 0.0
    for before, now in zip(rows, rows[1:]):
        change = (now["px"] - before["px"]) / dt
        worst = max(worst, abs(change - now["fx"] - now["friction_fx"]
                               - mass * gx))
        largest_friction = max(largest_friction, abs(now["friction_fx"]))
    print("%s: momentum balance in x off by %.3g N at most; friction up to "
          "%.6g N" % (label, worst, largest_friction))
    checker.check(largest_friction > 0, label + ": no friction force")
    checker.check(worst <= 1e-6 * largest_friction,
                  "%s: the block's momentum changes by %.3g N more than "
                  "its forces" % (label, worst))


def run(checker, args, work, label, mu, v0, gravity, dt, end):
    """The block's centre-of-mass velocity and displacement per step."""
    gap = resting_gap(-gravity[1])
    text = SCENE % {"gap": gap, "top": gap + HEIGHT, "v0": v0,
                    "gx": gravity[0], "gy": gravity[1], "mu": mu, "dt": dt,
                    "end": end, "centre": gap + HEIGHT / 2}
    scene = sc.write_text(os.path.join(work, label + ".prm"), text)
    out, _ = sc.run_scene(checker, args.vbe, scene, work, label)
    stats = sc.statistics(out)
    checker.check(all(r["min_distance"] > 0 for r in stats[1:]),
                  "%s: a step without a pair within d_hat or with distance "
                  "<= 0" % label)
    print("%s: start gap %.6g m, min distance %.6g m" %
          (label, gap, min(r["min_distance"] for r in stats[1:])))
    # The block's centre of mass: statistics.csv's momentum M v over its
    # mass (the slab is clamped at its bottom and moves by microns: its
    # share is below 1e-6 of it), and its displacement dt sum v, since
    # backward Euler's x_k - x_(k-1) = dt v_k holds for every dof. Row 0 is
    # the initial state, row k step k.
    mass = RHO * WIDTH * HEIGHT
    v = [r["momentum_x"] / mass for r in stats]
    x = [0.0]
    for k in range(1, len(v)):
        x.append(x[-1] + dt * v[k])
    balance_of_momentum(checker, out, label, mass, gravity[0], dt)
    probes = sc.probes(out)
    print("%s: the centre probe moved %.6g m, the centre of mass %.6g m"
          % (label, sc.probe_rows(probes, 0)[-1]["ux"], x[-1]))
    # The slip: the bottom's middle vertex against the (rigid) slab.
    bottom = [r["ux"] for r in sc.probe_rows(probes, 1)]
    slip = [0.0] + [(bottom[k] - bottom[k - 1]) / dt
                    for k in range(1, len(bottom))]
    return v, x, slip


def slide(checker, args, work):
    mu, v0, dt, end = 0.5, 1.0, 0.005, 0.3
    a = mu * G
    v, x, slip = run(checker, args, work, "slide", mu, v0, (0.0, -G), dt,
                     end)
    n = len(v) - 1
    checker.check(n == round(end / dt), "%d steps, expected %d"
                  % (n, round(end / dt)))
    sliding = [k for k in range(1, n + 1) if v0 - k * a * dt > 0]
    worst = max(abs(v[k] - (v0 - k * a * dt)) for k in sliding)
    print("slide: %d sliding steps; max |v_k - (v0 - k a dt)| = %.3g m/s"
          % (len(sliding), worst))
    checker.check(worst <= TOLERANCE * v0, "the sliding velocity is off "
                  "Coulomb's by %.3g m/s" % worst)
    settled = max(abs(v[k] - (v0 - k * a * dt)) for k in sliding[SETTLE:])
    print("slide: from step %d on max |v_k - (v0 - k a dt)| = %.3g m/s"
          % (SETTLE + 1, settled))
    checker.check(settled <= 1e-5 * v0, "after settling, the deceleration "
                  "is off mu g: %.3g m/s" % settled)
    creep = max(abs(u) for u in slip[sliding[-1] + 1:])
    print("slide: after stopping the bottom slips at |v| <= %.3g m/s, the "
          "centre of mass at the end %.3g m/s" % (creep, v[-1]))
    checker.check(creep < EPS_V, "slips at %.3g m/s after stopping" % creep)
    checker.check(abs(v[-1]) < 1e-3 * EPS_V, "the block still moves at the "
                  "end: %.3g m/s" % v[-1])
    d_be = dt * sum(max(v0 - k * a * dt, 0.0) for k in range(1, n + 1))
    d_exact = v0 ** 2 / (2 * a)
    print("slide: distance %.6g m; backward Euler's %.6g m (%+.3g), "
          "continuous v0^2/(2 mu g) = %.6g m (%+.3g)"
          % (x[-1], d_be, x[-1] - d_be, d_exact, x[-1] - d_exact))
    # Each step's velocity within TOLERANCE v0, and the last step's creep
    # below eps_v dt.
    bound = TOLERANCE * v0 * dt * len(sliding) + EPS_V * dt
    checker.check(abs(x[-1] - d_be) <= bound, "distance %.6g m, backward "
                  "Euler's %.6g m (bound %.3g m)" % (x[-1], d_be, bound))
    checker.check(abs(d_be - d_exact) <= v0 * dt / 2 + a * dt ** 2,
                  "D_BE %.6g off v0^2/(2a) = %.6g beyond the first-order "
                  "bound" % (d_be, d_exact))


def incline(checker, args, work):
    theta, dt, end = math.radians(30), 0.005, 0.2
    gravity = (G * math.sin(theta), -G * math.cos(theta))
    for mu in (0.3, 0.8):
        v, x, slip = run(checker, args, work, "incline_%g" % mu, mu, 0.0,
                         gravity, dt, end)
        n = len(v) - 1
        if mu < math.tan(theta):
            a = G * (math.sin(theta) - mu * math.cos(theta))
            worst = max(abs(v[k] - a * k * dt) for k in range(1, n + 1))
            print("incline mu = %g: v at the end %.6g m/s (a t = %.6g); "
                  "max |v_k - a k dt| = %.3g m/s" % (mu, v[-1], a * n * dt,
                                                     worst))
            checker.check(worst <= TOLERANCE * a * end, "sliding off "
                          "Coulomb's by %.3g m/s" % worst)
        else:
            creep = max(abs(u) for u in slip)
            print("incline mu = %g: sticks, the bottom slips at |v| <= %.3g "
                  "m/s, the centre of mass moved %.3g m"
                  % (mu, creep, x[-1]))
            checker.check(creep < EPS_V, "creeps at %.3g m/s" % creep)


def slide_3d(checker, args, work):
    """The slide in 3D: a 0.1 x 0.1 x 0.05 m block (4 x 4 x 2 cells) on a
    0.8 x 0.8 x 0.05 m slab of one cell (its top face two triangles split
    along y = x, which the block, at y in [-0.05, 0.05], never crosses: the
    pairs are its bottom vertices against those triangles), started at a
    gap of 0.88 mm (not its resting gap: the first steps settle).
    Once settled (step SETTLE on), every step takes mu g dt off the
    centre of mass's velocity to 1e-5 v0: the lagged normal forces of all
    pairs add up to the weight; at rest at the end, the bottom slipping
    slower than eps_v after the stop."""
    mu, v0, dt, end = 0.5, 1.0, 0.005, 0.3
    a = mu * G
    text = SCENE % {"gap": 0.00088, "top": 0.05088, "v0": v0, "gx": 0.0,
                    "gy": -G, "mu": mu, "dt": dt, "end": end,
                    "centre": 0.02588}
    text = text.replace("set Dimension = 2", "set Dimension = 3")
    text = sc.set_entry(text, "Mesh", "Bodies",
                        "subdivided_hyper_rectangle(1, 1, 1 : -0.4, -0.4, "
                        "-0.05 : 0.4, 0.4, 0 : true) material(1); "
                        "subdivided_hyper_rectangle(4, 4, 2 : -0.25, -0.05, "
                        "0.00088 : -0.15, 0.05, 0.05088 : false)")
    text = sc.set_entry(text, "Boundary conditions", "Clamped boundary ids",
                        "4")
    text = sc.set_entry(text, "Initial conditions", "Initial velocity",
                        "z > 0 ? %g : 0; 0; 0" % v0)
    text = sc.set_entry(text, "Loads", "Gravity", "0, 0, %.17g" % -G)
    text = sc.set_entry(text, "Output", "Probe points",
                        "-0.2, 0, 0.02588; -0.2, 0, 0.00088")
    scene = sc.write_text(os.path.join(work, "slide_3d.prm"), text)
    out, _ = sc.run_scene(checker, args.vbe, scene, work, "slide_3d")
    stats = sc.statistics(out)
    checker.check(all(r["min_distance"] > 0 for r in stats[1:]),
                  "3D: a step without a pair within d_hat")
    mass = RHO * WIDTH * WIDTH * HEIGHT
    v = [r["momentum_x"] / mass for r in stats]
    sliding = [k for k in range(SETTLE, len(v)) if v[k] > a * dt]
    worst = max(abs((v[k - 1] - v[k]) / dt - a) for k in sliding)
    print("3D slide: steps %d..%d decelerate at mu g to %.3g m/s^2"
          % (sliding[0], sliding[-1], worst))
    checker.check(len(sliding) > 20 and worst * dt <= 1e-5 * v0,
                  "3D: the deceleration is off mu g by %.3g m/s^2" % worst)
    bottom = [r["ux"] for r in sc.probe_rows(sc.probes(out), 1)]
    stop = sliding[-1] + 2
    creep = max(abs(bottom[k] - bottom[k - 1]) / dt
                for k in range(stop, len(bottom)))
    print("3D slide: after stopping the bottom slips at <= %.3g m/s, the "
          "centre of mass at the end %.3g m/s" % (creep, v[-1]))
    checker.check(creep < EPS_V and abs(v[-1]) < 1e-3 * EPS_V,
                  "3D: still moving after the stop (%.3g, %.3g m/s)"
                  % (creep, v[-1]))


def resume(checker, args, work):
    """The slide with a checkpoint every 10 steps, resumed from the older
    checkpoint of the end, mid-slide: the same statistics to the bit (the
    lagged pairs are recomputed from u_n and kappa, both in the
    checkpoint)."""
    gap = resting_gap(G)
    text = SCENE % {"gap": gap, "top": gap + HEIGHT, "v0": 1.0, "gx": 0.0,
                    "gy": -G, "mu": 0.5, "dt": 0.005, "end": 0.1,
                    "centre": gap + HEIGHT / 2}
    scene = sc.write_text(os.path.join(work, "resume.prm"), text)
    sets = ["Output/Checkpoint interval=7"]
    first, _ = sc.run_scene(checker, args.vbe, scene, work, "first", sets)
    copy = os.path.join(work, "resumed")
    shutil.copytree(first, copy)
    older = sorted(os.listdir(os.path.join(copy, "checkpoints")))[0]
    command = sc.vbe_command(args.vbe, "run", scene,
                             ["Output/Directory=" + copy] + sets,
                             ["--resume", os.path.join(copy, "checkpoints",
                                                       older)])
    sc.require_success(checker, sc.run(command, work), "the resumed run")
    a, b = sc.statistics(first), sc.statistics(copy)
    timing = [k for k in a[0] if "wall" in k or "seconds" in k]
    differ = [(x["step"], k) for x, y in zip(a, b) for k in x
              if k not in timing and x[k] != y[k]]
    print("resume from %s: %d and %d rows, %d entries differ (%s not "
          "compared)" % (older, len(a), len(b), len(differ), timing))
    checker.check(len(a) == len(b) and not differ,
                  "the resumed slide differs: %s" % differ[:5])


def ranks(checker, args, work):
    """The slide on 1, 2 and 3 ranks (the pairs' primitives on different
    ranks): the same momentum and probe displacements at every step to
    1e-9 of the motion (Newton stops at a relative gradient of 1e-10;
    measured 1e-13)."""
    gap = resting_gap(G)
    text = SCENE % {"gap": gap, "top": gap + HEIGHT, "v0": 1.0, "gx": 0.0,
                    "gy": -G, "mu": 0.5, "dt": 0.005, "end": 0.3,
                    "centre": gap + HEIGHT / 2}
    scene = sc.write_text(os.path.join(work, "ranks.prm"), text)
    runs = {}
    for n in (1, 2, 3):
        out, _ = sc.run_scene(checker, args.vbe, scene, work, "np%d" % n,
                              ranks=n, mpiexec=args.mpiexec)
        runs[n] = (sc.statistics(out), sc.probes(out))
    stats, probes = runs[1]
    motion = max(abs(r["ux"]) for r in probes)
    for n in (2, 3):
        s, p = runs[n]
        checker.check(len(s) == len(stats) and len(p) == len(probes),
                      "np%d: different numbers of rows" % n)
        dp = max(abs(x["momentum_x"] - y["momentum_x"])
                 for x, y in zip(stats, s))
        du = max(abs(x["ux"] - y["ux"]) for x, y in zip(probes, p))
        print("np%d against np1: momentum %.3g kg m/s, probes %.3g m" %
              (n, dp, du))
        checker.check(du <= 1e-9 * motion and dp <= 1e-9 * 5.0,
                      "np%d differs from np1 by %.3g m / %.3g kg m/s"
                      % (n, du, dp))


def main():
    p = sc.parser(__doc__)
    p.add_argument("--case", required=True,
                   choices=["slide", "incline", "resume", "ranks",
                            "slide_3d"])
    p.add_argument("--mpiexec", default="mpirun")
    args = sc.parse(p)
    checker, work = sc.begin("contact_bodies_friction_" + args.case, args)
    {"slide": slide, "incline": incline, "resume": resume,
     "ranks": ranks, "slide_3d": slide_3d}[args.case](
        checker, args, work)
    checker.finish()


if __name__ == "__main__":
    main()
