#!/usr/bin/python3
"""The cost of the minimum certificate per step against the Newton solve
(issue 25).

    /usr/bin/python3 bench/stability/certificate_cost.py          # 10k and 70k dofs
    /usr/bin/python3 bench/stability/certificate_cost.py --doc-only

The scene: parameters/default.prm (the Neo-Hookean cantilever under
gravity, dynamic, dt = 0.01 s) on Q1 hexahedra of k x (k/5) x (k/5)
cells with a 1 x 0.2 x 0.2 m box, 5 steps, one rank (two assembly
threads), each linear solver with each certificate method: 'never', and
with Check = final 'newton' (MUMPS only: free), 'inertia' and
'eigensolver'. Reported per step: the whole step and the certificate's
own time ('minimum certificate' in timings.txt), the fastest of --repeats
interleaved runs. Writes doc/results/certificate_cost.{json,csv} and the
table between the 'cost' markers of doc/stability.md.
"""
import argparse
import csv
import json
import os
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc", "stability.md")
RESULTS = os.path.join(ROOT, "doc", "results", "certificate_cost.json")
TABLE = os.path.join(ROOT, "doc", "results", "certificate_cost.csv")
SCENE = os.path.join(ROOT, "parameters", "default.prm")
COMMAND = "/usr/bin/python3 bench/stability/certificate_cost.py"
BEGIN = "<!-- cost: begin -->"
END = "<!-- cost: end -->"
STEPS = 5
CHECK = "Nonlinear solver/Minimum certificate/"
CASES = [("cg", "never"), ("cg", "inertia"), ("cg", "eigensolver"),
         ("mumps", "never"), ("mumps", "newton"), ("mumps", "inertia"),
         ("mumps", "eigensolver")]


def run_case(k, solver, method, work):
    sets = ["Mesh/Generator arguments=%d, %d, %d : 0, 0, 0 : 1, 0.2, 0.2 : "
            "true" % (k, k // 5, k // 5),
            "Discretization/Finite element degree=1",
            "Linear solver/Solver=" + solver,
            "Time/End time=%g" % (0.01 * STEPS)]
    if method != "never":
        sets += [CHECK + "Check=final", CHECK + "Method=" + method]
    out = os.path.join(work, "%d_%s_%s" % (k, solver, method))
    rows, timings, rc = vb.run(SCENE, sets, out)
    steps = len(rows) - 1
    return {"rc": rc, "steps": steps,
            "dofs": 3 * (k + 1) * (k // 5 + 1) ** 2,
            "seconds_per_step": timings["total"][1] / max(steps, 1),
            "certificate_per_step":
                timings.get("minimum certificate", (0, 0.0))[1] / max(steps, 1),
            "newton_iterations": sum(int(r["newton_iterations"])
                                     for r in rows[1:]),
            "negative_eigenvalues": [int(r["negative_eigenvalues"])
                                     for r in rows[1:]]}


def write_doc(results):
    lines = [BEGIN, "",
             "Made by `%s` on %s, one rank with two assembly threads, the "
             "fastest of %d interleaved runs; seconds per step (%d steps "
             "of the Q1 cantilever of parameters/default.prm, dynamic, dt = "
             "0.01 s). 'certificate': its own part ('minimum certificate' "
             "in timings.txt); 'newton' is MUMPS only (free by "
             "construction: it reads Newton's factorization)."
             % (COMMAND, results["machine"], results["repeats"], STEPS), "",
             "| dofs | solver | method | s / step | certificate s / step | "
             "vs the step without | negative eigenvalues found |",
             "|---|---|---|---|---|---|---|"]
    for key, r in sorted(results["runs"].items(),
                         key=lambda kv: (kv[1]["dofs"], kv[0])):
        k, solver, method = key.split("/")
        base = results["runs"]["%s/%s/never" % (k, solver)]
        lines.append("| %d | %s | %s | %.3f | %.3f | %+.0f%% | %s |" % (
            r["dofs"], solver, method, r["seconds_per_step"],
            r["certificate_per_step"],
            100 * (r["seconds_per_step"] / base["seconds_per_step"] - 1),
            max(r["negative_eigenvalues"]) if method != "never" else "-"))
    lines += ["", END]
    vb.replace_marked(DOC, BEGIN, END, lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--sizes", default="20,80",
                   help="k of k x k/5 x k/5 cells (20: 1.6k dofs, 44: "
                   "13.5k, 80: 70k)")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--work", default="/tmp/vbe_certificate_cost")
    p.add_argument("--doc-only", action="store_true")
    args = p.parse_args()
    if not args.doc_only:
        results = {"machine": vb.machine_note(), "repeats": args.repeats,
                   "runs": {}}
        for _ in range(args.repeats):
            for k in [int(x) for x in args.sizes.split(",")]:
                for solver, method in CASES:
                    vb.keep_faster(results["runs"],
                                   "%d/%s/%s" % (k, solver, method),
                                   run_case(k, solver, method, args.work))
        with open(RESULTS, "w") as f:
            json.dump(results, f, indent=1)
        with open(TABLE, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["key", "dofs", "seconds_per_step",
                        "certificate_per_step", "newton_iterations"])
            for key, r in sorted(results["runs"].items()):
                w.writerow([key, r["dofs"], r["seconds_per_step"],
                            r["certificate_per_step"], r["newton_iterations"]])
    write_doc(json.load(open(RESULTS)))


if __name__ == "__main__":
    main()
