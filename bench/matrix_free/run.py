#!/usr/bin/python3
"""Matrix-free Newton against the assembled Hessian (issue 28).

    /usr/bin/python3 bench/matrix_free/run.py            (after scripts/build)
    /usr/bin/python3 bench/matrix_free/run.py --quick    (70k and 526k only)
    /usr/bin/python3 bench/matrix_free/run.py --products (part 1 only)

1. The tangent's product H v (build/vbe_tangent_throughput): matrix-free
   against the sparse matrix, Q2 to Q4, on one core and on two threads;
   dofs per second and the bytes per dof each holds for the product.
2. The Q2 bench cantilever (bench/performance/cantilever.prm: Neo-Hookean,
   gravity, dt = 0.01 s, |g| <= 1e-8 |g_0|, 3 steps) at 70k, 526k, 4M and
   10.5M dofs on two ranks of one thread (vbe's recommended way on this
   machine): matrix-free against today's assembled Hessian with its
   p-multigrid (Solver = cg, Preconditioner = pmg), and FEniCSx (CG + GAMG,
   mpirun -np 2, the same problem: bench/performance/fenicsx_cantilever.py)
   where it fits; seconds per step over all steps (the first included),
   peak RSS summed over the ranks, CG iterations per Newton iteration.
3. The Q1 correction's ML cycles (P-multigrid coarse cycles 1, 2, 3) at
   526k dofs, matrix-free (--cycles runs only this part).
4. Q2, Q3 and Q4 at equal cost (--degrees runs only this part): the
   cantilever at rest under gravity, tip error against a Q4 reference
   against the seconds of the step.

Writes doc/matrix_free.md, doc/matrix_free_degrees.png and
doc/results/matrix_free.json.
"""
import argparse
import json
import os
import resource
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, machine_note, vt  # noqa: E402

SCENE = os.path.join(ROOT, "bench", "performance", "cantilever.prm")
PEER = os.path.join(ROOT, "bench", "performance", "fenicsx_cantilever.py")
THROUGHPUT = os.path.join(os.path.dirname(VBE), "vbe_tangent_throughput")
DOC = os.path.join(ROOT, "doc", "matrix_free.md")
PLOT = os.path.join(ROOT, "doc", "matrix_free_degrees.png")
RESULTS = os.path.join(ROOT, "doc", "results", "matrix_free.json")
# (degree, cells along for the matrix-free product, for the matrix): about
# 1M dofs; the Q3 and Q4 matrices at about 230k (their storage at 1M dofs
# would be 4-7 GB; a sparse product's dofs/s do not depend on the size once
# it is far out of cache).
PRODUCT_SIZES = ((2, 100, 100), (3, 65, 40), (4, 50, 30))


def dofs_of(k, degree=2):
    n = degree * k
    return 3 * (5 * n + 1) * (n + 1) ** 2


def product(degree, along, mode, threads):
    env = dict(os.environ, DEAL_II_NUM_THREADS=str(threads))
    import subprocess
    done = subprocess.run([THROUGHPUT, str(degree), str(along), "10", mode],
                          capture_output=True, text=True, env=env, timeout=3600)
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1:]}
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result["threads"] = threads
    return result


def mesh_sets(k):
    """5k x k x k cells as the uniform refinement of the coarsest box that
    refines to them (5 x 1 x 1 refined log2(k) times for k a power of two;
    55 x 11 x 11 refined twice for k = 44): the same mesh, with the
    hierarchy the matrix-free multigrid's mesh levels go down."""
    r = 0
    while k % (2 ** (r + 1)) == 0:
        r += 1
    c = k // 2 ** r
    return [f"Mesh/Generator arguments={5 * c}, {c}, {c} : 0, 0, 0 : 1, 0.2, 0.2 : true",
            f"Mesh/Global refinements={r}"]


def run_vbe(k, matrix_free, out_dir, memory_limit=None, extra=(), degree=2,
            mesh_levels=True):
    sets = list(extra) + ([f"Discretization/Memory limit={memory_limit}"]
            if memory_limit else []) + mesh_sets(k) + [
            "Linear solver/Matrix free mesh levels=" + (
                "true" if mesh_levels else "false"),
            f"Discretization/Finite element degree={degree}",
            "Discretization/Assembly threads=1",
            "Linear solver/Solver=cg", "Linear solver/Preconditioner=pmg",
            "Linear solver/Matrix free=" + ("on" if matrix_free else "off"),
            f"Output/Directory={out_dir}"]
    # Each rank's peak RSS appended to one file: on stderr the two ranks'
    # lines can interleave character by character.
    rss_file = out_dir.rstrip("/") + ".rss"
    if os.path.exists(rss_file):
        os.remove(rss_file)
    command = vt.on_ranks(["/usr/bin/time", "-a", "-o", rss_file, "-f",
                           "peak_rss_kb %M"] +
                          vt.vbe_command(VBE, "run", SCENE, sets), 2)
    done = vt.run(command, ROOT, timeout=4 * 3600, echo=True)
    if done.returncode != 0:
        return {"rc": done.returncode,
                "error": (done.stderr or done.stdout).strip().splitlines()[-3:]}
    with open(rss_file) as f:
        rss_lines = [l for l in f if l.startswith("peak_rss_kb")]
    if len(rss_lines) != 2:
        return {"rc": -1, "error": ["peak RSS of %d ranks" % len(rss_lines)]}
    rss = sum(int(l.split()[1]) for l in rss_lines)
    rows = vt.read_rows(os.path.join(out_dir, "statistics.csv"))
    wall = [float(r["wall_seconds"]) for r in rows]
    steps = rows[1:]
    newton = sum(int(r["newton_iterations"]) for r in steps)
    linear = sum(int(r["linear_iterations"]) for r in steps)
    probes = vt.read_rows(os.path.join(out_dir, "probes.csv"))
    return {"rc": 0, "dofs": dofs_of(k, degree),
            "tip_uz": float(probes[-1]["uz"]),
            "seconds_per_step": (wall[-1] - wall[0]) / len(steps),
            "newton": newton, "linear": linear,
            "cg_per_newton": linear / max(newton, 1),
            "peak_rss_bytes": rss * 1024,
            "rss_per_dof": rss * 1024 / dofs_of(k, degree)}


def run_peer(k):
    command = vt.on_ranks(["/usr/bin/python3", PEER, "--k", str(k),
                           "--degree", "2", "--steps", "3", "--rtol", "1e-8"], 2)
    done = vt.run(command, ROOT, timeout=4 * 3600, echo=True)
    lines = [l for l in done.stdout.splitlines() if l.startswith("{")]
    if done.returncode != 0 or not lines:
        return {"rc": done.returncode or 1,
                "error": (done.stderr or done.stdout).strip().splitlines()[-3:]}
    r = json.loads(lines[-1])
    times = r["seconds_per_step"]
    return {"rc": 0, "dofs": r["dofs"],
            "seconds_per_step": sum(times) / len(times),
            "newton": sum(r["newton_iterations"]),
            "peak_rss_bytes": r["peak_rss_mb"] * 2 ** 20,
            "rss_per_dof": r["peak_rss_mb"] * 2 ** 20 / r["dofs"]}


def fmt(x, spec):
    return format(x, spec) if isinstance(x, (int, float)) else "-"


def target_lines(results):
    """The issue's matrix-free targets against what results measured
    (also written into doc/performance.md by bench/performance/report.py)."""
    steps = {row["dofs"]: row for row in results["steps"]}

    def ok(row, label):
        r = row.get(label) if row else None
        return r if r and not r.get("rc") else None

    lines = ["| target | measured | met |", "|---|---|---|"]
    row = steps.get(dofs_of(16))
    mf, asm = ok(row, "matrix_free"), ok(row, "assembled")
    if mf and asm:
        speedup = asm["seconds_per_step"] / mf["seconds_per_step"]
        lines.append("| 526k Q2 dofs: matrix-free >= 2x faster per step than "
                     "the assembled pmg | %.2fx (%.3g s against %.3g s) | %s |"
                     % (speedup, mf["seconds_per_step"], asm["seconds_per_step"],
                        "yes" if speedup >= 2 else "no"))
        lines.append("| 526k Q2 dofs: peak RSS <= 1.5 kB/dof | %.0f bytes/dof "
                     "(assembled: %.0f) | %s |" % (
                         mf["rss_per_dof"], asm["rss_per_dof"],
                         "yes" if mf["rss_per_dof"] <= 1500 else "no"))
    big = [r for r in results["steps"] if r["dofs"] >= 10e6]
    for row in big:
        mf = ok(row, "matrix_free")
        lines.append("| >= 10M Q2 dofs complete 3 steps | %s | %s |" % (
            "%d dofs: %.3g s/step, %.1f GB peak RSS (%.0f bytes/dof)" % (
                row["dofs"], mf["seconds_per_step"], mf["peak_rss_bytes"] / 1e9,
                mf["rss_per_dof"]) if mf else "failed", "yes" if mf else "no"))
    its = [(r["dofs"], ok(r, "matrix_free")["cg_per_newton"])
           for r in results["steps"] if ok(r, "matrix_free")]
    if len(its) >= 2:
        spread = max(i for _, i in its) / min(i for _, i in its)
        lines.append("| CG its per Newton it within 30%% from 70k to 10M | %s "
                     "(largest / smallest %.2f) | %s |" % (
                         ", ".join("%.1f at %s" % (i, f"{n:,}") for n, i in its),
                         spread, "yes" if spread <= 1.3 else "no"))
    practical = degree_practical(results.get("degrees") or [])
    if practical:
        lines.append(practical)
    return lines


def richardson(rows):
    """The tip deflection extrapolated from Q4 on the three finest meshes
    (u_k = u* + C h^r, h = 1/k: three equations for u*, C and r), the
    rate r, and the reference run's own error estimate |u_ref - u*| / |u*|;
    None where the three do not converge monotonically."""
    q4 = sorted((r["k"], r["tip_uz"]) for r in rows
                if not r.get("rc") and r["degree"] == REFERENCE[0])
    if len(q4) < 3 or q4[-1][0] != REFERENCE[1]:
        return None
    (k1, u1), (k2, u2), (k3, u3) = q4[-3:]
    h1, h2, h3 = 1.0 / k1, 1.0 / k2, 1.0 / k3
    if (u1 - u2) * (u2 - u3) <= 0:
        return None
    ratio = (u1 - u2) / (u2 - u3)
    f = lambda r: (h1 ** r - h2 ** r) / (h2 ** r - h3 ** r) - ratio
    lo, hi = 0.1, 20.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    r = 0.5 * (lo + hi)
    limit = u3 - (u2 - u3) * h3 ** r / (h2 ** r - h3 ** r)
    return limit, r, abs(u3 - limit) / abs(limit)


def degree_errors(rows):
    """(degree, seconds, relative tip error, dofs) of each run but the
    reference, against the extrapolated deflection, or [] without one."""
    extrapolated = richardson(rows)
    if not extrapolated:
        return []
    limit = extrapolated[0]
    return [(r["degree"], r["seconds_per_step"],
             abs(r["tip_uz"] - limit) / abs(limit), r["dofs"])
            for r in rows if not r.get("rc") and (r["degree"], r["k"]) != REFERENCE]


def time_to_reach(runs, p, error):
    """The seconds degree @p p needs for @p error: interpolated in log-log
    between the two of its runs that bracket it, extrapolated along its
    last two runs by at most a quarter of their error ratio below the
    finest; None beyond; (seconds, 'at most') where its coarsest run is
    already better."""
    import math
    pts = sorted((t, e) for d, t, e, _ in runs if d == p)
    if len(pts) < 2:
        return None
    if pts[0][1] <= error:
        return pts[0][0], "at most"
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 >= error >= e1:
            x = math.log(error / e0) / math.log(e1 / e0)
            return math.exp(math.log(t0) + x * math.log(t1 / t0)), ""
    (t0, e0), (t1, e1) = pts[-2:]
    if e1 >= e0 or error < e1 * (e1 / e0) ** 0.25:
        return None
    x = math.log(error / e0) / math.log(e1 / e0)
    return math.exp(math.log(t0) + x * math.log(t1 / t0)), "extrapolated"


def degree_practical(rows):
    """The target line: the seconds Q3 and Q4 need for the error of Q2's
    finest run."""
    runs = degree_errors(rows)
    q2 = [r for r in runs if r[0] == 2]
    if not q2:
        return None
    finest = min(q2, key=lambda r: r[2])
    cells, cheaper = [], False
    for p in (3, 4):
        reached = time_to_reach(runs, p, finest[2])
        if reached:
            cheaper = cheaper or reached[0] < finest[1]
            cells.append("Q%d %.3g s%s" % (p, reached[0], " (%s)" % reached[1]
                                           if reached[1] else ""))
        else:
            cells.append("Q%d beyond its meshes" % p)
    return ("| Q3 and Q4 practical (tip error against Q2 at equal cost) | "
            "for Q2's smallest error, %.1e in %.3g s: %s | %s |" % (
                finest[2], finest[1], ", ".join(cells),
                "yes" if cheaper else "no"))


def reading_lines(results):
    """What the tables say, computed from them where they can say it."""
    def get(k, label):
        for row in results["steps"]:
            r = row.get(label)
            if row["k"] == k and r and not r.get("rc"):
                return r
        return None

    def prod(degree, mode, threads=1):
        for r in results["products"]:
            if (r.get("degree"), r.get("mode"), r.get("threads")) == (
                    degree, mode, threads):
                return r
        return None

    lines = ["## Reading", ""]
    for k in (8, 16):
        mf, asm, fx = get(k, "matrix_free"), get(k, "assembled"), get(k, "fenicsx")
        if mf and asm and fx:
            lines.append(
                "- %s dofs: matrix-free takes %.2f of the assembled Hessian's "
                "time per step and %.2f of FEniCSx's%s on the same two cores; "
                "its peak RSS is %.2f of the assembled path's." % (
                    f"{mf['dofs']:,}", mf["seconds_per_step"] / asm["seconds_per_step"],
                    mf["seconds_per_step"] / fx["seconds_per_step"],
                    " (its earlier run: wall times here vary by 20-30% between "
                    "rounds)" if fx.get("earlier_run") else "",
                    mf["peak_rss_bytes"] / asm["peak_rss_bytes"]))
    pairs = [(get(k, "matrix_free"), get(k, "one_mesh")) for k in (8, 16, 32, 44)]
    pairs = [(a, b) for a, b in pairs if a and b]
    if pairs:
        lines.append(
            "- The mesh levels against the levels on the mesh only "
            "(`Matrix free mesh levels = false`): time per step %s; peak "
            "RSS %s. What they save is ML's setup on the Q1 matrix of the "
            "whole mesh and that matrix; what they add is the smoothing on "
            "the coarser meshes at Q2 (an eighth of the cells each)." % (
                ", ".join("%.2fx at %s" % (a["seconds_per_step"] /
                                           b["seconds_per_step"],
                                           f"{a['dofs']:,}") for a, b in pairs),
                ", ".join("%.2fx" % (a["peak_rss_bytes"] / b["peak_rss_bytes"])
                          for a, b in pairs)))
    q = {d: (prod(d, "matrix_free"), prod(d, "matrix")) for d in (2, 3, 4)}
    if all(a and b for a, b in q.values()):
        a2, b2 = q[2]
        lines.append(
            "- Where the time went: the setup of a Newton iteration. Caching "
            "the tangent at 1M Q2 dofs takes %.2f s where assembling the "
            "matrix takes %.1f s (one thread), while one product is %.2fx "
            "as fast as the sparse one (%.3g against %.3g dofs/s). At Q3 and "
            "Q4 the product "
            "itself is %.1fx and %.1fx faster than the sparse one, and reads "
            "%.0fx and %.0fx fewer bytes." % (
                a2["setup_seconds"], b2["setup_seconds"],
                a2["dofs_per_second"] / b2["dofs_per_second"],
                a2["dofs_per_second"], b2["dofs_per_second"],
                q[3][0]["dofs_per_second"] / q[3][1]["dofs_per_second"],
                q[4][0]["dofs_per_second"] / q[4][1]["dofs_per_second"],
                q[3][1]["bytes_per_dof"] / q[3][0]["bytes_per_dof"],
                q[4][1]["bytes_per_dof"] / q[4][0]["bytes_per_dof"]))
        lines.append(
            "- What limits the product: arithmetic, not memory. At the "
            "streaming bandwidth of doc/assembly.md (34.8 GB/s) its %.0f "
            "bytes per dof would allow %.2g dofs/s, %.0fx what it reaches. "
            "Per quadrature point the Neo-Hookean cache (G = F^-T, a, b, c) "
            "costs two 3 x 3 products and a trace, about 70 multiply-adds, "
            "besides the sum factorization's interpolation of grad v and "
            "integration back, on two-wide vectors: Debian's deal.II is "
            "built for SSE2, so VectorizedArray<double> has 2 lanes here "
            "where Davydov et al. (IJNME 2020) had 8 (AVX-512); and "
            "MatrixFree's loops run on "
            "one thread: deal.II 9.4 turns its task-parallel loops off when "
            "built with oneTBB (DEAL_II_TBB_WITH_ONEAPI, Debian's build; "
            "matrix_free.templates.h), hence the same products per second "
            "with two threads, and the second core is reached by a second "
            "rank." % (
                a2["bytes_per_dof"], 34.8e9 / a2["bytes_per_dof"],
                34.8e9 / a2["bytes_per_dof"] / a2["dofs_per_second"]))
    mf, big = get(16, "matrix_free"), get(32, "matrix_free")
    if mf:
        lines.append(
            "- Memory (target <= 1.5 kB/dof at 526k: %s, %.2f kB/dof%s). "
            "The matrix-free path holds no matrix of the Q_p pattern (the "
            "mass is applied matrix-free, and the cells' sparsity pattern is "
            "made only where a matrix is assembled). Peak RSS is summed over "
            "the ranks, so each rank counts the shared pages of the "
            "libraries it touched: 0.17 GB per rank at 526k (`Shared_Clean` "
            "of /proc/PID/smaps_rollup mid-solve), %.2f kB/dof of the figure "
            "at this size. The heap at its peak, per rank (heaptrack, "
            "`mpirun -np 2 heaptrack build/vbe run "
            "bench/performance/cantilever.prm` with this bench's settings at "
            "526k), went from 452 MB (levels on the mesh only) to 352 MB "
            "with the mesh levels and then to 202 MB (the larger rank; 195 "
            "the other): the compact tangent cache (%.2f kB/dof at Q2; 30 "
            "MB per rank over all levels, from 116), the caches and CG's "
            "pooled vectors freed when a minimization ends (the peak had "
            "been the output written on top of them), one MatrixFree object "
            "per discretization shared by the energy, the mass and the "
            "Hessian (two copies of the dof indices and mapping data fewer), "
            "no fine Q1 level where the coarser meshes replace it, and "
            "smaller bookkeeping. After that measurement the coarser meshes "
            "became fully distributed triangulations made from descriptions "
            "of the coarsened mesh, instead of p4est copies of the finer "
            "meshes, which keep the finer meshes' storage (15 MB per rank at "
            "the peak). The peak is in the solve: the tangent caches 30 MB, "
            "the level vectors of deal.II's Multigrid, Chebyshev smoothers "
            "and CG (about 12 of the Q2 size) 25 MB, then the Newton "
            "solver's, time integrator's and scene's Trilinos vectors, the "
            "MatrixFree objects, p4est and the dof handlers.%s" % (
                "met" if mf["rss_per_dof"] <= 1500 else "not met",
                mf["rss_per_dof"] / 1e3,
                "; %.2f at %s dofs" % (big["rss_per_dof"] / 1e3,
                                        f"{big['dofs']:,}") if big else "",
                2 * 0.17e9 / dofs_of(16) / 1e3,
                (prod(2, "matrix_free") or {}).get("bytes_per_dof", 0) / 1e3,
                "" if mf["rss_per_dof"] <= 1500 else
                " The rest of the way to 1.5 kB/dof at this size is %.0f MB "
                "per rank; single-precision multigrid levels would halve the "
                "level vectors." % (
                    (mf["rss_per_dof"] - 1500) * dofs_of(16) / 2 / 1e6)))
    huge = get(44, "matrix_free")
    if huge:
        lines.append(
            "- %s dofs on this 24 GB machine: 3 steps in %.3g s each, %.1f "
            "GB peak RSS (%.2f kB/dof), with `Matrix free = on` (the memory "
            "guard estimates `auto` as assembled, 44 GB per rank here)." % (
                f"{huge['dofs']:,}", huge["seconds_per_step"],
                huge["peak_rss_bytes"] / 1e9, huge["rss_per_dof"] / 1e3))
    its = [(r["dofs"], r["matrix_free"]["cg_per_newton"]) for r in results["steps"]
           if r.get("matrix_free") and not r["matrix_free"].get("rc")]
    cycles = {c["cycles"]: c for c in results.get("cycles", []) if not c.get("rc")}
    if len(its) >= 2:
        spread = max(i for _, i in its) / min(i for _, i in its)
        text = ("- CG iterations per Newton iteration: %s (largest / "
                "smallest %.2f, 30%% target: %s). " % (
                    ", ".join("%.1f at %s" % (i, f"{n:,}") for n, i in its),
                    spread, "met" if spread <= 1.3 else "not met"))
        one = [(r["dofs"], r["one_mesh"]["cg_per_newton"])
               for r in results["steps"]
               if r.get("one_mesh") and not r["one_mesh"].get("rc")]
        text += ("These are with the mesh levels (the default): the "
                 "coarsest problem is the coarse mesh's at every size (5 x "
                 "1 x 1 cells; 55 x 11 x 11 for 10.5M), so what is left to "
                 "vary is the Eisenstat-Walker tolerances. ")
        if one:
            text += ("With the levels on the mesh only they were %s "
                     "(largest / smallest %.2f). " % (
                         ", ".join("%.1f at %s" % (i, f"{n:,}") for n, i in one),
                         max(i for _, i in one) / min(i for _, i in one)))
        if 1 in cycles and 2 in cycles:
            text += ("There the Q1 correction is `P-multigrid coarse cycles` ML "
                     "V-cycles (default 2): at 526k one cycle took %.1f CG "
                     "iterations and %.3g s per step, two %.1f and %.3g s%s "
                     "(table above); with one cycle the counts grew 1.6x "
                     "from 70k to 4M (stop 38). " % (
                         cycles[1]["cg_per_newton"], cycles[1]["seconds_per_step"],
                         cycles[2]["cg_per_newton"], cycles[2]["seconds_per_step"],
                         ", three %.1f and %.3g s" % (
                             cycles[3]["cg_per_newton"],
                             cycles[3]["seconds_per_step"]) if 3 in cycles else ""))
        text += ("Those counts are ML's on the growing Q1 level, and "
                 "sensitive at the 15% level: the Q1 matrix summed from the "
                 "cache instead of made column by column (the same operator "
                 "to round-off) took the 4M run's 3 steps from 41 CG "
                 "iterations to 35 and the 10M run's from 42 to 36 (stop "
                 "40), presumably through ML's aggregation, whose drop test "
                 "and ties on this structured mesh are decided at that "
                 "level.")
        lines.append(text)
    return lines


# Q2, Q3 and Q4 at equal cost: the bench cantilever brought to rest under
# gravity in one step of dt = 1 s (the mass weight rho h^2 / (E dt^2) is
# below 1e-3 of the stiffness: nearly the static sag, about a third of the
# length, so Newton takes its large-deflection iterations), matrix-free.
# Error: the tip deflection against Q4 on the finest mesh (REFERENCE),
# with |g| <= 1e-11 |g_0| so that the solver's error is far below the
# smallest discretization error (one Newton iteration more than 1e-8,
# which already moved the tip by 1e-12 only).
DEGREE_MESHES = {2: (2, 4, 8, 16), 3: (2, 4, 8), 4: (1, 2, 4, 8)}
REFERENCE = (4, 12)
STATIC = ["Time/Time step=1", "Time/End time=1",
          "Nonlinear solver/Tolerance=1e-11"]


def run_degrees(work):
    rows = []
    runs = [(p, k) for p, ks in DEGREE_MESHES.items() for k in ks] + [REFERENCE]
    for p, k in runs:
        row = run_vbe(k, True, os.path.join(work, "p%dk%d" % (p, k)),
                      extra=STATIC, degree=p)
        row.update(degree=p, k=k)
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def degree_lines(rows):
    extrapolated = richardson(rows)
    if not extrapolated:
        return ["No extrapolated reference (failed or non-monotone Q4 runs): "
                "%s" % [r for r in rows if r.get("rc")]]
    limit, rate, own = extrapolated
    lines = ["Reference: the Richardson extrapolation of the three finest Q4 "
             "runs, u_z = %.8f m (observed rate h^%.2f; the finest run's own "
             "error is %.1e of it). The rate is that of the clamped edges' "
             "singularity, not of the degree, so every degree converges "
             "alike and the higher ones win by their constant." % (
                 limit, rate, own), "",
             "| degree | cells | dofs | s/step | Newton its | CG its / Newton it "
             "| tip u_z m | relative error |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        cells = "%d x %d x %d" % (5 * r["k"], r["k"], r["k"])
        if r.get("rc"):
            lines.append("| Q%d | %s | | failed | | | | |" % (r["degree"], cells))
            continue
        lines.append("| Q%d | %s | %d | %.3g | %d | %.1f | %.8f | %.2e |" % (
            r["degree"], cells, r["dofs"], r["seconds_per_step"], r["newton"],
            r["cg_per_newton"], r["tip_uz"], abs(r["tip_uz"] - limit) / abs(limit)))
    return lines


def degree_reading(rows):
    """The seconds each degree needs for a few error levels (time_to_reach)."""
    runs = degree_errors(rows)
    lines = []
    for target in (3e-3, 1e-3, 3e-4):
        cells = []
        for p in sorted({r[0] for r in runs}):
            reached = time_to_reach(runs, p, target)
            if reached:
                cells.append("Q%d %.3g s%s" % (p, reached[0], " (%s)" % reached[1]
                                               if reached[1] else ""))
        if cells:
            lines.append("- Seconds for a tip error of %.0e (log-log "
                         "interpolation between runs): %s." % (target,
                                                              ", ".join(cells)))
    return lines


def plot_degrees(rows):
    runs = degree_errors(rows)
    if not runs:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for d in sorted({r[0] for r in runs}):
        pts = sorted((r[1], r[2]) for r in runs if r[0] == d)
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label="Q%d" % d)
    ax.set_xlabel("seconds for the step (2 ranks, matrix-free)")
    ax.set_ylabel("relative tip deflection error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(PLOT, dpi=120)


def write_doc(results):
    lines = ["# Matrix-free Newton",
             "",
             "Generated by `/usr/bin/python3 bench/matrix_free/run.py` "
             "(do not edit by hand). " + machine_note(),
             "",
             "What it is: `Linear solver / Matrix free` (doc/parameters.md); "
             "the operator is `include/vbe/energy/matrix_free_hessian.h`, the "
             "solver `include/vbe/solvers/linear/matrix_free_multigrid.h`, "
             "their design in doc/solvers.md.",
             "",
             "## The tangent's product H v",
             "",
             "The deformed bench cantilever (Neo-Hookean, inertia), one rank. "
             "Bytes per dof: what the product reads besides the vectors (the "
             "sparse matrix; the cached tangent, for Neo-Hookean G = F^-T "
             "and three scalars, 12 doubles per quadrature point, and "
             "MatrixFree's index and mapping data). Setup: the "
             "matrix's assembly, or caching the tangent (linearize).",
             "",
             "| degree | threads | kind | dofs | products/s | dofs/s | bytes/dof | setup s |",
             "|---|---|---|---|---|---|---|---|"]
    for r in results["products"]:
        if "error" in r:
            continue
        lines.append("| Q%d | %d | %s | %d | %.1f | %.3g | %.0f | %.3g |" % (
            r["degree"], r["threads"], r["mode"].replace("_", "-"), r["dofs"],
            1 / r["seconds_per_product"], r["dofs_per_second"],
            r["bytes_per_dof"], r["setup_seconds"]))
    lines += ["", "## Targets (issue 28)", ""] + target_lines(results)
    lines += ["",
              "## Seconds per step, Q2 cantilever, two cores",
              "",
              "vbe on two ranks of one thread, FEniCSx with mpirun -np 2 "
              "(CG + GAMG); 3 steps, |g| <= 1e-8 |g_0|, the first step "
              "included; peak RSS summed over the ranks. vbe's mesh is the "
              "5k x k x k box refined from its coarsest box (5 x 1 x 1 "
              "refined log2 k times; 55 x 11 x 11 twice for 10.5M): "
              "matrix-free by default goes down those refinements at Q2 and "
              "solves with ML on the coarse mesh's Q1 level; 'levels on the "
              "mesh only' is `Matrix free mesh levels = false`, Q2 and Q1 on "
              "the mesh itself and ML on that Q1 level (the default before "
              "stop 42).",
              "",
              "| dofs | code | s/step | Newton its | CG its / Newton it | peak RSS GB | RSS bytes/dof |",
              "|---|---|---|---|---|---|---|"]
    for row in results["steps"]:
        for label in ("matrix_free", "one_mesh", "assembled", "fenicsx"):
            r = row.get(label)
            if not r:
                continue
            name = STEP_LABELS[label]
            if r.get("rc"):
                lines.append("| %d | %s | failed: %s | | | | |" % (
                    row["dofs"], name, " ".join(r.get("error", []))[:80]))
                continue
            lines.append("| %d | %s | %.3g | %d | %s | %.2f | %.0f |" % (
                row["dofs"], name + (
                    " (an earlier run)" if r.get("earlier_run") else ""),
                r["seconds_per_step"],
                r["newton"], fmt(r.get("cg_per_newton"), ".1f"),
                r["peak_rss_bytes"] / 1e9, r["rss_per_dof"]))
    if results.get("cycles"):
        lines += ["", "## The Q1 correction: ML cycles", "",
                  "Matrix-free with the levels on the mesh only (ML on the "
                  "Q1 level of the mesh itself), 525,987 dofs, as above, with "
                  "`P-multigrid coarse cycles` set.", "",
                  "| ML cycles | s/step | Newton its | CG its / Newton it |",
                  "|---|---|---|---|"]
        for r in results["cycles"]:
            if r.get("rc"):
                lines.append("| %d | failed | | |" % r["cycles"])
                continue
            lines.append("| %d | %.3g | %d | %.1f |" % (
                r["cycles"], r["seconds_per_step"], r["newton"],
                r["cg_per_newton"]))
    if results.get("degrees"):
        lines += ["", "## Q2, Q3 and Q4 at equal cost", "",
                  "The cantilever at rest under gravity: one step of dt = 1 s "
                  "(the sag is about a third of the length), matrix-free, two "
                  "ranks, |g| <= 1e-11 |g_0|; the error is the tip "
                  "deflection's against Q4 extrapolated from up to "
                  "%d x %d x %d cells. " % (5 * REFERENCE[1], REFERENCE[1],
                                            REFERENCE[1]) +
                  "Plot: [matrix_free_degrees.png](matrix_free_degrees.png)." +
                  (" Measured at commit %s (a comparison between the degrees "
                   "under one code; the tables above may be newer)."
                   % results["degrees_commit"]
                   if results.get("degrees_commit") else ""),
                  ""] + degree_lines(results["degrees"])
        lines += [""] + degree_reading(results["degrees"])
        plot_degrees(results["degrees"])
    lines += [""] + reading_lines(results)
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as f:
        json.dump(results, f, indent=1)
    with open(DOC, "w") as f:
        f.write("\n".join(lines) + "\n")


STEP_LABELS = {"matrix_free": "matrix-free",
               "one_mesh": "matrix-free, levels on the mesh only",
               "assembled": "assembled", "fenicsx": "fenicsx"}

# Memory limits (GiB per rank) where the guard's default, MemAvailable over
# the ranks, is too close to its estimate (src/fem/memory_estimate.cc: 2.1
# kB per matrix-free dof): 10.5M dofs are estimated at 11.2 GB per rank,
# about what each of two ranks gets of this machine.
MEMORY_LIMIT = {44: 12}
# Sizes the assembled Hessian runs at: 4M Q2 dofs would need about 35 GB
# by its measured 8.5 kB per dof.
ASSEMBLED = (8, 16)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true", help="70k and 526k only")
    p.add_argument("--no-peer", action="store_true")
    p.add_argument("--cycles", action="store_true",
                   help="the Q1 correction's ML cycles at 526k (with "
                        "--sizes: and those sizes), keeping the other results")
    p.add_argument("--degrees", action="store_true",
                   help="Q2, Q3 and Q4 at equal cost only, keeping the "
                        "other results")
    p.add_argument("--products", action="store_true",
                   help="rerun the tangent's products (part 1) too, keeping "
                        "the other results")
    p.add_argument("--sizes", type=int, nargs="*",
                   help="rerun only these k (5k x k x k Q2 cells), keeping "
                        "the other results of doc/results/matrix_free.json")
    args = p.parse_args()
    results = {"products": [], "steps": []}
    partial = args.sizes or args.cycles or args.degrees or args.products
    if partial:
        with open(RESULTS) as f:
            results = json.load(f)
    if not partial or args.products:
        results["products"] = []
        for degree, along_mf, along_matrix in PRODUCT_SIZES:
            for threads in (1, 2):
                results["products"].append(
                    product(degree, along_mf, "matrix_free", threads))
                results["products"].append(
                    product(degree, along_matrix, "matrix", threads))
                print(results["products"][-2:], flush=True)
    sizes = args.sizes or ((8, 16) if args.quick else (8, 16, 32, 44))
    if args.products and not (args.sizes or args.cycles or args.degrees):
        write_doc(results)
        return
    with tempfile.TemporaryDirectory() as work:
        if args.degrees or not (args.sizes or args.cycles):
            results["degrees"] = run_degrees(work)
            import subprocess
            results["degrees_commit"] = subprocess.run(
                ["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                capture_output=True, text=True).stdout.strip()
            write_doc(results)
            if args.degrees and not (args.sizes or args.cycles):
                return
        if args.cycles or not args.sizes:
            results["cycles"] = []
            for c in (1, 2, 3):
                row = run_vbe(16, True, os.path.join(work, "c%d" % c), extra=[
                    "Linear solver/P-multigrid coarse cycles=%d" % c],
                    mesh_levels=False)
                row["cycles"] = c
                results["cycles"].append(row)
                print(json.dumps(row), flush=True)
            if args.cycles and not args.sizes:
                sizes = ()
        for k in sizes:
            row = {"k": k, "dofs": dofs_of(k)}
            row["matrix_free"] = run_vbe(k, True, os.path.join(work, "mf%d" % k),
                                         MEMORY_LIMIT.get(k))
            row["one_mesh"] = run_vbe(k, True, os.path.join(work, "om%d" % k),
                                      MEMORY_LIMIT.get(k), mesh_levels=False)
            if k in ASSEMBLED:
                row["assembled"] = run_vbe(k, False, os.path.join(work, "a%d" % k))
            old = [r for r in results["steps"] if r["k"] == k]
            if k <= 16 and not args.no_peer:
                row["fenicsx"] = run_peer(k)
            elif old and "fenicsx" in old[0]:
                # kept from its last run, and said so in the table
                row["fenicsx"] = dict(old[0]["fenicsx"], earlier_run=True)
            results["steps"] = [r for r in results["steps"] if r["k"] != k]
            results["steps"].append(row)
            results["steps"].sort(key=lambda r: r["k"])
            print(json.dumps(row), flush=True)
            write_doc(results)
    write_doc(results)


if __name__ == "__main__":
    main()
