#!/usr/bin/python3
"""scene_minimal_2d: the shortest 2D scene runs, on defaults that follow
the dimension.

A scene file with only `set Dimension = 2` (and a short end time) must run:
every entry with one value per component (prescribed displacement, initial
displacement and velocity, gravity, the generated bar) defaults to the 2D
form. Checks

  * exit 0 and every step converged;
  * the same run with each of those entries written out explicitly in 2D
    ("0; 0", "0, 0", "10, 1 : 0, 0 : 1, 0.1 : true") gives the same
    statistics.csv and probes.csv to the last printed digit: the defaults
    are exactly those values, not something else that happens to run;
  * a scene without a Gravity line has no load (gravity is off by default,
    doc/loads.md): the bar stays exactly at rest;
  * with `Loads/Gravity = 0, -9.81` gravity acts along -y: the tip of the
    clamped bar moves down (u_y < 0, growing) and does not move sideways
    more than it sags;
  * the parameters.prm copy validates (its defaults are 2D too).
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

SCENE = """set Dimension = 2
subsection Time
  set End time = 0.05
end
subsection Output
  set Quiet = true
  set Interval = 0
  set Probe points = 1, 0.05
end
"""
EXPLICIT = [
    "Mesh/Generator arguments=10, 1 : 0, 0 : 1, 0.1 : true",
    "Boundary conditions/Prescribed displacement=0; 0",
    "Initial conditions/Initial displacement=0; 0",
    "Initial conditions/Initial velocity=0; 0",
    "Loads/Gravity=0, 0",
]


def main():
    args = sc.parse(sc.parser(__doc__))
    c, work = sc.begin("scene_minimal_2d", args)
    scene = sc.write_text(os.path.join(work, "minimal_2d.prm"), SCENE)

    outputs = {}
    for label, sets in (("defaults", []), ("explicit", EXPLICIT),
                        ("gravity", ["Loads/Gravity=0, -9.81"])):
        outputs[label], _ = sc.run_scene(c, args.vbe, scene, work, label, sets)

    stats = sc.statistics(outputs["defaults"])
    c.check(len(stats) == 6, "expected steps 0..5, got %d rows" % len(stats))
    for r in stats[1:]:
        c.check(r["converged"] == 1, "step %s did not converge" % r["step"])

    for name in ("statistics.csv", "probes.csv"):
        rows = {label: sc.read_csv(os.path.join(outputs[label], name))
                for label in ("defaults", "explicit")}
        skip = ("wall_seconds",)
        for a, b in zip(rows["defaults"], rows["explicit"]):
            for key in a:
                if key in skip:
                    continue
                c.check(a[key] == b[key], "%s step %s: %s = %r with the defaults, "
                        "%r with the 2D entries written out"
                        % (name, a.get("step"), key, a[key], b[key]))
        c.check(len(rows["defaults"]) == len(rows["explicit"]),
                "%s: different row counts" % name)

    for r in sc.probes(outputs["defaults"]):
        c.check(r["ux"] == 0 and r["uy"] == 0,
                "step %s: tip u = (%.3g, %.3g) without a Gravity line: "
                "expected exactly 0 (no load)" % (r["step"], r["ux"], r["uy"]))
    tip = sc.probes(outputs["gravity"])
    for a, b in zip(tip, tip[1:]):
        c.check(b["uy"] < 0 and b["uy"] < a["uy"],
                "step %s: tip u_y = %.6g after %.6g: expected negative and "
                "growing (gravity along -y)" % (b["step"], b["uy"], a["uy"]))
        c.check(abs(b["ux"]) <= abs(b["uy"]),
                "step %s: tip |u_x| = %.3g > |u_y| = %.3g"
                % (b["step"], abs(b["ux"]), abs(b["uy"])))
    validate = sc.run([args.vbe, "validate",
                       os.path.join(outputs["defaults"], "parameters.prm")], cwd=work)
    c.check(validate.returncode == 0, "vbe validate on the parameters.prm copy: "
            + validate.stderr.strip())
    c.finish()


if __name__ == "__main__":
    main()
