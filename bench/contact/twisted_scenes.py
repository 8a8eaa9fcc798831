#!/usr/bin/python3
"""The twisted mat and rod (issue 24, doc/contact.md "Self contact"): each
shipped scene as it is and at its ctest's size, measured.

    /usr/bin/python3 bench/contact/twisted_scenes.py
    /usr/bin/python3 bench/contact/twisted_scenes.py --doc-only

Per run: dofs, steps, Newton iterations (of the accepted attempts; per
step before and after the first step with a pair within d_hat, d_hat =
1e-3 of the reference surface's bounding-box diagonal as the scenes set
it), dt halvings, the smallest dt, the first step within d_hat, how many
steps are, the smallest distance, the intersection check of every written
surface by CGAL (build/tests/check_surface_intersections, independent of
vbe's distance code), the wall time and the contact share (the 'surface
contact' section of timings.txt against assembly, line search, linear
setup and solve). Writes doc/results/twisted_scenes.json and the table
between the 'twisted' markers of doc/contact.md.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc", "contact.md")
RESULTS = os.path.join(ROOT, "doc", "results", "twisted_scenes.json")
CGAL = os.path.join(ROOT, "build", "tests", "check_surface_intersections")
COMMAND = "/usr/bin/python3 bench/contact/twisted_scenes.py"
BEGIN = "<!-- twisted: begin -->"
END = "<!-- twisted: end -->"
RUNS = [
    ("contact_mat_twist", "contact_mat_twist.prm", [], 4),
    ("contact_rod_twist", "contact_rod_twist.prm", [], 5),
    ("mat, 10 x 10 x 2 (ctest)", "contact_mat_twist.prm",
     ["Mesh/Generator arguments=10, 10, 2 : -0.5, -0.5, -0.01 : 0.5, 0.5, "
      "0.01 : true"], 1),
    ("rod, 25 x 2 x 2, dt 0.02 s, to 5 s (ctest)", "contact_rod_twist.prm",
     ["Mesh/Generator arguments=25, 2, 2 : 0, -0.01, -0.01 : 1, 0.01, 0.01 "
      ": true", "Time/Time step=0.02", "Time/End time=5"], 2),
]
NEWTON_PARTS = ("assembly", "line search", "linear setup", "linear solve")


def diagonal(path):
    text = open(path).read()
    points = re.search(r'<Points>\s*<DataArray[^>]*>(.*?)</DataArray>', text,
                       re.S)
    xyz = [float(v) for v in points.group(1).split()]
    lo = [min(xyz[d::3]) for d in range(3)]
    hi = [max(xyz[d::3]) for d in range(3)]
    return sum((h - l) ** 2 for l, h in zip(lo, hi)) ** 0.5


def dofs(text):
    m = re.search(r"([0-9,]+) dofs", text)
    return int(m.group(1).replace(",", "")) if m else None


def measure(label, scene, sets, interval, work):
    out = os.path.join(work, re.sub(r"[^a-z0-9]+", "_", label.lower()))
    cmd = vb.vt.vbe_command(vb.VBE, "run",
                            os.path.join(ROOT, "parameters", scene),
                            sets + ["Output/Directory=" + out,
                                    "Output/Interval=%d" % interval])
    done = vb.vt.run(cmd)
    if done.returncode != 0:
        sys.exit("run failed: %s\n%s" % (" ".join(cmd), done.stderr))
    rows = vb.vt.read_rows(os.path.join(out, "statistics.csv"))
    timings = vb.read_timings(os.path.join(out, "timings.txt"))
    files = sorted(glob.glob(os.path.join(out, "contact_surface-*.vtp")))
    d_hat = 1e-3 * diagonal(files[0])
    steps = rows[1:]
    within = [r for r in steps if 0 <= float(r["min_distance"]) < d_hat]
    first = int(within[0]["step"]) if within else None
    before = [int(r["newton_iterations"]) for r in steps
              if first is None or int(r["step"]) < first]
    after = [int(r["newton_iterations"]) for r in steps
             if first is not None and int(r["step"]) >= first]
    cgal = subprocess.run([CGAL] + files, capture_output=True, text=True)
    newton = sum(timings.get(k, (0, 0.0))[1] for k in NEWTON_PARTS)
    return {
        "dofs": dofs(done.stdout + done.stderr),
        "steps": len(steps),
        "newton": sum(before) + sum(after),
        "per_step": [sum(before) / max(len(before), 1),
                     sum(after) / max(len(after), 1)],
        "retries": sum(int(r["retries"]) for r in steps),
        "smallest_dt": min(float(r["dt"]) for r in steps),
        "first_contact_t": float(within[0]["time"]) if within else None,
        "within": len(within),
        "to_the_end": bool(within) and within[-1] is steps[-1],
        "min_distance": min(float(r["min_distance"]) for r in within)
        if within else None,
        "d_hat": d_hat,
        "surfaces": len(files),
        "cgal_clean": cgal.returncode == 0,
        "wall": float(steps[-1]["wall_seconds"]),
        "contact_share": timings.get("surface contact", (0, 0.0))[1] /
        max(newton, 1e-300),
        "minima": sum(1 for r in steps if int(r["negative_eigenvalues"]) == 0),
        "escapes": sum(int(r["saddle_escapes"]) for r in steps),
    }


def write_doc(results):
    lines = [BEGIN, "",
             "Made by `%s` on %s, one rank, one run each." % (
                 COMMAND, results["machine"]), "",
             "| scene | dofs | steps | Newton it. | per step before / after "
             "| retries (dt halvings) | smallest dt [s] | first contact t [s] "
             "| steps within d_hat | min distance [m] | d_hat [m] | CGAL | "
             "certified minima (escapes) | wall s | contact share |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, _, _, _ in RUNS:
        r = results["runs"][label]
        lines.append(
            "| %s | %s | %d | %d | %.1f / %.1f | %d | %.3g | %s | %d%s | "
            "%s | %.3g | %d of %d %s | %d of %d (%d) | %.0f | %.1f%% |" % (
                label, r["dofs"] or "-", r["steps"], r["newton"],
                r["per_step"][0], r["per_step"][1], r["retries"],
                r["smallest_dt"], "%.4g" % r["first_contact_t"]
                if r["first_contact_t"] is not None else "-", r["within"],
                " (to the end)" if r["to_the_end"] else "",
                "%.3g" % r["min_distance"] if r["min_distance"] is not None
                else "-", r["d_hat"], r["surfaces"], r["surfaces"],
                "clean" if r["cgal_clean"] else "INTERSECTING",
                r["minima"], r["steps"], r["escapes"], r["wall"],
                100 * r["contact_share"]))
    lines += ["", END]
    vb.replace_marked(DOC, BEGIN, END, lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--work", default="/tmp/vbe_twisted_scenes")
    p.add_argument("--doc-only", action="store_true")
    args = p.parse_args()
    if not args.doc_only:
        results = {"machine": vb.machine_note(), "runs": {}}
        for label, scene, sets, interval in RUNS:
            results["runs"][label] = measure(label, scene, sets, interval,
                                             args.work)
            print(label, results["runs"][label], flush=True)
        with open(RESULTS, "w") as f:
            json.dump(results, f, indent=1)
    write_doc(json.load(open(RESULTS)))


if __name__ == "__main__":
    main()
