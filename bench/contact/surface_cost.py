#!/usr/bin/python3
"""The cost of contact between bodies per Newton iteration (issue 24).

    /usr/bin/python3 bench/contact/surface_cost.py              # 3 sizes, 5 repeats
    /usr/bin/python3 bench/contact/surface_cost.py --sizes 10,34,110 --repeats 5
    /usr/bin/python3 bench/contact/surface_cost.py --doc-only   # from the json

Runs build/vbe_surface_contact_cost (bench/contact/surface_contact_cost.cc:
two Q1 slabs of n x n x 2 cells, one pressed onto the other, one rank, one
thread) at each size, writes doc/results/surface_contact_cost.json and
.csv, and replaces the part of doc/contact.md between the two 'surface
cost' markers with the table: each part of the surface contact term's work
in ms (the minimum over the repeats), its ratio to the elastic cell
assembly at Hessian level of the same mesh, and the exponent a of
t ~ N^a between the smallest and the largest size (N: surface triangles;
for the parts that work pair by pair also against the active pairs).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc", "contact.md")
RESULTS = os.path.join(ROOT, "doc", "results", "surface_contact_cost.json")
TABLE = os.path.join(ROOT, "doc", "results", "surface_contact_cost.csv")
BINARY = os.path.join(ROOT, "build", "vbe_surface_contact_cost")
COMMAND = "/usr/bin/python3 bench/contact/surface_cost.py"
BEGIN = "<!-- surface cost: begin (written by bench/contact/surface_cost.py) -->"
END = "<!-- surface cost: end -->"

# (key, what it is, the pairs it works on: COUNTS, or None); in the
# order of a Newton iteration.
PARTS = [
    ("gather", "gather the surface positions (the all-reduce)", None),
    ("broad_state", "broad phase: pairs within d_hat at u (spatial hash)", None),
    ("broad_swept", "broad phase: pairs swept by the step (CCD's)", None),
    ("broad_couplings", "broad phase: pairs within 2 d_hat (couplings')", None),
    ("narrow_value_gradient", "narrow phase: distances, barrier, gradient", "candidates"),
    ("narrow_hessian", "narrow phase: ... and the pair Hessians", "candidates"),
    ("ccd_narrow", "CCD: additive CCD of the swept pairs", "swept"),
    ("max_feasible_step", "feasible step (gather, swept broad phase, CCD)", None),
    ("add_rows", "the pairs' rows and 12 x 12 blocks (add_rows)", "pairs"),
    ("add_rows_projected", "... with each block made PSD", "pairs"),
    ("term_value", "term, value level (a line-search trial)", None),
    ("term_hessian", "term, Hessian level", None),
    ("term_hessian_projected", "term, Hessian level, blocks PSD", None),
    ("pattern_holds", "does the Hessian's pattern hold the blocks (pattern_holds)", "pairs"),
    ("add_contribution", "add into the Trilinos gradient and Hessian, compress", "pairs"),
    ("couplings", "couplings(): the entries of the pairs within 2 d_hat", "wide"),
    ("reinit_matrix_widened", "the widened pattern and matrix (reinit_matrix)", None),
    ("reinit_matrix_cells", "(the cells' matrix from the kept pattern)", None),
    ("elastic_value", "elastic + inertia cells: value", None),
    ("elastic_gradient", "elastic + inertia cells: value, gradient", None),
    ("elastic_hessian", "elastic + inertia cells: value, gradient, Hessian", None),
    ("elastic_feasible_step", "elastic cells: feasible step (J > 0)", None),
    ("full_hessian", "the whole potential at Hessian level (cells + term)", None),
]
COUNTS = {
    "pairs": ("active pairs", lambda r: r["active_pairs"]),
    "candidates": ("candidates at u", lambda r: r["candidates_vertex_face"] + r["candidates_edge_edge"]),
    "swept": ("swept candidates", lambda r: r["swept_vertex_face"] + r["swept_edge_edge"]),
    "wide": ("candidates within 2 d_hat",
             lambda r: r["wide_vertex_face"] + r["wide_edge_edge"]),
}
# One Newton iteration: one Hessian-level evaluation, its pattern check
# and addition, one feasible step and one line-search trial.
ITERATION_CONTACT = ("term_hessian", "pattern_holds", "add_contribution",
                     "max_feasible_step", "term_value")
ITERATION_ELASTIC = ("elastic_hessian", "elastic_feasible_step", "elastic_value")
REBUILD = ("couplings", "reinit_matrix_widened")


def run(sizes, repeats):
    if not os.access(BINARY, os.X_OK):
        sys.exit("no %s: flock /tmp/vbe_build.lock ninja -C build "
                 "vbe_surface_contact_cost" % BINARY)
    rows = []
    for n in sizes:
        start = time.time()
        done = subprocess.run([BINARY, "--repeats", str(repeats), str(n)],
                              check=True, capture_output=True, text=True)
        row = json.loads(done.stdout.strip().splitlines()[-1])
        row["seconds"] = time.time() - start
        print("n = %d: %d surface triangles, %d active pairs, %.0f s" % (
            n, row["surface_triangles"], row["active_pairs"], row["seconds"]),
            flush=True)
        rows.append(row)
    return rows


def t(row, key):
    return row[key]["min"]


def total(row, keys):
    return sum(t(row, k) for k in keys)


def exponent(rows, value, size, first=0, last=-1):
    """a of value ~ size^a between rows[first] and rows[last]."""
    a, b = rows[first], rows[last]
    if value(a) <= 0 or value(b) <= 0 or size(a) == size(b):
        return float("nan")
    return math.log(value(b) / value(a)) / math.log(size(b) / size(a))


def write_csv(rows):
    keys = [k for k, _, _ in PARTS]
    with open(TABLE, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["n", "dofs", "cells", "surface_triangles", "active_pairs",
                    "candidates", "swept_candidates", "coupling_entries"] +
                   ["%s_ms" % k for k in keys] +
                   ["iteration_contact_ms", "iteration_elastic_ms", "rebuild_ms"])
        for r in rows:
            w.writerow([r["n"], r["dofs"], r["cells"], r["surface_triangles"],
                        r["active_pairs"],
                        r["candidates_vertex_face"] + r["candidates_edge_edge"],
                        r["swept_vertex_face"] + r["swept_edge_edge"],
                        r["coupling_entries"]] +
                       ["%.4g" % (1e3 * t(r, k)) for k in keys] +
                       ["%.4g" % (1e3 * total(r, ITERATION_CONTACT)),
                        "%.4g" % (1e3 * total(r, ITERATION_ELASTIC)),
                        "%.4g" % (1e3 * total(r, REBUILD))])


def kilo(n):
    return "%.0fk" % (n / 1e3) if n >= 1e3 else "%d" % n


def ms(x):
    x *= 1e3
    return "%.3g" % x if x < 100 else "%.0f" % x


def scaling(rows):
    """The measured growth per part in one sentence: the exponent from the
    second to the last size against what the part works on (the active
    pairs or the surface triangles), beside n log n's over that range."""
    tri = lambda r: r["surface_triangles"]  # noqa: E731
    pairs = COUNTS["pairs"][1]
    a, b = tri(rows[-2]), tri(rows[-1])
    nlogn = 1 + math.log(math.log(b) / math.log(a)) / math.log(b / a)
    cells = ("cells", lambda r: r["cells"])
    triangles = ("triangles", tri)
    groups = [("broad phase", "broad_state", triangles),
              ("swept broad phase", "broad_swept", triangles),
              ("narrow phase with Hessians", "narrow_hessian", COUNTS["candidates"]),
              ("CCD", "ccd_narrow", COUNTS["swept"]),
              ("assembly into the matrix", "add_contribution", COUNTS["pairs"]),
              ("pattern check", "pattern_holds", COUNTS["pairs"]),
              ("PSD projection", "add_rows_projected", COUNTS["pairs"]),
              ("couplings", "couplings", COUNTS["wide"]),
              ("widened pattern", "reinit_matrix_widened", triangles),
              ("elastic assembly", "elastic_hessian", cells)]
    parts = ["%s %.2f (%s)" % (name, exponent(rows, lambda r, k=key: t(r, k), size[1], -2, -1),
                               size[0]) for name, key, size in groups]
    return ("Growth from %s to %s surface triangles, the exponent a of t ~ N^a with N "
            "what the part works on (in brackets): %s. O(n) gives 1 and O(n log n) %.2f over this "
            "range; the active pairs grew as N^%.2f of the triangles (d_hat is fixed "
            "while the cells shrink)." % (
                kilo(a), kilo(b), "; ".join(parts), nlogn,
                exponent(rows, pairs, tri, -2, -1)))


def write_doc(results):
    rows = sorted(results["rows"], key=lambda r: r["surface_triangles"])
    tri = lambda r: r["surface_triangles"]  # noqa: E731
    pairs = lambda r: r["active_pairs"]  # noqa: E731
    L = [BEGIN, "",
         "Made by `%s --sizes %s --repeats %d` on %s (load average %.1f "
         "when it started), one MPI rank, one "
         "thread; each part once untimed, then the minimum of %d runs "
         "(medians in `doc/results/surface_contact_cost.json`, the table as "
         "csv beside it). Two Neo-Hookean Q1 slabs of n x n x 2 cells, the "
         "top one ([0.05, 0.95]^2, its vertices between the bottom's) pressed "
         "to 0.5 d_hat above the bottom one ([0, 1]^2) with every dof "
         "wrinkled by +-0.2 d_hat, d_hat = 1e-3 of the diagonal "
         "(%.3g m, the same at every size), Between bodies, no clamp; the "
         "step of the CCD moves the top slab 0.4 d_hat down with +-0.2 d_hat "
         "on every dof (the CCD cuts it). ms, and in brackets the ratio to "
         "the elastic + inertia cell assembly at Hessian level of the same "
         "mesh; a: the exponent of t ~ N^a from one size to the next, N the "
         "surface triangles (last column: N the pairs the part works on, "
         "named)." % (
             COMMAND, ",".join(str(r["n"]) for r in rows), results["repeats"],
             results["machine"], results.get("load_average", float("nan")),
             results["repeats"], rows[0]["d_hat"]),
         ""]
    # a between each pair of neighbouring sizes against the triangles, and
    # from the second size to the last against the active pairs.
    steps = list(zip(range(len(rows) - 1), range(1, len(rows))))
    head = "| | " + " | ".join("n = %d" % r["n"] for r in rows) + " | " + " | ".join(
        "a, %s to %s" % (kilo(tri(rows[i])), kilo(tri(rows[j]))) for i, j in steps) + \
        " | a vs its pairs, %s to %s |" % (kilo(tri(rows[-2])), kilo(tri(rows[-1])))
    L += [head, "|---" * (len(rows) + len(steps) + 2) + "|"]

    def slopes(f):
        return " | ".join("%.2f" % exponent(rows, f, tri, i, j) for i, j in steps)

    def count(label, f):
        L.append("| %s | %s | %s | |" % (
            label, " | ".join("%d" % f(r) for r in rows), slopes(f)))
    count("surface triangles", tri)
    count("dofs", lambda r: r["dofs"])
    count("active pairs (within d_hat)", pairs)
    count("candidates at u: vertex-face + edge-edge",
          lambda r: r["candidates_vertex_face"] + r["candidates_edge_edge"])
    count("candidates swept by the step",
          lambda r: r["swept_vertex_face"] + r["swept_edge_edge"])
    count("coupling entries (2 d_hat)", lambda r: r["coupling_entries"])
    count("Hessian nonzeros, cells", lambda r: r["nonzeros_cells"])
    count("Hessian nonzeros, widened", lambda r: r["nonzeros_widened"])
    if "peak_memory_mb_before_couplings" in rows[0]:
        count("peak memory before couplings() [MB]",
              lambda r: r["peak_memory_mb_before_couplings"])
        count("peak memory after couplings() [MB]",
              lambda r: r["peak_memory_mb_after_couplings"])

    def timed(label, f, per_pair):
        cells = " | ".join("%s (%.2g)" % (ms(f(r)), f(r) / t(r, "elastic_hessian"))
                           for r in rows)
        a_pairs = "%.2f (%s)" % (exponent(rows, f, COUNTS[per_pair][1], -2, -1),
                                 COUNTS[per_pair][0]) if per_pair else ""
        L.append("| %s | %s | %s | %s |" % (label, cells, slopes(f), a_pairs))
    for key, label, per_pair in PARTS:
        timed(label + " [ms]", lambda r, k=key: t(r, k), per_pair)
    timed("**contact per Newton iteration** (%s) [ms]" % " + ".join(ITERATION_CONTACT),
          lambda r: total(r, ITERATION_CONTACT), None)
    timed("elastic per Newton iteration (%s) [ms]" % " + ".join(ITERATION_ELASTIC),
          lambda r: total(r, ITERATION_ELASTIC), None)
    timed("**a sparsity rebuild** (%s) [ms]" % " + ".join(REBUILD),
          lambda r: total(r, REBUILD), None)
    L.append("")
    share = ", ".join("%.0f%%" % (100 * total(r, ITERATION_CONTACT) /
                                 (total(r, ITERATION_CONTACT) + total(r, ITERATION_ELASTIC)))
                      for r in rows)
    L += ["Contact's share of an iteration's evaluations (without the linear "
          "solve): %s at n = %s." % (share, ", ".join(str(r["n"]) for r in rows)), "",
          scaling(rows), "",
          "Times of impact of the step: %s; smallest distance %s m." % (
              ", ".join("%.3g" % r["time_of_impact"] for r in rows),
              ", ".join("%.3g" % r["min_distance"] for r in rows)), "",
          END]
    vb.replace_marked(DOC, BEGIN, END, L)
    print("wrote doc/contact.md")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="10,34,110",
                        help="n of the n x n x 2 slabs (default: about 1k, 10k "
                             "and 100k surface triangles)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--doc-only", action="store_true")
    args = parser.parse_args()
    if args.doc_only:
        with open(RESULTS) as f:
            results = json.load(f)
    else:
        sizes = [int(s) for s in args.sizes.split(",")]
        results = {"machine": vb.machine_note(), "ranks": 1, "threads": 1,
                   "load_average": os.getloadavg()[0],
                   "repeats": args.repeats, "command": "%s --sizes %s --repeats %d" % (
                       COMMAND, args.sizes, args.repeats),
                   "rows": run(sizes, args.repeats)}
        os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
        with open(RESULTS, "w") as f:
            json.dump(results, f, indent=1)
        write_csv(results["rows"])
    write_doc(results)


if __name__ == "__main__":
    main()
