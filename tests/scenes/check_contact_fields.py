#!/usr/bin/python3
"""contact_fields_*: the contact output fields and contact_forces.csv (issue 27).

What is read: contact_forces.csv (one row per step and contact: the
obstacle K, or "body A by B", the force on body A from body B) and the VTU
fields contact_force, contact_pressure and friction_force of the last
frame, with VTK. VTU data are float32: a value is rounded to 2^-24 of
itself, so a sum of the field over the nodes is the CSV's to
2^-24 sum |f_i| (FLOAT_ROUNDING), and p A = |f| per node to 2^-23 (both
rounded). The VTU repeats a node for every cell around it: its points are
made unique by their (reference) coordinates.

--case resting_block: a 0.1 m cube (2 x 2 x 2 Q2 cells, rho = 1000, E =
    1e7) settled on the floor z = 0, contact on the whole surface. The
    floor's resultant is the weight W = rho g V, to |p_z(N) - p_z(N-1)| /
    dt + sqrt(N) |grad E_n| + 1e-10 W: backward Euler makes the sum over
    the dofs of grad E_n = 0 the momentum balance (elastic forces sum to
    zero), with the last step's momentum change and the solver's residual
    (Cauchy-Schwarz over N nodes) what is left. statistics.csv's
    contact_force is |the resultant| (to the 12 printed digits). In the VTU: the field's sum
    is the CSV's (float rounding), the nodes with a force are the CSV's
    active_contacts (the 5 x 5 bottom nodes), and at each node pressure x
    area = |force|, with the area computed here independently: the row
    sums of the Q2 face mass of every face of the cube around the node,
    tensor products of the 1D weights (l/6, 2l/3, l/6) per cell of length
    l; pressure 0 where there is no force; max_pressure the field's
    largest.
--case block_stack: parameters/contact_block_stack.prm (three blocks on
    the floor, at rest after 1 s). Newton's third law pair by pair: at
    every step "body A by B" = -"body B by A" (1e-12 of the weight: the
    barrier of a pair is invariant under translation, its gradients sum to
    round-off) with equal active counts; the rows of a body summed over
    the other bodies are its resultant in body_forces.csv, the obstacle's
    row the sum of the obstacle_f columns (to the CSV's 12 printed digits,
    5e-12 of the values summed: PRINT_ROUNDING). At the
    end the top block rests on the middle one with m3 g, the middle on
    the bottom with (m2 + m3) g, the bottom on the floor with (m1 + m2 +
    m3) g, to the tolerance of resting_block over the bodies above. In
    the VTU, the field summed over each block's nodes (by their height) is
    the sum of that block's rows (float rounding).
--case block_stack_np2: the stack on 1 and 2 ranks: the same rows (labels
    and active counts equal, forces and pressures to 1e-10 of their
    largest in the file: the two runs' states differ by the solvers'
    round-off only); the 2-rank frame (.pvtu) sums to its CSV as above.
--case friction: the 2D block of check_contact.py on a 30 degree incline
    (gravity tilted), mu = 0.3, 0.5 s. Lagged Coulomb friction is mu lambda
    f0'(|u_t|) <= mu lambda at each node, with lambda the barrier's force
    of the step before; on a plane all lambda point along its normal, so
    |friction(n)| <= mu |normal(n-1)| at every step, with equality while
    it slides (f0' = 1 once the slip exceeds eps_v dt = 1e-5 m: from t =
    0.1 s on), against the motion (friction_fx < 0). Both to 1e-10: the
    two sides are computed from the same state, and a round-off of 1e-16
    in a node's position (0.1 m) moves its gap (1e-5 m) by 1e-12 of
    itself, which the barrier's force follows with the factor d b''/b'
    (a few): measured up to 2e-12. In the VTU, friction_force sums to the
    CSV's friction.
--case resume: the incline with a checkpoint every 10 steps, resumed from
    the older one: contact_forces.csv is the uninterrupted run's to 1e-12
    (relative, per cell, below 1e-300 absolute), friction included (its
    lagged state is rebuilt from u_n at each step).
"""

import math
import os
import shutil
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

GRAVITY = 9.81
PRINT_ROUNDING = 5e-12  # CsvWriter::number: 12 significant digits
DENSITY = 1000.0
FLOAT_ROUNDING = 2.0 ** -24

CUBE = """set Dimension = 3
subsection Mesh
  set Generator           = subdivided_hyper_rectangle
  set Generator arguments = 2, 2, 2 : 0, 0, 0.0001 : 0.1, 0.1, 0.1001 : true
end
subsection Discretization
  set Finite element degree = 2
end
subsection Materials
  set Material ids = 0
  subsection Material 0
    set Model           = neo_hookean
    set Young's modulus = 1e7
    set Poisson's ratio = 0.3
    set Density         = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
end
subsection Loads
  set Gravity = 0, 0, -9.81
end
subsection Contact
  set Obstacles = plane: 0, 0, 1 | 0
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
  set Interval  = 40
  set Quiet     = true
end
"""

INCLINE = """set Dimension = 2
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
  set Gravity = %(gx).12g, %(gy).12g
end
subsection Contact
  set Obstacles            = plane: 0, 1 | 0
  set Friction coefficient = 0.3
end
subsection Time
  set Time step = 0.01
  set End time  = %(end)s
end
subsection Nonlinear solver
  set Tolerance = 1e-10
end
subsection Linear solver
  set Solver = klu
end
subsection Output
  set Directory = %(out)s
  set Interval  = 50
  set Quiet     = true
end
"""


def contact_rows(out):
    return sc.read_csv(os.path.join(out, "contact_forces.csv"))


def by_step(rows):
    """{step: {label: row}}."""
    steps = {}
    for r in rows:
        steps.setdefault(int(r["step"]), {})[r["contact"]] = r
    return steps


def force(row, prefix="f"):
    return [row.get(prefix + k, 0.0) for k in "xyz"]


def last_frame(out):
    """The newest frame's file (.vtu or .pvtu) named by solution.pvd."""
    import xml.etree.ElementTree as ElementTree
    datasets = ElementTree.parse(os.path.join(out, "solution.pvd")).findall(
        ".//DataSet")
    return os.path.join(out, datasets[-1].get("file"))


def read_nodes(path):
    """(points, {field: values}) of a frame, one entry per node: the VTU's
    points made unique by their coordinates (rounded to 1e-9 m)."""
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = (vtk.vtkXMLPUnstructuredGridReader() if path.endswith(".pvtu")
              else vtk.vtkXMLUnstructuredGridReader())
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    _, unique = np.unique(np.round(points / 1e-9).astype(np.int64), axis=0,
                          return_index=True)
    data = grid.GetPointData()
    fields = {}
    for i in range(data.GetNumberOfArrays()):
        values = vtk_to_numpy(data.GetArray(i)).astype(np.float64)
        fields[data.GetArrayName(i)] = values[unique]
    return points[unique], fields


def compare_sum(c, what, values, expected):
    """The sum of a nodal field (n x 3) against a CSV vector, to the float
    rounding of the field."""
    import numpy as np
    total = values.sum(axis=0)
    tolerance = FLOAT_ROUNDING * np.abs(values).sum() + 1e-300
    difference = max(abs(total[k] - expected[k]) for k in range(3))
    print("%s: field sum %s, CSV %s, difference %.3g (tolerance %.3g)"
          % (what, ["%.9g" % t for t in total], ["%.9g" % e for e in expected],
             difference, tolerance))
    c.check(difference <= tolerance, "%s: the field sums to %s, the CSV says "
            "%s (tolerance %.3g)" % (what, list(total), expected, tolerance))


def at_rest_tolerance(stats, nodes, weight):
    """|dp_z/dt| of the last step + sqrt(N) |grad E_n| + 1e-10 W."""
    dt = stats[-1]["time"] - stats[-2]["time"]
    return (abs(stats[-1]["momentum_z"] - stats[-2]["momentum_z"]) / dt +
            math.sqrt(nodes) * stats[-1]["gradient_norm"] + 1e-10 * weight)


def lumped_area(point, size=0.1, cells=2, origin=(0.0, 0.0, 0.0001)):
    """The row sum of the Q2 face mass of the cube's faces at a node."""
    l = size / cells
    weights = [0.0] * (2 * cells + 1)
    for k in range(cells):
        for j, w in enumerate((l / 6, 2 * l / 3, l / 6)):
            weights[2 * k + j] += w
    index = [int(round((point[d] - origin[d]) / (l / 2))) for d in range(3)]
    area = 0.0
    for d in range(3):
        if index[d] in (0, 2 * cells):
            others = [e for e in range(3) if e != d]
            area += weights[index[others[0]]] * weights[index[others[1]]]
    return area


def resting_block(c, args, work):
    import numpy as np
    out = os.path.join(work, "cube")
    scene = sc.write_text(os.path.join(work, "cube.prm"), CUBE % {"out": out})
    sc.require_success(c, sc.run(sc.vbe_command(args.vbe, "run", scene), work),
                       "the cube")
    stats = sc.statistics(out)
    steps = by_step(contact_rows(out))
    c.check(len(steps) == len(stats), "%d steps in contact_forces.csv, %d in "
            "statistics.csv" % (len(steps), len(stats)))
    row = steps[max(steps)]["obstacle 0"]
    weight = DENSITY * GRAVITY * 0.1 ** 3
    tolerance = at_rest_tolerance(stats, 125, weight)
    print("floor: %.12g N, weight %.12g N, tolerance %.3g" % (row["fz"], weight,
                                                             tolerance))
    c.check(abs(row["fz"] - weight) <= tolerance, "the floor carries %.12g N, "
            "the weight is %.12g N" % (row["fz"], weight))
    for s, r in zip(stats, (steps[k]["obstacle 0"] for k in sorted(steps))):
        c.check(sc.close(s["contact_force"], math.hypot(*force(r)),
                         2 * PRINT_ROUNDING, 0),
                "step %d: contact_force %.12g, |resultant| %.12g"
                % (r["step"], s["contact_force"], math.hypot(*force(r))))
    points, fields = read_nodes(last_frame(out))
    f, p = fields["contact_force"], fields["contact_pressure"]
    compare_sum(c, "floor", f, force(row))
    touching = np.linalg.norm(f, axis=1) > 0
    c.check(touching.sum() == row["active_contacts"] == 25, "%d nodes with a "
            "force, active_contacts %d, 25 bottom nodes"
            % (touching.sum(), row["active_contacts"]))
    worst = 0.0
    for x, fi, pi in zip(points, f, p):
        magnitude = np.linalg.norm(fi)
        if magnitude == 0:
            c.check(pi == 0, "pressure %.3g at %s without a force" % (pi, x))
            continue
        area = lumped_area(x)
        worst = max(worst, abs(pi * area - magnitude) / magnitude)
    print("pressure x area against |force|: largest relative difference %.3g"
          % worst)
    c.check(worst <= 2 * FLOAT_ROUNDING, "pressure x area differs from "
            "|force| by %.3g of it" % worst)
    c.check(sc.close(p.max(), row["max_pressure"], 2 * FLOAT_ROUNDING, 0),
            "max_pressure %.9g, the field's largest %.9g"
            % (row["max_pressure"], p.max()))


STACK_MASSES = {0: DENSITY * 0.12 ** 3, 1: DENSITY * 0.1 ** 3,
                2: DENSITY * 0.08 ** 3}
STACK_HEIGHTS = {0: (0.0, 0.1215), 1: (0.1215, 0.2225), 2: (0.2225, 1.0)}


def run_stack(c, args, work, label, ranks=1):
    sets = ["Output/Interval=100", "Output/Quiet=true"]
    out, _ = sc.run_scene(c, args.vbe, args.scene, work, label, sets, ranks,
                          args.mpiexec)
    return out


def stack_balance(c, out):
    """Newton's third law and the sums against body_forces.csv."""
    weight = GRAVITY * sum(STACK_MASSES.values())
    steps = by_step(contact_rows(out))
    bodies = {}
    for r in sc.read_csv(os.path.join(out, "body_forces.csv")):
        bodies.setdefault(int(r["step"]), {})[int(r["body"])] = r
    worst = 0.0
    for step, rows in sorted(steps.items()):
        for a in range(3):
            for b in range(3):
                if a == b:
                    continue
                ab, ba = rows["body %d by %d" % (a, b)], rows["body %d by %d"
                                                              % (b, a)]
                worst = max([worst] + [abs(x + y) for x, y in
                                       zip(force(ab), force(ba))])
                c.check(ab["active_contacts"] == ba["active_contacts"],
                        "step %d: %d active pairs on %d by %d, %d reversed"
                        % (step, ab["active_contacts"], a, b,
                           ba["active_contacts"]))
            total = [sum(force(rows["body %d by %d" % (a, b)])[k]
                         for b in range(3) if b != a) for k in range(3)]
            expected = force(bodies[step][a])
            printed = [sum(abs(force(rows["body %d by %d" % (a, b)])[k])
                           for b in range(3) if b != a) + abs(expected[k])
                       for k in range(3)]
            c.check(all(abs(x - y) <= PRINT_ROUNDING * p + 1e-300
                        for x, y, p in zip(total, expected, printed)),
                    "step %d body %d: rows sum to %s, body_forces.csv %s"
                    % (step, a, total, expected))
        floor = sum(bodies[step][a]["obstacle_fz"] for a in range(3))
        c.check(abs(rows["obstacle 0"]["fz"] - floor) <=
                PRINT_ROUNDING * 2 * abs(floor) + 1e-300,
                "step %d: floor %.12g, body_forces.csv %.12g"
                % (step, rows["obstacle 0"]["fz"], floor))
    print("Newton's third law: largest |f(A by B) + f(B by A)| %.3g N "
          "(weight %.4g N)" % (worst, weight))
    c.check(worst <= 1e-12 * weight, "pair forces not opposite: %.3g N" % worst)
    return steps, bodies


def stack_at_rest(c, out, steps, bodies, nodes):
    last, stats = steps[max(steps)], sc.statistics(out)
    m = STACK_MASSES
    for what, value, above in (
            ("top on middle", last["body 2 by 1"]["fz"], [2]),
            ("middle on bottom", last["body 1 by 0"]["fz"], [1, 2]),
            ("bottom on floor", last["obstacle 0"]["fz"], [0, 1, 2])):
        expected = GRAVITY * sum(m[b] for b in above)
        rows = [[bodies[s][b] for s in sorted(bodies)] for b in above]
        accel = sum(abs(r[-1]["pz"] - r[-2]["pz"]) /
                    (r[-1]["time"] - r[-2]["time"]) for r in rows)
        tolerance = accel + len(above) * math.sqrt(nodes) * \
            stats[-1]["gradient_norm"] + 1e-10 * expected
        print("%s: %.12g N, weight above %.12g N, tolerance %.3g"
              % (what, value, expected, tolerance))
        c.check(abs(value - expected) <= tolerance, "%s: %.12g N, expected "
                "%.12g N" % (what, value, expected))


def stack_fields(c, out, steps):
    """The field summed over each block's nodes against its rows."""
    last = steps[max(steps)]
    points, fields = read_nodes(last_frame(out))
    for a, (low, high) in STACK_HEIGHTS.items():
        mine = (points[:, 2] >= low) & (points[:, 2] < high)
        expected = [sum(force(last["body %d by %d" % (a, b)])[k]
                        for b in range(3) if b != a) +
                    (last["obstacle 0"]["f" + "xyz"[k]] if a == 0 else 0.0)
                    for k in range(3)]
        compare_sum(c, "block %d" % a, fields["contact_force"][mine], expected)


def block_stack(c, args, work):
    out = run_stack(c, args, work, "np1")
    steps, bodies = stack_balance(c, out)
    stack_at_rest(c, out, steps, bodies, 81)
    stack_fields(c, out, steps)


def block_stack_np2(c, args, work):
    one = contact_rows(run_stack(c, args, work, "np1"))
    out = run_stack(c, args, work, "np2", ranks=2)
    two = contact_rows(out)
    if not c.check(len(one) == len(two), "%d rows on 1 rank, %d on 2"
                   % (len(one), len(two))):
        return
    columns = [k for k in one[0] if k not in ("step", "time", "contact",
                                              "active_contacts")]
    scale = {k: max(abs(r[k]) for r in one) for k in columns}
    force_scale = max(scale[k] for k in columns if k != "max_pressure")
    worst = 0.0
    for x, y in zip(one, two):
        c.check(all(x[k] == y[k] for k in ("step", "contact",
                                           "active_contacts")),
                "rows differ: %s / %s" % (x, y))
        for k in columns:
            s = scale[k] if k == "max_pressure" else force_scale
            worst = max(worst, abs(x[k] - y[k]) / s)
    print("1 against 2 ranks: largest difference %.3g of the largest value"
          % worst)
    c.check(worst <= 1e-10, "2 ranks differ from 1 by %.3g" % worst)
    stack_fields(c, out, by_step(two))


def incline(work, name, end):
    theta = math.radians(30)
    out = os.path.join(work, name)
    text = INCLINE % {"gx": GRAVITY * math.sin(theta),
                      "gy": -GRAVITY * math.cos(theta), "end": end,
                      "out": out}
    return out, sc.write_text(os.path.join(work, name + ".prm"), text)


def friction(c, args, work):
    out, scene = incline(work, "incline", "0.5")
    sc.require_success(c, sc.run(sc.vbe_command(args.vbe, "run", scene), work),
                       "the incline")
    rows = [r for r in contact_rows(out) if r["contact"] == "obstacle 0"]
    mu, slack, worst_sliding = 0.3, 0.0, 0.0
    for prev, row in zip(rows, rows[1:]):
        t = math.hypot(*force(row, "friction_f"))
        bound = mu * math.hypot(*force(prev))
        slack = max(slack, t - bound)
        c.check(t <= bound * (1 + 1e-10), "step %d: friction %.12g > mu x "
                "normal %.12g" % (row["step"], t, bound))
        if row["time"] >= 0.1 - 1e-12:
            worst_sliding = max(worst_sliding, abs(t - bound) / bound)
            c.check(row["friction_fx"] < 0, "step %d: friction %.3g along "
                    "the motion" % (row["step"], row["friction_fx"]))
    print("friction - mu x lagged normal: largest %.3g N/m; while sliding "
          "within %.3g of it" % (slack, worst_sliding))
    c.check(worst_sliding <= 1e-10, "sliding friction differs from mu x "
            "normal by %.3g" % worst_sliding)
    _, fields = read_nodes(last_frame(out))
    compare_sum(c, "friction", fields["friction_force"],
                force(rows[-1], "friction_f"))
    compare_sum(c, "normal", fields["contact_force"], force(rows[-1]))


def resume(c, args, work):
    out, scene = incline(work, "incline", "0.3")
    sets = ["Output/Checkpoint interval=10"]
    sc.require_success(c, sc.run(sc.vbe_command(args.vbe, "run", scene, sets),
                                 work), "the incline")
    copy = os.path.join(work, "resumed")
    shutil.copytree(out, copy)
    older = sorted(os.listdir(os.path.join(copy, "checkpoints")))[0]
    sc.require_success(c, sc.run(sc.vbe_command(
        args.vbe, "run", scene, sets + ["Output/Directory=" + copy],
        ["--resume", os.path.join(copy, "checkpoints", older)]), work),
        "the resumed incline")
    a, b = contact_rows(out), contact_rows(copy)
    worst = 0.0
    for x, y in zip(a, b):
        for k in x:
            if isinstance(x[k], float):
                worst = max(worst, abs(x[k] - y[k]) /
                            max(abs(x[k]), abs(y[k]), 1e-300))
            elif x[k] != y[k]:
                worst = float("inf")
    print("resumed from %s: %d rows, %d uninterrupted, largest relative "
          "difference %.3g" % (older, len(b), len(a), worst))
    c.check(len(a) == len(b) and worst <= 1e-12, "the resumed "
            "contact_forces.csv differs: %d/%d rows, %.3g" % (len(b), len(a),
                                                             worst))


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--case", required=True, choices=[
        "resting_block", "block_stack", "block_stack_np2", "friction",
        "resume"])
    parser.add_argument("--scene", help="the block stack scene")
    parser.add_argument("--mpiexec", default="mpirun")
    args = sc.parse(parser)
    c, work = sc.begin("contact_fields_" + args.case, args)
    {"resting_block": resting_block, "block_stack": block_stack,
     "block_stack_np2": block_stack_np2, "friction": friction,
     "resume": resume}[args.case](c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
