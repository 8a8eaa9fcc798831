#!/usr/bin/python3
"""Runs the Google Benchmark of the cell passes and writes doc/assembly.md.

    /usr/bin/python3 bench/assembly/run.py        (after scripts/build)
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, machine_note  # noqa: E402

BINARY = os.path.join(ROOT, "build", "vbe_assembly_benchmark")
PASSES = ["value", "gradient", "Hessian", "feasible step (limit 1)"]


def main():
    done = subprocess.run([BINARY, "--benchmark_format=json"], check=True,
                          capture_output=True, text=True)
    data = json.loads(done.stdout)
    rows, bandwidth = [], None
    for b in data["benchmarks"]:
        if b["name"].startswith("stream_copy"):
            bandwidth = b["bytes_per_second"]
            continue
        degree, threads, kind = (int(x) for x in b["name"].split("/")[1:4])
        rows.append((degree, kind, threads, b))
    lines = ["# Cell passes: cells per second", "",
             "Made by `/usr/bin/python3 bench/assembly/run.py` (Google Benchmark "
             f"`build/vbe_assembly_benchmark`) on {machine_note()}, one MPI rank. "
             "The bench cantilever with 70k dofs: 80 x 16 x 16 Q1 or 40 x 8 x 8 "
             "Q2 hexahedra, Neo-Hookean + consistent-mass inertia + gravity, at "
             "a small random deformation. Each pass is one call of "
             "`IncrementalPotential::evaluate` (or `max_feasible_step`), "
             "including the MPI reductions and the matrix compress.", "",
             f"Streaming copy bandwidth: {bandwidth / 1e9:.1f} GB/s." if bandwidth else "", "",
             "| element | pass | threads | ms per pass | cells / s | speed-up | memory-traffic bound ms |",
             "|---|---|---|---|---|---|---|"]
    rows.sort(key=lambda r: (r[0], r[1], r[2]))
    single, ratios = {}, []
    for degree, kind, threads, b in rows:
        ms = b["real_time"]
        if threads == 1:
            single[(degree, kind)] = ms
        speedup = single.get((degree, kind), ms) / ms
        # The least a pass must move: the Hessian pass reads and writes
        # every matrix entry once (8 bytes value + 4 index, twice); the
        # others read u and write at most one vector.
        if kind == 2:
            bytes_moved = b["nonzeros"] * 12 * 2
        else:
            bytes_moved = b["dofs"] * 8 * (2 if kind == 0 else 3)
        bound = 1e3 * bytes_moved / bandwidth if bandwidth else float("nan")
        ratios.append(ms / bound)
        lines.append(f"| Q{degree} | {PASSES[kind]} | {threads} | {ms:.2f} | "
                     f"{b['cells_per_second']:.3g} | {speedup:.2f} | {bound:.2f} |")
    lowest = min(ratios)
    q1_hessian = {t: b["real_time"] for d, k, t, b in rows if d == 1 and k == 2}
    hessian_speedup = q1_hessian.get(1, 1.0) / q1_hessian.get(2, 1.0)
    q1_value = {t: b["real_time"] for d, k, t, b in rows if d == 1 and k == 0}
    value_speedup = q1_value.get(1, 1.0) / q1_value.get(2, 1.0)
    lines += ["", "## Reading", "",
              f"The passes take at least {lowest:.0f} times the time that the "
              "bytes they must move would take at the streaming bandwidth "
              "(last column), so they are "
              + ("compute-bound: the work per quadrature point (F, psi, P and, "
                 "in the Hessian pass, the cell matrix: for Neo-Hookean, as "
                 "here, the dim x dim blocks of its compact tangent a I + "
                 "b G [x] G^T + c G (x) G, for other models the contraction "
                 "of the dim^2 x dim^2 tangent) decides their speed. Two "
                 f"threads give {hessian_speedup:.2f}x on the Q1 Hessian pass "
                 f"and {value_speedup:.2f}x on the Q1 value pass; what does "
                 "not run on threads is the copier, which adds each cell's "
                 "entries at their places in the Trilinos matrix's storage "
                 "(found once per pattern) in cell order, so that the sums do "
                 "not depend on the thread count, and the per-pass vector "
                 "import and reductions. Less arithmetic per cell "
                 "(reference gradients kept on affine cells, a vectorized "
                 "kernel: the Debian deal.II is built without SIMD) would "
                 "make them faster, not less memory traffic."
                 if lowest > 5 else
                 "close to memory-bound: fewer bytes per cell is what would "
                 "make them faster."), ""]
    with open(os.path.join(ROOT, "doc", "assembly.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
