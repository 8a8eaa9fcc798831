#!/usr/bin/python3
"""scene_report_lists_terms: the run header and `vbe validate` say what a
scene models, and a run ends with its answer (issue 29, items 1, 5, 7).

A 2D plate (4 x 2 Q1, Neo-Hookean, clamped at x = 0) under a ramped
traction on boundary ids 1 and 3 and gravity g = (0, -3.5), two
quasi-static steps. Checks

  * `vbe validate` and the header of `vbe run` list, one line each, the
    elastic model of material 0 with its E, the traction with its ids
    "1, 3" and its expressions, gravity with the vector "(0, -3.5)", the
    quasi-static (no inertia) line and the clamped ids;
  * without a Gravity line the scene has no gravity, and both say so
    ("gravity: none");
  * the end of the run prints each probe's final displacement, equal to
    the last row of probes.csv to the 6 printed digits;
  * with Output/Quiet = true the run prints exactly one line, where the
    output went;
  * on two ranks with Solver = klu the header says that KLU does not get
    faster with ranks; with cg + amg it does not say so.
"""

import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

SCENE = """set Dimension = 2
subsection Mesh
  set Generator arguments = 4, 2 : 0, 0 : 2, 1 : true
end
subsection Materials
  subsection Material 0
    set Model = neo_hookean
    set Young's modulus = 1e5
    set Poisson's ratio = 0.3
    set Density = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 0
end
subsection Loads
%s  subsection Traction
    set Boundary ids = 1, 3
    set Traction = 0; -2e3*t
  end
end
subsection Time
  set Quasi-static = true
  set Time step = 0.5
  set End time = 1
end
subsection Output
  set Interval = 0
  set Probe points = 2, 0.5; 1, 1
end
"""
GRAVITY = "  set Gravity = 0, -3.5\n"
EXPECTED = [
    "elastic, material 0: neo_hookean, E = 100000 Pa",
    "inertia: none (quasi-static",
    "gravity: g = (0, -3.5) m/s^2",
    "traction on boundary ids 1, 3: t = (0; -2e3*t) N/m^2",
    "constraints: clamped boundary ids 0",
]
PROBE = re.compile(r"^vbe: probe (\d+) \(([^)]*)\): u = \(([^)]*)\) m at t = (\S+)$")


def check_lines(c, what, text, expected):
    lines = [l.strip() for l in text.splitlines()]
    for e in expected:
        c.check(any(l.startswith(e) for l in lines),
                "%s: no line starting with %r in:\n%s" % (what, e, text))


def main():
    p = sc.parser(__doc__)
    p.add_argument("--mpiexec", default="")
    args = sc.parse(p)
    c, work = sc.begin("scene_report_lists_terms", args)
    with_g = sc.write_text(os.path.join(work, "plate.prm"), SCENE % GRAVITY)
    without_g = sc.write_text(os.path.join(work, "plate_no_g.prm"), SCENE % "")

    v = sc.run([args.vbe, "validate", with_g], cwd=work)
    sc.require_success(c, v, "vbe validate")
    check_lines(c, "vbe validate", v.stdout, EXPECTED)
    out, r = sc.run_scene(c, args.vbe, with_g, work, "run")
    check_lines(c, "run header", r.stdout, EXPECTED)

    v = sc.run([args.vbe, "validate", without_g], cwd=work)
    sc.require_success(c, v, "vbe validate (no Gravity line)")
    check_lines(c, "vbe validate (no Gravity line)", v.stdout,
                ["gravity: none"] + EXPECTED[3:])
    c.check("gravity: g" not in v.stdout, "no Gravity line, yet:\n" + v.stdout)

    # The final probe values, against probes.csv.
    last = {}
    for row in sc.read_csv(os.path.join(out, "probes.csv")):
        last[row["probe"]] = row
    printed = [PROBE.match(l) for l in r.stdout.splitlines()]
    printed = [m for m in printed if m]
    c.check(len(printed) == 2, "expected 2 probe lines, got:\n" + r.stdout)
    for m in printed:
        row = last[int(m.group(1))]
        u = [float(x) for x in m.group(3).split(",")]
        c.check(float(m.group(4)) == row["time"], "probe %s: t = %s, probes.csv "
                "%r" % (m.group(1), m.group(4), row["time"]))
        for value, key in zip(u, ("ux", "uy")):
            c.check(sc.close(value, row[key], 5e-6, 1e-300),
                    "probe %s %s: printed %r, probes.csv %r"
                    % (m.group(1), key, value, row[key]))

    _, q = sc.run_scene(c, args.vbe, with_g, work, "quiet", ["Output/Quiet=true"])
    c.check(q.stdout.strip().splitlines() ==
            ["vbe: output in %s/ (open solution.pvd in ParaView)"
             % os.path.join(work, "quiet")],
            "Quiet = true: expected one line, got:\n" + q.stdout)

    if args.mpiexec:
        note = "KLU factorizes on one rank"
        for solver, expect in (("klu", True), ("cg", False)):
            _, m = sc.run_scene(c, args.vbe, with_g, work, "np2_" + solver,
                                ["Linear solver/Solver=" + solver,
                                 "Time/End time=0.5"],
                                ranks=2, mpiexec=args.mpiexec)
            c.check((note in m.stdout) == expect,
                    "2 ranks, %s: the note %r is %s:\n%s"
                    % (solver, note, "missing" if expect else "printed",
                       m.stdout[:2000]))
    c.finish()


if __name__ == "__main__":
    main()
