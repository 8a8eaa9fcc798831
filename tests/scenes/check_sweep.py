#!/usr/bin/python3
"""scene_sweep_tiny: `vbe sweep` on a tiny scene measures backward Euler's
order 1 in dt.

A linear-elastic cantilever (4 x 1 x 1 Q1, E = 1e6, nu = 0.3, rho = 1000,
clamped at x = 0) starts undeformed with the smooth bending velocity
v0 = (0, 0, 0.02 x^2) and swings for 0.2 s. The sweep runs dt = 0.04,
0.02, 0.01 with the Sweep section's defaults: the reference is finer only
along the swept axis, dt_ref = 0.01 / 4 = 0.0025 on the same mesh (issue
29: with the mesh refined too, the fitted order was 0.17). Backward
Euler's global error is C dt + O(dt^2), so against that reference
e(dt) ~ C (dt - dt_ref): the order fitted to that model lies near 1 (the
plain log-log slope would be about 1.19, from the reference's own dt).
Checks

  * exit 0; sweep.csv has the reference row (its Time step cell is
    0.0025) and one row per grid point, the axis column, every run
    successful;
  * the L2 errors fall with dt, and the order fitted here from sweep.csv
    (brute-force least squares of log e = log C + log(dt^p - dt_ref^p))
    is within 0.15 of 1 (near 0 if the reference were the same run, near
    2 for a second-order method);
  * sweep.md reports the same order (to 0.01), says what the reference is
    (its dt, that the mesh is the scene's), explains its columns, and each
    of its tables has as many separator cells as header cells;
  * sweep.png exists when /usr/bin/python3 has matplotlib;
  * a malformed Sweep/Axes entry is a one-line error, exit 2.
"""

import math
import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

SCENE = """subsection Mesh
  set Generator arguments = 4, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true
end
subsection Materials
  subsection Material 0
    set Model = linear
    set Young's modulus = 1e6
    set Poisson's ratio = 0.3
    set Density = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 0
end
subsection Loads
  set Gravity = 0, 0, 0
end
subsection Initial conditions
  set Initial velocity = 0; 0; 0.02 * x^2
end
subsection Time
  set Time step = 0.04
  set End time = 0.2
end
subsection Nonlinear solver
  set Tolerance = 1e-10
end
subsection Output
  set Quiet = true
  set Probe points = 1, 0.05, 0.05
end
subsection Sweep
  set Axes = Time/Time step = 0.04, 0.02, 0.01
end
"""


DT_REF = 0.0025


def order(xs, ys, x_ref):
    """p minimizing the squared residuals of log y = log C +
    log(x^p - x_ref^p), by scanning p in steps of 1e-4."""
    def ssr(p):
        m = [math.log(x ** p - x_ref ** p) for x in xs]
        c = sum(math.log(y) - v for y, v in zip(ys, m)) / len(ys)
        return sum((math.log(y) - c - v) ** 2 for y, v in zip(ys, m))
    return min((k * 1e-4 for k in range(1000, 40001)), key=ssr)


def tables_well_formed(c, md):
    """Every markdown table: separator cells = header cells."""
    lines = md.splitlines()
    for i, line in enumerate(lines[:-1]):
        if line.startswith("|") and lines[i + 1].startswith("|---"):
            head = line.strip().strip("|").count("|") + 1
            sep = lines[i + 1].strip().strip("|").count("|") + 1
            c.check(head == sep, "sweep.md table at line %d: %d header "
                    "cells, %d separator cells" % (i + 1, head, sep))


def main():
    args = sc.parse(sc.parser(__doc__))
    vbe = args.vbe
    c, work = sc.begin("scene_sweep_tiny", args)
    scene = sc.write_text(os.path.join(work, "sweep.prm"), SCENE)
    out = os.path.join(work, "out")
    result = sc.run(sc.vbe_command(vbe, "sweep", scene,
                                   ["Output/Directory=" + out]), cwd=work)
    sc.require_success(c, result, "vbe sweep")
    directory = os.path.join(out, "sweep")
    rows = sc.read_csv(sc.require_file(c, os.path.join(directory, "sweep.csv")))
    c.check([r["label"] for r in rows][0] == "reference" and len(rows) == 4,
            "sweep.csv rows: %r" % [r["label"] for r in rows])
    c.check("Time/Time step" in rows[0], "no axis column 'Time/Time step'")
    c.check(rows[0].get("Time/Time step") == DT_REF,
            "reference row: Time step %r, expected %g (0.01 / 4)"
            % (rows[0].get("Time/Time step"), DT_REF))
    runs = rows[1:]
    c.check(all(r["success"] == 1 for r in runs), "a run failed: %r"
            % [(r["label"], r["failure"]) for r in runs])
    dts = [r["Time/Time step"] for r in runs]
    errors = [r["l2_error"] for r in runs]
    c.check(dts == [0.04, 0.02, 0.01], "time steps %r" % dts)
    c.check(all(e > 0 for e in errors) and errors[0] > errors[1] > errors[2],
            "L2 errors %r do not fall with dt" % errors)
    if all(e > 0 for e in errors):
        p = order(dts, errors, DT_REF)
        print("measured order in dt: %.4f (errors %r)" % (p, errors))
        c.check(abs(p - 1) <= 0.15, "order in dt %.3f: not within 0.15 of 1"
                % p)
        md = open(os.path.join(directory, "sweep.md")).read() \
            if os.path.isfile(os.path.join(directory, "sweep.md")) else ""
        first = md.splitlines()[0] if md else ""
        c.check("dt 0.0025 s" in first and "not swept" in first,
                "sweep.md does not say what the reference is: %r" % first)
        c.check("mass-weighted" in md and "relative" in md,
                "sweep.md does not explain its error columns")
        tables_well_formed(c, md)
        fitted = md.split("Fitted orders", 1)[-1] if "Fitted orders" in md else ""
        reported = [line for line in fitted.splitlines()
                    if line.startswith("| Time step |")]
        c.check(bool(reported), "sweep.md has no fitted order of Time step:\n" + md)
        if reported:
            value = float(reported[0].split("|")[5])
            c.check(abs(value - p) < 0.01, "sweep.md order %.4f, here %.4f"
                    % (value, p))
    if sc.has_module("matplotlib"):
        c.check(os.path.isfile(os.path.join(directory, "sweep.png")),
                "sweep.png missing although matplotlib is there")
    bad = sc.run(sc.vbe_command(vbe, "sweep", scene, ["Sweep/Axes=Time step 0.1"]),
                 cwd=work)
    lines = bad.stderr.strip().splitlines()
    c.check(bad.returncode == 2 and len(lines) == 1 and "Sweep/Axes" in lines[0],
            "malformed axes: exit %d, stderr %r" % (bad.returncode, bad.stderr))
    c.finish()


if __name__ == "__main__":
    main()
