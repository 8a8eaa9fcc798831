#!/usr/bin/python3
"""contact_*: the contact barrier on whole scenes (issue 13).

--case resting_block: a 2D block (0.1 x 0.1 m, rho = 1000) set on a floor
    and run with dt = 0.2 s until it rests. At rest the barrier carries the
    weight: contact_force = rho g V to 1e-6 (the momentum residual after
    geometric decay and the solver tolerance are far below). The bottom
    rests inside the barrier's range, 0 < gap < d_hat, and the gap shrinks
    with d_hat (d_hat / 10 gives a gap at least 5 times smaller): the
    barrier's error in position is O(d_hat).
--case impact: parameters/contact_impact.prm (10 m/s at dt = 0.1, one step
    carries the disc ten times its size) and the same at 30 m/s: every
    step's min_distance > 0, every accepted Newton iterate finite (the
    barrier is +inf at d <= 0, so a finite energy means no node crossed),
    and after 3 s (at rest) the force is the disc's weight: the same at
    both speeds to 1e-5 (the solver tolerance of the impact's force scale),
    within 3% of the circle's (the disc is a polygon).
--case squeeze: parameters/contact_squeeze.prm for 1 s (plates 2 cm
    closer). Frictionless plates compress the bar homogeneously, so the
    force per plate is L0 |P_22| of plane-strain Neo-Hookean at the
    stretch (gap - 2 d)/H0 with P_11 = 0, for the node gap d somewhere in
    (0, d_hat): the measured force must lie between the values at d = 0
    and d = d_hat (widened by 1% for the uneven nodal share of the
    pressure). By symmetry the centre does not move sideways.
--case ball_drop: parameters/contact_ball_drop.prm for 0.4 s: the ball
    touches, bounces off (min_distance rises above d_hat again), never
    penetrates, and its total energy (barrier included) never rises by
    more than 1e-6 of its scale from one step to the next.
--case kinsol: the impact with KINSOL: it runs (with retries: KINSOL sees
    only the gradient, an infeasible trial is a recoverable error to it)
    and ends at the same rest state as Newton within 1e-5 of the weight.
--case friction: the block on a 30 degree incline (gravity tilted instead
    of the floor). With mu = 0.3 < tan 30 it slides with a = g (sin 30 -
    mu cos 30), and backward Euler gives the centre's velocity a t_n
    exactly for a rigid block under constant forces: within 2% (the first
    steps settle the normal force). With mu = 0.8 > tan 30 it sticks:
    after the first steps (lagged friction follows the normal force as it
    builds up) it creeps slower than eps_v = 1e-3 m/s, the smoothing's
    bound, and moves less than 1% of the sliding distance.
--case resume: the squeeze with a checkpoint every 10 steps, resumed from
    the older checkpoint of the end: the same statistics to 1e-12 (the
    adapted barrier stiffness is part of the checkpoint).
"""

import math
import os
import shutil
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

BLOCK = """set Dimension = 2
subsection Mesh
  set Generator           = subdivided_hyper_rectangle
  set Generator arguments = 4, 4 : 0, 0.0001 : 0.1, 0.1001 : true
end
subsection Discretization
  set Finite element degree = 2
end
subsection Materials
  set Material ids = 0
  subsection Material 0
    set Model           = neo_hookean
    set Young's modulus = 1e5
    set Poisson's ratio = 0.3
    set Density         = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
end
subsection Loads
  set Gravity = 0, -9.81
end
subsection Contact
  set Obstacles        = plane: 0, 1 | 0
  set Barrier distance = %(d_hat)s
end
subsection Time
  set Time step = 0.2
  set End time  = 8
end
subsection Nonlinear solver
  set Tolerance = 1e-10
end
subsection Linear solver
  set Solver = klu
end
subsection Output
  set Directory = %(out)s
  set Interval  = 0
  set Quiet     = true
end
"""


def run_scene(c, args, scene, out, sets=(), resume=None):
    command = sc.vbe_command(args.vbe, "run", scene,
                             sc.output_sets(out, interval=None) + list(sets),
                             ["--resume", resume] if resume else [])
    sc.require_success(c, sc.run(command, os.path.dirname(out)), scene)
    return sc.statistics(out)


def check_never_penetrates(c, stats, iteration_log, what):
    distances = [r["min_distance"] for r in stats]
    c.check(all(d > 0 for d in distances), "%s: min_distance %.3g <= 0"
            % (what, min(distances)))
    if iteration_log:
        energies = [r["energy"] for r in sc.read_csv(iteration_log)]
        c.check(energies and all(sc.is_number(e) for e in energies),
                "%s: an accepted iterate has energy %r" % (what,
                [e for e in energies if not sc.is_number(e)][:3]))
    print("%s: smallest distance %.3g m over %d steps"
          % (what, min(distances), len(stats) - 1))


def resting_block(c, args, work):
    gaps = {}
    for d_hat in ("2e-4", "2e-5"):
        out = os.path.join(work, "block_" + d_hat)
        scene = sc.write_text(os.path.join(work, "block_%s.prm" % d_hat),
                              BLOCK % {"d_hat": d_hat, "out": out})
        stats = run_scene(c, args, scene, out)
        weight = 1000 * 9.81 * 0.1 * 0.1
        force = stats[-1]["contact_force"]
        gaps[d_hat] = stats[-1]["min_distance"]
        print("d_hat %s: force %.10g N/m, weight %.10g, gap %.3g m"
              % (d_hat, force, weight, gaps[d_hat]))
        c.check(sc.close(force, weight, 1e-6, 0), "d_hat %s: contact force "
                "%.10g != weight %.10g" % (d_hat, force, weight))
        c.check(0 < gaps[d_hat] < float(d_hat), "d_hat %s: gap %.3g outside "
                "(0, d_hat)" % (d_hat, gaps[d_hat]))
    c.check(gaps["2e-5"] < gaps["2e-4"] / 5, "the gap does not shrink with "
            "d_hat: %r" % gaps)


def impact(c, args, work, backend="newton"):
    rest = {}
    for speed in ("10", "30"):
        out = os.path.join(work, "impact_%s_%s" % (backend, speed))
        stats = run_scene(c, args, os.path.join(args.parameters, "contact_impact.prm"),
                          out, ["Initial conditions/Initial velocity=0; -" + speed,
                                "Time/End time=3",
                                "Nonlinear solver/Backend=" + backend,
                                "Nonlinear solver/Iteration log=iterations.csv"])
        check_never_penetrates(c, stats, os.path.join(out, "iterations.csv"),
                               "%s at %s m/s" % (backend, speed))
        rest[speed] = stats[-1]["contact_force"]
    # The disc's weight: the 80-cell polygon's area from the elastic
    # energy's mesh is not printed, so compare the two speeds and the
    # circle (the polygon of a twice-refined hyper_ball is within 3%).
    circle = 1000 * 9.81 * math.pi * 0.1 ** 2
    for speed, force in rest.items():
        c.check(abs(force / circle - 1) < 0.03, "%s m/s: resting force %.6g, "
                "weight of the circle %.6g" % (speed, force, circle))
    # Each step stops at 1e-9 of its own gradient scale, which the impact
    # makes 1e5 N (M v / dt): 1e-4 N of residual, 3e-7 of the weight.
    c.check(sc.close(rest["10"], rest["30"], 1e-5, 0), "the rest states differ: "
            "%r" % rest)
    return rest


def plate_force(stretch, E=1e5, nu=0.3, L0=0.4):
    """Per unit thickness, frictionless plane-strain compression."""
    mu = E / (2 * (1 + nu))
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    # P_11 = mu l1 + (lam ln(l1 l2) - mu) / l1 = 0, solved for l1 by Newton.
    l1 = 1.0 / stretch ** 0.3
    for _ in range(50):
        r = mu * l1 + (lam * math.log(l1 * stretch) - mu) / l1
        dr = mu + lam / l1 ** 2 - (lam * math.log(l1 * stretch) - mu) / l1 ** 2
        l1 -= r / dr
    P22 = mu * stretch + (lam * math.log(l1 * stretch) - mu) / stretch
    return L0 * abs(P22)


def squeeze(c, args, work):
    out = os.path.join(work, "squeeze")
    stats = run_scene(c, args, os.path.join(args.parameters, "contact_squeeze.prm"),
                      out, ["Time/End time=1",
                            "Nonlinear solver/Iteration log=iterations.csv"])
    check_never_penetrates(c, stats, os.path.join(out, "iterations.csv"), "squeeze")
    d_hat = 1e-3 * math.hypot(0.4, 0.1)
    for row in stats[10::10]:
        gap = 0.104 - 0.02 * row["time"]
        low = plate_force((gap - 2 * d_hat) / 0.1)  # more squeezed: more force
        high = plate_force(gap / 0.1)
        measured = row["contact_force"] / 2
        print("t = %.2f: plate force %.6g N/m, homogeneous %.6g..%.6g"
              % (row["time"], measured, high, low))
        c.check(0.99 * high <= measured <= 1.01 * low, "t = %.2f: plate force "
                "%.6g outside [%.6g, %.6g]" % (row["time"], measured, high, low))
    probes = sc.probe_rows(sc.probes(out), 0)
    drift = max(abs(r["ux"]) for r in probes)
    c.check(drift < 1e-8, "the centre moves sideways by %.3g m" % drift)


def ball_drop(c, args, work):
    out = os.path.join(work, "ball")
    stats = run_scene(c, args, os.path.join(args.parameters, "contact_ball_drop.prm"),
                      out, ["Time/End time=0.4"])
    check_never_penetrates(c, stats, None, "ball drop")
    d_hat = 1e-3 * 2 * math.sqrt(3) * 0.1
    touched = [i for i, r in enumerate(stats) if r["contact_force"] > 0]
    c.check(bool(touched), "the ball never touches the floor")
    if touched:
        after = [r["min_distance"] for r in stats[touched[0]:]]
        c.check(max(after) > 10 * d_hat, "no bounce: the ball rises at most "
                "%.3g m after touching" % max(after))
    scale = max(abs(r["total_energy"]) + abs(r["kinetic_energy"]) for r in stats)
    rises = [b["total_energy"] - a["total_energy"] for a, b in zip(stats, stats[1:])]
    print("ball drop: largest step-to-step rise of the total energy %.3g J "
          "(scale %.3g J)" % (max(rises), scale))
    c.check(max(rises) <= 1e-6 * scale, "the total energy rises by %.3g J in a "
            "step" % max(rises))


def resume(c, args, work):
    out = os.path.join(work, "squeeze_ck")
    # One assembly thread: with two, about one uninterrupted run in ten of
    # this squeeze takes another Newton path in step 21 (its |g| sits at
    # the 1e-10 floor there), so the bits of a run are not reproducible
    # (found in stop 44, at 928e089 too; cause not found; a fresh FEValues
    # per cell did not remove it).
    sets = ["Time/End time=0.6", "Output/Checkpoint interval=10",
            "Discretization/Assembly threads=1"]
    scene = os.path.join(args.parameters, "contact_squeeze.prm")
    a = run_scene(c, args, scene, out, sets)
    copy = os.path.join(work, "squeeze_resumed")
    shutil.copytree(out, copy)
    older = sorted(os.listdir(os.path.join(copy, "checkpoints")))[0]
    b = run_scene(c, args, scene, copy, sets,
                  resume=os.path.join(copy, "checkpoints", older))
    worst = max(abs(x[k] - y[k]) / max(abs(x[k]), abs(y[k]), 1e-300)
                for x, y in zip(a, b) for k in x if k != "wall_seconds")
    c.check(len(a) == len(b) and worst <= 1e-12, "resumed squeeze differs: %d/%d "
            "rows, largest relative difference %.3g" % (len(a), len(b), worst))


def friction(c, args, work):
    theta = math.radians(30)
    g = 9.81
    moved = {}
    for mu in ("0.3", "0.8"):
        out = os.path.join(work, "incline_" + mu)
        scene = os.path.join(work, "incline_%s.prm" % mu)
        text = BLOCK % {"d_hat": "0", "out": out}
        text = sc.set_entry(text, "Loads", "Gravity", "%.12g, %.12g"
                            % (g * math.sin(theta), -g * math.cos(theta)))
        text = sc.set_entry(text, "Contact", "Friction coefficient", mu)
        text = sc.set_entry(text, "Time", "Time step", "0.01")
        text = sc.set_entry(text, "Time", "End time", "0.5")
        text = sc.set_entry(text, "Output", "Probe points", "0.05, 0.0501")
        stats = run_scene(c, args, sc.write_text(scene, text), out)
        check_never_penetrates(c, stats, None, "incline, mu = " + mu)
        probes = sc.probes(out)
        moved[mu] = probes[-1]["ux"]
        velocity = (probes[-1]["ux"] - probes[-2]["ux"]) / 0.01
        if mu == "0.3":
            a = g * (math.sin(theta) - 0.3 * math.cos(theta))
            print("mu 0.3: velocity %.6g m/s at t = 0.5, backward Euler %.6g"
                  % (velocity, a * 0.5))
            c.check(abs(velocity / (a * 0.5) - 1) < 0.02, "sliding: velocity %.6g, "
                    "expected %.6g" % (velocity, a * 0.5))
        else:
            creep = (probes[-1]["ux"] - probes[-11]["ux"]) / 0.1
            print("mu 0.8: creeps at %.3g m/s over the last 0.1 s" % creep)
            c.check(abs(creep) < 1e-3, "sticking block creeps at %.3g m/s, more "
                    "than eps_v = 1e-3 m/s" % creep)
    print("displacement along the incline: %r" % moved)
    c.check(abs(moved["0.8"]) < 0.01 * abs(moved["0.3"]),
            "sticking block moved %.3g m (sliding %.3g m)" % (moved["0.8"], moved["0.3"]))


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--parameters", required=True, help="parameters/ folder")
    parser.add_argument("--case", required=True, choices=[
        "resting_block", "impact", "squeeze", "ball_drop", "kinsol", "resume",
        "friction"])
    args = sc.parse(parser)
    args.parameters = os.path.abspath(args.parameters)
    c, work = sc.begin("contact_" + args.case, args)
    if args.case == "kinsol":
        newton = impact(c, args, work)
        kinsol = impact(c, args, work, "kinsol")
        c.check(sc.close(newton["10"], kinsol["10"], 1e-5, 0), "KINSOL rests at "
                "%.10g N/m, Newton at %.10g" % (kinsol["10"], newton["10"]))
    else:
        {"resting_block": resting_block, "impact": impact, "squeeze": squeeze,
         "ball_drop": ball_drop, "resume": resume,
         "friction": friction}[args.case](c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
