#!/usr/bin/python3
"""Two routes off a saddle (issue 25): the certificate's escape along the
eigenvector against what each backend does by itself, on the scenes that
have saddles.

    /usr/bin/python3 bench/stability/routes.py
    /usr/bin/python3 bench/stability/routes.py --doc-only

Scenes: parameters/euler_buckling.prm (a perfect column ramped through its
critical load) and parameters/cooks_membrane_slab.prm (N = 16, Q1), both
as shipped (MUMPS, Check = final). Backends: newton (exact Hessian,
energy line search), kinsol (KINSOL line search on the gradient, the
exact Hessian as its Jacobian), rol-tr (ROL's trust region with truncated
CG on the exact Hessian: Steihaug-Toint CG stops at negative curvature and
follows it to the radius) and rol-ls (ROL's line search, Newton-Krylov
direction). Each with Escape budget = 0 (the backend's own route; the
certificate only reports) and with the shipped budget of 10 (the escape).
Reported: whether the run ends on the buckled branch, the accepted steps
certified minima, escapes, iterations, wall time and the final energy.
Writes doc/results/saddle_routes.json and the table between the 'routes'
markers of doc/stability.md.
"""
import argparse
import json
import math
import os
import sys

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc", "stability.md")
RESULTS = os.path.join(ROOT, "doc", "results", "saddle_routes.json")
COMMAND = "/usr/bin/python3 bench/stability/routes.py"
BEGIN = "<!-- routes: begin -->"
END = "<!-- routes: end -->"
NONLINEAR = "Nonlinear solver/"
BACKENDS = {
    "newton": [NONLINEAR + "Backend=newton"],
    "kinsol": [NONLINEAR + "Backend=kinsol"],
    "rol-tr": [NONLINEAR + "Backend=rol", NONLINEAR + "ROL/Step=trust_region"],
    "rol-ls": [NONLINEAR + "Backend=rol", NONLINEAR + "ROL/Step=line_search"],
}
SCENES = {
    # buckled: the top's centre (probe 0) off the axis by more than 1e-6 m
    "euler_buckling": ("euler_buckling.prm", [],
                       lambda p: math.hypot(p["ux"], p["uy"]) > 1e-6),
    # buckled: the loaded corner (probe 0) out of the plane by > 0.1 mm
    # (the flat state's Poisson contraction there: 0.0067 mm)
    "cooks_slab": ("cooks_membrane_slab.prm",
                   ["Mesh/File=" + os.path.join(ROOT, "meshes",
                                                "cooks_membrane_slab_16.msh")],
                   lambda p: abs(p["uz"]) > 0.1),
}


def run_case(scene, backend, budget, work):
    name, sets, buckled = SCENES[scene]
    out = os.path.join(work, "%s_%s_%d" % (scene, backend, budget))
    rows, timings, rc = vb.run(
        os.path.join(ROOT, "parameters", name),
        sets + BACKENDS[backend] +
        [NONLINEAR + "Minimum certificate/Escape budget=%d" % budget], out)
    probes = vb.vt.probes(out, missing_ok=True)
    end = [p for p in probes if p["probe"] == 0]
    steps = rows[1:]
    return {"rc": rc, "steps": len(steps),
            "buckled": bool(end) and buckled(end[-1]),
            "probe_end": end[-1] if end else None,
            "minima": sum(1 for r in steps
                          if int(r["negative_eigenvalues"]) == 0),
            "saddles": sum(1 for r in steps
                           if int(r["negative_eigenvalues"]) > 0),
            "escapes": sum(int(r["saddle_escapes"]) for r in steps),
            "iterations": sum(int(r["newton_iterations"]) for r in steps),
            "retries": sum(int(r["retries"]) for r in steps),
            "energy": float(steps[-1]["potential_final"]) if steps else None,
            "seconds": timings.get("total", (0, 0.0))[1]}


def write_doc(results):
    lines = [BEGIN, "",
             "Made by `%s` on %s, one rank, one run each (wall times are "
             "single runs on a shared machine)." % (COMMAND,
                                                   results["machine"]), "",
             "| scene | backend | escape budget | exit | ends buckled | "
             "certified minima | saddles flagged | escapes | iterations | "
             "dt halvings | E at the end | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for key in sorted(results["runs"]):
        scene, backend, budget = key.split("/")
        r = results["runs"][key]
        lines.append("| %s | %s | %s | %s | %s | %d of %d | %d | %d | %d | "
                     "%d | %s | %.1f |" % (
                         scene, backend, budget, r["rc"],
                         "yes" if r["buckled"] else "no", r["minima"],
                         r["steps"], r["saddles"], r["escapes"],
                         r["iterations"], r["retries"],
                         "%.10g" % r["energy"] if r["energy"] is not None
                         else "-", r["seconds"]))
    lines += ["", END]
    vb.replace_marked(DOC, BEGIN, END, lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--work", default="/tmp/vbe_saddle_routes")
    p.add_argument("--doc-only", action="store_true")
    args = p.parse_args()
    if not args.doc_only:
        results = {"machine": vb.machine_note(), "runs": {}}
        for scene in SCENES:
            for backend in BACKENDS:
                for budget in (0, 10):
                    results["runs"]["%s/%s/%d" % (scene, backend, budget)] = \
                        run_case(scene, backend, budget, args.work)
                    print(scene, backend, budget,
                          results["runs"]["%s/%s/%d" % (scene, backend,
                                                        budget)], flush=True)
        with open(RESULTS, "w") as f:
            json.dump(results, f, indent=1)
    write_doc(json.load(open(RESULTS)))


if __name__ == "__main__":
    main()
