#!/usr/bin/python3
"""vbe against FEniCSx on equal cores: one core against one, two against two.

    /usr/bin/python3 bench/performance/equal_cores.py          (after scripts/build)
    /usr/bin/python3 bench/performance/equal_cores.py --sizes 8 --repeat 1   (quick)
    /usr/bin/python3 bench/performance/equal_cores.py --also "before=/tmp/vbe_old"

The bench cantilever of bench/performance/run.py (Q1, 5k x k x k hexahedra,
2x2x2 Gauss, Neo-Hookean, gravity, dt = 0.01 s), with the stopping test
|g| <= rtol |g_0| or |g| <= 1e-10 in both codes, strict (rtol 1e-10) and
loose (rtol 1e-6). Each code runs on one core (vbe: one rank, one
assembly thread; FEniCSx: one rank) and on two (vbe: two ranks of one
thread, its recommended way, and one rank of two assembly threads, its
default single-process run; FEniCSx: mpirun -np 2, CG + GAMG with the
rigid-body near-null space). Seconds per step over all steps, the first
included (vbe's first AMG hierarchy, FEniCSx's first-time setup; its forms
are compiled before the clock starts); the fastest of --repeat interleaved
rounds. --also label=path adds the vbe binary at path (another build) to
the vbe rows. One more row is vbe's matrix-free Newton at Q1 on two ranks
(`Matrix free = on`, Chebyshev degree 1, multigrid down the mesh's
refinements; the same mesh made as 5 x 1 x 1 cells refined log2 k times,
so the dofs are numbered and split differently). Writes doc/equal_cores.md
and doc/results/equal_cores.json.
"""
import argparse
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, keep_faster, machine_note, vt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "cantilever.prm")
PEER = os.path.join(HERE, "fenicsx_cantilever.py")
TESTS = (("strict", 1e-10), ("loose", 1e-6))
DESCRIPTION = (
    "The bench cantilever (`bench/performance/cantilever.prm`, Q1, 5k x k x "
    "k hexahedra, 2x2x2 Gauss, Neo-Hookean, gravity, dt = 0.01 s; FEniCSx: "
    "`bench/performance/fenicsx_cantilever.py`, CG + GAMG with the "
    "rigid-body near-null space). One core: vbe on one rank with one "
    "assembly thread, FEniCSx on one rank. Two cores: vbe on two ranks of "
    "one thread (its recommended way) and on one rank of two assembly "
    "threads (its default single-process run), FEniCSx with mpirun -np 2. "
    "Seconds per step over all steps, the first included; the fastest of "
    "the interleaved rounds.")
# Steps per size: enough that the first step's setup is not the whole run.
STEPS = {4: 10, 8: 10, 16: 3, 32: 3}


def dofs_of(k, degree=1):
    n = degree * k
    return 3 * (5 * n + 1) * (n + 1) ** 2


# The matrix-free row: the mesh as refinements of 5 x 1 x 1 cells (its
# multigrid levels), CG with Chebyshev degree 1 (measured the fastest of
# degrees 1-3 at Q1 on this cantilever).
MATRIX_FREE = ["Linear solver/Solver=cg", "Linear solver/Matrix free=on",
               "Linear solver/P-multigrid smoother degree=1"]


def mesh_sets(k, matrix_free):
    if not matrix_free:
        return [f"Mesh/Generator arguments={5 * k}, {k}, {k} : 0, 0, 0 : 1, 0.2, 0.2 : true"]
    levels = k.bit_length() - 1
    assert 1 << levels == k, "the matrix-free row needs k a power of 2"
    return ["Mesh/Generator arguments=5, 1, 1 : 0, 0, 0 : 1, 0.2, 0.2 : true",
            f"Mesh/Global refinements={levels}"] + MATRIX_FREE


def run_vbe(binary, k, rtol, ranks, threads, steps, out_dir, matrix_free=False):
    sets = mesh_sets(k, matrix_free) + [
            f"Time/End time={0.01 * steps:.10g}",
            f"Nonlinear solver/Tolerance={rtol:g}",
            "Nonlinear solver/Absolute tolerance=1e-10",
            f"Discretization/Assembly threads={threads}",
            f"Output/Directory={out_dir}"]
    done = vt.run(vt.on_ranks(vt.vbe_command(binary, "run", SCENE, sets), ranks),
                  ROOT, timeout=3600, echo=False)
    if done.returncode != 0:
        return {"rc": done.returncode,
                "error": (done.stderr or done.stdout).strip().splitlines()[-1:]}
    rows = vt.read_rows(os.path.join(out_dir, "statistics.csv"))
    wall = [float(r["wall_seconds"]) for r in rows]
    steps_done = rows[1:]
    return {"rc": 0, "seconds_per_step": (wall[-1] - wall[0]) / len(steps_done),
            "newton": sum(int(r["newton_iterations"]) for r in steps_done),
            "linear": sum(int(r["linear_iterations"]) for r in steps_done),
            "steps": len(steps_done),
            "sections": sections(os.path.join(out_dir, "timings.txt"))}


def sections(path):
    """Seconds per TimerOutput section of vbe's timings.txt (rank 0)."""
    found = {}
    with open(path) as f:
        for line in f:
            cells = [c.strip() for c in line.split("|")]
            if len(cells) == 6 and cells[3].endswith("s") and cells[2].isdigit():
                found[cells[1]] = float(cells[3][:-1])
    return found


def run_peer(k, rtol, ranks, steps):
    done = vt.run(vt.on_ranks(["/usr/bin/python3", PEER, "--k", str(k),
                               "--steps", str(steps), "--rtol", "%g" % rtol],
                              ranks), ROOT, timeout=3600, echo=False)
    lines = [l for l in done.stdout.splitlines() if l.startswith("{")]
    if done.returncode != 0 or not lines:
        return {"rc": done.returncode or 1,
                "error": (done.stderr or "").strip().splitlines()[-1:]}
    data = json.loads(lines[-1])
    times = data["seconds_per_step"]
    return {"rc": 0, "seconds_per_step": sum(times) / len(times),
            "newton": sum(data["newton_iterations"]), "steps": len(times)}


def configurations(binaries):
    """(row label, cores, runner) for every run of one size and test."""
    rows = []
    for label, binary in binaries:
        rows += [(f"{label}, 1 rank x 1 thread", 1, ("vbe", binary, 1, 1)),
                 (f"{label}, 1 rank x 2 threads", 2, ("vbe", binary, 1, 2)),
                 (f"{label}, mpirun -np 2", 2, ("vbe", binary, 2, 1))]
    rows.append(("vbe matrix-free, mpirun -np 2", 2,
                 ("vbe-mf", binaries[0][1], 2, 1)))
    rows += [("FEniCSx cg+gamg, 1 rank", 1, ("peer", None, 1, 1)),
             ("FEniCSx cg+gamg, mpirun -np 2", 2, ("peer", None, 2, 1))]
    return rows


def measure(args, binaries):
    best = {}
    with tempfile.TemporaryDirectory() as work:
        for _ in range(args.repeat):
            for k in args.sizes:
                steps = STEPS.get(k, 3)
                for test, rtol in TESTS:
                    for label, cores, (code, binary, ranks, threads) in \
                            configurations(binaries):
                        if code == "peer" and args.no_peer:
                            continue
                        if code in ("vbe", "vbe-mf"):
                            result = run_vbe(binary, k, rtol, ranks, threads,
                                             steps, os.path.join(work, "out"),
                                             code == "vbe-mf")
                        else:
                            result = run_peer(k, rtol, ranks, steps)
                        key = f"{k}|{test}|{label}"
                        keep_faster(best, key, result)
                        print("%-44s k=%-2d %-6s %s" % (label, k, test, {
                            n: result.get(n) for n in
                            ("seconds_per_step", "newton", "linear")}),
                              flush=True)
    return best


def cell(result):
    if result is None:
        return ""
    if result["rc"] != 0:
        return "failed"
    return "%.3g (%d)" % (result["seconds_per_step"], result["newton"])


def ratio(a, b):
    if not a or not b or a["rc"] != 0 or b["rc"] != 0:
        return ""
    return "%.2f" % (a["seconds_per_step"] / b["seconds_per_step"])


SECTIONS = ("assembly", "line search", "linear setup", "linear solve", "output")


def time_split(args, best):
    """Where vbe's seconds per step go on two ranks (rank 0's sections)."""
    lines = ["## Where vbe's time goes: two ranks, strict test, seconds per step",
             "", "The sections of rank 0's timings.txt over all steps, divided "
             "by the steps; 'assembly' is the gradient and Hessian passes (the "
             "tangent cache where matrix-free), 'line search' the energy and "
             "gradient at trial points and the feasible step, 'linear setup' "
             "the AMG hierarchy (built once in the first step) or the "
             "multigrid levels, 'rest' the remainder of the step (predictor, "
             "statistics, waiting for the other rank outside the sections).",
             "", "| configuration | dofs | " + " | ".join(SECTIONS) +
             " | rest | s/step |", "|---|---|" + "---|" * (len(SECTIONS) + 2)]
    for label in ("vbe, mpirun -np 2", "vbe matrix-free, mpirun -np 2"):
        for k in args.sizes:
            r = best.get(f"{k}|strict|{label}")
            if not r or r["rc"] != 0 or "sections" not in r:
                continue
            per = [r["sections"].get(n, 0.0) / r["steps"] for n in SECTIONS]
            lines.append("| %s | %s | " % (label, format(dofs_of(k), ",")) +
                         " | ".join("%.3g" % v for v in per) + " | %.3g | %.3g |" % (
                             max(r["seconds_per_step"] - sum(per), 0.0),
                             r["seconds_per_step"]))
    return lines + [""]


def write(args, binaries, best):
    lines = ["# vbe and FEniCSx on equal cores", "",
             "Made by `/usr/bin/python3 bench/performance/equal_cores.py%s` "
             "on %s. %s" % ("".join(" --also %s" % a for a in args.also),
                            machine_note(), DESCRIPTION),
             "", "Seconds per step, all steps (Newton iterations in all "
             "steps):", ""]
    for test, rtol in TESTS:
        lines += ["## %s test: |g| <= %g |g_0| or |g| <= 1e-10" % (test, rtol),
                  "", "| configuration | cores | " + " | ".join(
                      "%s dofs (%d steps)" % (format(dofs_of(k), ","),
                                              STEPS.get(k, 3))
                      for k in args.sizes) + " |",
                  "|---|---|" + "---|" * len(args.sizes)]
        for label, cores, _ in configurations(binaries):
            if label.startswith("FEniCSx") and args.no_peer:
                continue
            lines.append("| %s | %d | " % (label, cores) + " | ".join(
                cell(best.get(f"{k}|{test}|{label}")) for k in args.sizes) +
                         " |")
        lines.append("")
    lines += ["## Ratios on equal cores (vbe time / FEniCSx time; target "
              "<= 0.5)", "", "| test | vbe | FEniCSx | " + " | ".join(
                  format(dofs_of(k), ",") for k in args.sizes) + " |",
              "|---|---|---|" + "---|" * len(args.sizes)]
    for test, _ in TESTS:
        for label, _ in binaries:
            for ours, theirs in (("1 rank x 1 thread", "1 rank"),
                                 ("mpirun -np 2", "mpirun -np 2"),
                                 ("1 rank x 2 threads", "mpirun -np 2")):
                lines.append("| %s | %s, %s | %s | " % (
                    test, label, ours, theirs) + " | ".join(
                        ratio(best.get(f"{k}|{test}|{label}, {ours}"),
                              best.get(f"{k}|{test}|FEniCSx cg+gamg, {theirs}"))
                        for k in args.sizes) + " |")
        lines.append("| %s | vbe matrix-free, mpirun -np 2 | mpirun -np 2 | " % test +
                     " | ".join(ratio(best.get(f"{k}|{test}|vbe matrix-free, mpirun -np 2"),
                                      best.get(f"{k}|{test}|FEniCSx cg+gamg, mpirun -np 2"))
                                for k in args.sizes) + " |")
    lines.append("")
    lines += time_split(args, best)
    with open(os.path.join(args.output, "equal_cores.md"), "w") as f:
        f.write("\n".join(lines))
    os.makedirs(os.path.join(args.output, "results"), exist_ok=True)
    with open(os.path.join(args.output, "results", "equal_cores.json"), "w") as f:
        json.dump(best, f, indent=1, sort_keys=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="8,16",
                        help="k of the 5k x k x k mesh, comma-separated")
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--also", action="append", default=[],
                        help="label=path of another vbe binary")
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--output", default=os.path.join(ROOT, "doc"))
    args = parser.parse_args()
    args.sizes = [int(k) for k in args.sizes.split(",")]
    binaries = [("vbe", VBE)] + [tuple(a.split("=", 1)) for a in args.also]
    if not args.no_peer:
        from run import ensure_fenicsx  # noqa: E402 (bench/performance/run.py)
        ensure_fenicsx()
    best = measure(args, binaries)
    write(args, binaries, best)


if __name__ == "__main__":
    main()
